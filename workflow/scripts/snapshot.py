# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p = snakemake.params
pipeline.discharge_snapshot(snakemake.input.bank, p.pile_id, p.w, p.physics, p.protocol, snakemake.output[0])
