# Does w_half(L) have the error its interval claims? Batch means of the study's own bank, no widening.


rule verification_collapse_batches:
    input:
        discharges=expand("results/L{L}/discharges.parquet", L=LENGTHS),
        sizes="results/statistics/collapse_sizes.csv",
        joint_summary="results/statistics/collapse_joint.json",
    output:
        table=report(
            "results/verification/collapse_batches.csv", category="Verification"
        ),
        summary=report(
            "results/verification/collapse_batches_summary.csv",
            category="Verification",
        ),
    log:
        "logs/verification/collapse_batches.log",
    benchmark:
        "benchmarks/verification/collapse_batches.tsv"
    params:
        batches=VERIFY["batches"],
        replicates=STATS["bootstrap"],
        seed=config["seed"],
        confidence=STATS["confidence"],
    script:
        "../../scripts/verification_collapse_batches.py"
