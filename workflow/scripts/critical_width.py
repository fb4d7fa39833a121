# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.critical_width(
        snakemake.input.table, snakemake.input.replicates, snakemake.params.confidence, snakemake.output[0]
    )
