# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.discharge_snapshot(
        snakemake.input.bank, p.pile_id, p.w, p.physics, p.protocol, snakemake.output.grains, snakemake.output.contacts
    )
