# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_critical_width_scatter_bank(
        length=p.length,
        piles=p.piles,
        seed=p.seed,
        widths=p.widths,
        physics=p.physics,
        deposition=p.deposition,
        protocol=p.protocol,
        out=snakemake.output[0],
    )
