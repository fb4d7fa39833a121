# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i, o = snakemake.params, snakemake.input, snakemake.output
    pipeline.paper_comparison(
        i.paper,
        list(i.banks),
        list(i.discharges),
        i.heights,
        i.sigma,
        i.peaks,
        i.critical,
        i.boundaries,
        p.replicates,
        p.confidence,
        p.seed,
        o.csv,
        o.md,
    )
