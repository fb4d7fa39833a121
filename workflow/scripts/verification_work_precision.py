# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.verification_work_precision(snakemake.output[0])
