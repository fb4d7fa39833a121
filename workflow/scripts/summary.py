# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i = snakemake.input
    pipeline.summary(list(i.banks), i.peaks, i.critical, snakemake.output.csv, snakemake.output.md)
