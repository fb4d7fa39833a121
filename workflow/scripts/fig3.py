# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.fig3(snakemake.input[0], list(snakemake.output), snakemake.params.style)
