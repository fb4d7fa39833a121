# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.verification_stop_rule(
        p.lengths, p.widths, p.piles, p.margins, p.creep, p.seed, p.protocol, o.table, o.summary, o.bound
    )
