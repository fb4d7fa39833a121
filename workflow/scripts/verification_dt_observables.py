# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    o = snakemake.output
    pipeline.verification_dt_observables(
        tables=list(snakemake.input), out=o.table, verdict_out=o.verdict, figure_outputs=list(o.figure)
    )
