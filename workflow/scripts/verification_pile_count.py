# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.verification_pile_count(p.lengths, p.piles, p.seed, snakemake.input.paper, o.csv, o.md)
