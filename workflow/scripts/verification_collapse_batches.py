# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i, o, p = snakemake.input, snakemake.output, snakemake.params
    pipeline.verification_collapse_batches(
        discharges=list(i.discharges),
        sizes=i.sizes,
        joint_summary=i.joint_summary,
        batches=p.batches,
        replicates=p.replicates,
        seed=p.seed,
        confidence=p.confidence,
        out=o.table,
        summary_out=o.summary,
    )
