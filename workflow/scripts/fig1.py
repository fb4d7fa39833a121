# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i = snakemake.params, snakemake.input
    pipeline.fig1(
        banks=list(i.banks),
        choice=i.choice,
        snapshot_tables=list(i.snapshots),
        outputs=list(snakemake.output),
        style=p.style,
    )
