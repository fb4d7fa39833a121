# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

o = snakemake.output
with pipeline.logged(snakemake.log[0]):
    pipeline.verification_dt_defaults(tables=list(snakemake.input), out=o.table, verdict_out=o.verdict)
