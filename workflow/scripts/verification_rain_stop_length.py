# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_rain_stop_length(
        length=p.length,
        piles=p.piles,
        widths=p.widths,
        settings=p.settings,
        seed=p.seed,
        replicates=p.replicates,
        physics=p.physics,
        deposition=p.deposition,
        protocol=p.protocol,
        out=snakemake.output[0],
    )
