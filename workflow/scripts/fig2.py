# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i = snakemake.params, snakemake.input
    pipeline.fig2(
        cdf_table=i.cdf,
        regime_table=i.regimes,
        length=p.length,
        widths=p.widths,
        outputs=list(snakemake.output),
        style=p.style,
    )
