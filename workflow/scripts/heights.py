# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.heights(
    list(snakemake.input), p.replicates, p.confidence, p.seed, snakemake.output.table, snakemake.output.replicates
)
