# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.verification_leaves_out(p.steps, p.free_fall_length, p.seeds, snakemake.output[0])
