# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i = snakemake.params, snakemake.input
    pipeline.fig1(list(i.banks), i.choice, list(i.snapshots), list(snakemake.output), p.style)
