# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i = snakemake.input
    pipeline.fig5(
        peak_table=i.peaks,
        critical_json=i.critical,
        outputs=list(snakemake.output),
        style=snakemake.params.style,
        collapse_sizes=i.sizes,
        collapse_joint=i.joint,
    )
