# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.bank_table(list(snakemake.input), snakemake.output[0])
