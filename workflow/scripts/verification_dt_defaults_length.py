# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

p = snakemake.params
with pipeline.logged(snakemake.log[0]):
    pipeline.verification_dt_defaults_length(
        length=p.length,
        piles=p.piles,
        widths=p.widths,
        reference_safety=p.reference,
        seed=p.seed,
        replicates=p.replicates,
        physics=p.physics,
        deposition=p.deposition,
        protocol=p.protocol,
        out=snakemake.output[0],
    )
