# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
pipeline.fig4(i.heights, i.peaks, list(snakemake.output), snakemake.params.style)
