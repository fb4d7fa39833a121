# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i = snakemake.input
    pipeline.verification_figures(
        work_precision=i.work_precision, statistical=i.statistical, piles=i.piles, outputs=list(snakemake.output)
    )
