# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.cdf(discharges=list(snakemake.input), out=snakemake.output[0])
