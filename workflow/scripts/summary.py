# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
i = snakemake.input
pipeline.summary(list(i.banks), i.peaks, i.critical, snakemake.output.csv, snakemake.output.md)
