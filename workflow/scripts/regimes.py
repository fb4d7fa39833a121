# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.regimes(list(snakemake.input), p.replicates, p.confidence, p.seed, o.table, o.boundaries)
