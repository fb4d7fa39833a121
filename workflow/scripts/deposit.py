# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.deposit_chunk(p.length, p.seed, p.pile_ids, p.physics, p.protocol, snakemake.output[0])
