# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    coarse = {length: list(snakemake.input[f"L{length}"]) for length in snakemake.params.lengths}
    pipeline.refine_widths(coarse=coarse, widths=snakemake.params.widths, outs=list(snakemake.output))
