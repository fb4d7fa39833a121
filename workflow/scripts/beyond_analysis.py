# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.beyond_analysis(
        studies=dict(p.studies),
        replicates=p.replicates,
        confidence=p.confidence,
        seed=p.seed,
        out=dict(p.out),
        figures=dict(p.figures),
        style=p.style,
    )
