# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.heights(
        discharges=list(snakemake.input),
        replicates=p.replicates,
        confidence=p.confidence,
        seed=p.seed,
        out=snakemake.output.table,
        out_reps=snakemake.output.replicates,
    )
