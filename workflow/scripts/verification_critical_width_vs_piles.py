# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i = snakemake.params, snakemake.input
    pipeline.verification_critical_width_vs_piles(
        list(i.discharges),
        list(i.deposit_times),
        list(i.discharge_times),
        p.model,
        p.window,
        p.seed,
        snakemake.output[0],
    )
