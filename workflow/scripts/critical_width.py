# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.critical_width(
    snakemake.input.table, snakemake.input.replicates, snakemake.params.confidence, snakemake.output[0]
)
