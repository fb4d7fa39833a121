# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_rain_stop_length(
        p.length,
        p.piles,
        p.widths,
        p.windows,
        p.seed,
        p.replicates,
        p.physics,
        p.deposition,
        p.protocol,
        snakemake.output[0],
    )
