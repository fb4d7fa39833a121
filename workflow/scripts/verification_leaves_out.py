# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.verification_leaves_out(
        steps=p.steps, free_fall_length=p.free_fall_length, seeds=p.seeds, out=snakemake.output[0]
    )
