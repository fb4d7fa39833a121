# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.verification_stop_rule(
        settings=p.settings,
        widths=p.widths,
        seed=p.seed,
        protocol=p.protocol,
        out=o.table,
        summary_out=o.summary,
        bound_out=o.bound,
    )
