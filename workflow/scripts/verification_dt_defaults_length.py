# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

p = snakemake.params
with pipeline.logged(snakemake.log[0]):
    pipeline.verification_dt_defaults_length(
        p.length,
        p.piles,
        p.widths,
        p.reference,
        p.seed,
        p.replicates,
        p.physics,
        p.deposition,
        p.protocol,
        snakemake.output[0],
    )
