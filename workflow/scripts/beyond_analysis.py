# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p = snakemake.params
    pipeline.beyond_analysis(dict(p.studies), p.replicates, p.confidence, p.seed, dict(p.out), dict(p.figures), p.style)
