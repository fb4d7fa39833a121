# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, o = snakemake.params, snakemake.output
    pipeline.verification_pile_count(
        settings=p.settings, seed=p.seed, paper_values=snakemake.input.paper, out_csv=o.csv, out_md=o.md
    )
