# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.critical_width(
        peak_table=snakemake.input.table,
        replicates_table=snakemake.input.replicates,
        confidence=snakemake.params.confidence,
        out=snakemake.output[0],
    )
