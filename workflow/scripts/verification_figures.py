# Thin: unpack snakemake, draw the verification figures.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
pipeline.verification_figures(i.work_precision, i.statistical, i.piles, list(snakemake.output))
