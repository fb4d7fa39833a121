# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.discharge_chunk(
        bank=snakemake.input.bank,
        w=p.w,
        physics=p.physics,
        protocol=p.protocol,
        out=snakemake.output.table,
        timing_out=snakemake.output.timing,
    )
