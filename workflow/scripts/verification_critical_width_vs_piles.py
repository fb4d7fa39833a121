# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i = snakemake.params, snakemake.input
    pipeline.verification_critical_width_vs_piles(
        discharges=list(i.discharges),
        deposit_times=list(i.deposit_times),
        discharge_times=list(i.discharge_times),
        model=p.model,
        window=p.window,
        seed=p.seed,
        out=snakemake.output[0],
    )
