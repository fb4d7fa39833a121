# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.peaks(
        snakemake.input.table,
        snakemake.input.replicates,
        p.model,
        p.window,
        p.confidence,
        snakemake.output.table,
        snakemake.output.replicates,
        snakemake.threads,
        p.error_scale,
        p.weights,
    )
