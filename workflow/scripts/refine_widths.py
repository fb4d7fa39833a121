# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    pipeline.refine_widths(list(snakemake.input), snakemake.params.length, snakemake.params.widths, snakemake.output[0])
