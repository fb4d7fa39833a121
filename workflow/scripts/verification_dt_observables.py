# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.verification_dt_observables(
        p.lengths,
        p.piles,
        p.widths,
        p.dt_safeties,
        p.seed,
        p.replicates,
        p.protocol,
        o.table,
        o.verdict,
        list(o.figure),
    )
