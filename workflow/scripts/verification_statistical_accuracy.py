# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.verification_statistical_accuracy(p.length, p.piles, p.widths, p.seed, snakemake.output[0])
