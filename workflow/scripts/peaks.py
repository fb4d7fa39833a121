# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.peaks(
    snakemake.input.table,
    snakemake.input.replicates,
    p.model,
    p.window,
    p.confidence,
    snakemake.output.table,
    snakemake.output.replicates,
)
