# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i = snakemake.input
    pipeline.collapse_scaling(
        regime_table=i.regimes, collapse_joint=i.joint, outputs=list(snakemake.output), style=snakemake.params.style
    )
