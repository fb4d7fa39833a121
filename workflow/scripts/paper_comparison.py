# Thin: unpack snakemake, call pilesim; a failure's traceback goes into the job's log.
from pilesim import pipeline

with pipeline.logged(snakemake.log[0]):
    p, i, o = snakemake.params, snakemake.input, snakemake.output
    pipeline.paper_comparison(
        paper_values=i.paper,
        banks=list(i.banks),
        discharges=list(i.discharges),
        peak_table=i.peaks,
        peak_replicates=i.peak_replicates,
        critical_json=i.critical,
        boundaries=i.boundaries,
        joint_table=i.joint,
        joint_json=i.joint_summary,
        replicates=p.replicates,
        confidence=p.confidence,
        seed=p.seed,
        out_csv=o.csv,
        out_md=o.md,
    )
