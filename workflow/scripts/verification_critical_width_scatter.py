# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    o = snakemake.output
    pipeline.verification_critical_width_scatter(
        list(snakemake.input), snakemake.params.error_scale, o.table, o.summary
    )
