# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_dt_observables_length(
        length=p.length,
        piles=p.piles,
        widths=p.widths,
        dt_safeties=p.dt_safeties,
        seed=p.seed,
        replicates=p.replicates,
        protocol=p.protocol,
        out=snakemake.output[0],
    )
