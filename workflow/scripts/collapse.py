# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.collapse(
        discharges=list(snakemake.input),
        link=snakemake.params.link,
        replicates=snakemake.params.replicates,
        confidence=snakemake.params.confidence,
        seed=snakemake.params.seed,
        out_sizes=snakemake.output.sizes,
        out_replicates=snakemake.output.replicates,
        out_joint=snakemake.output.joint,
        out_summary=snakemake.output.summary,
    )
