# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.deposit_chunk(
        length=p.length,
        seed=p.seed,
        pile_ids=p.pile_ids,
        physics=p.physics,
        protocol=p.protocol,
        out=snakemake.output.bank,
        timing_out=snakemake.output.timing,
    )
