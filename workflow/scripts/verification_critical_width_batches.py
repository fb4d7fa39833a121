# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i, o, p = snakemake.input, snakemake.output, snakemake.params
    pipeline.verification_critical_width_batches(
        discharges=list(i.discharges),
        peaks=i.peaks,
        centres=i.centres,
        batches=p.batches,
        replicates=p.replicates,
        seed=p.seed,
        statistics=p.statistics,
        out=o.table,
        summary_out=o.summary,
        extrapolation_out=o.extrapolation,
    )
