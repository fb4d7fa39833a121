# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.verification_stability(p.kns, p.ratios, snakemake.output[0])
