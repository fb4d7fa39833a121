# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i = snakemake.params, snakemake.input
    pipeline.fig2(i.cdf, i.regimes, p.length, p.widths, list(snakemake.output), p.style)
