# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    o, p = snakemake.output, snakemake.params
    pipeline.verification_critical_width_scatter(
        banks=list(snakemake.input),
        replicates=p.replicates,
        statistics=p.statistics,
        out=o.table,
        summary_out=o.summary,
        workers=snakemake.threads,
    )
