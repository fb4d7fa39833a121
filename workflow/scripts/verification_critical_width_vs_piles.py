# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
p, i = snakemake.params, snakemake.input
pipeline.verification_critical_width_vs_piles(
    list(i.discharges), list(i.banks), p.model, p.window, p.seed, snakemake.output[0]
)
