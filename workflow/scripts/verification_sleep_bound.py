# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_sleep_bound(
        settings=p.settings, physics=p.physics, protocol=p.protocol, seed=p.seed, out=snakemake.output[0]
    )
