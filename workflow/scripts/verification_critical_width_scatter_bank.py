# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_critical_width_scatter_bank(
        p.length,
        p.piles,
        p.seed,
        p.widths,
        p.physics,
        p.deposition,
        p.protocol,
        snakemake.output[0],
    )
