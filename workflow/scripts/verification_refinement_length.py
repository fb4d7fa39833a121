# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

p = snakemake.params
with pipeline.logged(snakemake.log[0]):
    pipeline.verification_refinement_length(
        length=p.length,
        piles=p.piles,
        grids=p.grids,
        seed=p.seed,
        replicates=p.replicates,
        confidence=p.confidence,
        protocol=p.protocol,
        statistics=p.statistics,
        out=snakemake.output[0],
    )
