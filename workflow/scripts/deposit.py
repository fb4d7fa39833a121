# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.deposit_chunk(
        p.length, p.seed, p.pile_ids, p.physics, p.protocol, snakemake.output.bank, snakemake.output.timing
    )
