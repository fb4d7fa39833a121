# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    o = snakemake.output
    pipeline.verification_rain_stop(
        tables=list(snakemake.input), out=o.table, summary_out=o.summary, figures=list(o.figure)
    )
