# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.heights(
        list(snakemake.input), p.replicates, p.confidence, p.seed, snakemake.output.table, snakemake.output.replicates
    )
