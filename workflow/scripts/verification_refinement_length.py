# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

p = snakemake.params
with pipeline.logged(snakemake.log[0]):
    pipeline.verification_refinement_length(
        p.length, p.piles, p.grids, p.seed, p.replicates, p.confidence, p.protocol, p.statistics, snakemake.output[0]
    )
