# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.verification_refinement(
        tables=list(snakemake.input), out_csv=snakemake.output.csv, out_md=snakemake.output.md
    )
