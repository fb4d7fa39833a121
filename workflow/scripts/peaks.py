# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.peaks(
        height_table=snakemake.input.table,
        replicates_table=snakemake.input.replicates,
        model=p.model,
        window=p.window,
        confidence=p.confidence,
        out=snakemake.output.table,
        out_reps=snakemake.output.replicates,
        workers=snakemake.threads,
        error_scale=p.error_scale,
        weights=p.weights,
    )
