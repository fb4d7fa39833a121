# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
pipeline.fig5(i.peaks, i.critical, list(snakemake.output), snakemake.params.style)
