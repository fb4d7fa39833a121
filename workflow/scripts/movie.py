# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.movie(
        bank=snakemake.input.bank,
        pile_id=p.pile_id,
        w=p.w,
        physics=p.physics,
        protocol=p.protocol,
        out=snakemake.output[0],
    )
