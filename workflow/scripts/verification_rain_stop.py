# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    o = snakemake.output
    pipeline.verification_rain_stop(list(snakemake.input), o.table, o.summary, list(o.figure))
