# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.fig2(snakemake.input[0], p.length, p.widths, list(snakemake.output), p.style)
