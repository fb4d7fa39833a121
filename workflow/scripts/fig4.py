# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i = snakemake.input
    pipeline.fig4(
        height_table=i.heights, peak_table=i.peaks, outputs=list(snakemake.output), style=snakemake.params.style
    )
