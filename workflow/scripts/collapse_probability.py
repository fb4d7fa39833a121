# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.collapse_probability(
        regime_table=snakemake.input[0], outputs=list(snakemake.output), style=snakemake.params.style
    )
