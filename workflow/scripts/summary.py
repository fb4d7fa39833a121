# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    i = snakemake.input
    pipeline.summary(
        bank_tables=list(i.banks),
        peak_table=i.peaks,
        critical_json=i.critical,
        out_csv=snakemake.output.csv,
        out_md=snakemake.output.md,
        collapse_sizes=i.sizes,
        collapse_joint=i.joint,
        collapse_quantities=i.quantities,
    )
