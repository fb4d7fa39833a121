# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.regimes(
        discharges=list(snakemake.input),
        replicates=p.replicates,
        confidence=p.confidence,
        seed=p.seed,
        out=o.table,
        out_boundaries=o.boundaries,
    )
