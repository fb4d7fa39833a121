# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p, i = snakemake.params, snakemake.input
pipeline.fig1(i.bank, p.pile_id, list(i.snapshots), list(snakemake.output), p.style)
