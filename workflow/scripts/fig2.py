# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.fig2(snakemake.input[0], p.length, p.widths, list(snakemake.output), p.style)
