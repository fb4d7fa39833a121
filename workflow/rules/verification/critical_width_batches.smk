# Is the study's own w_c error the one its bootstrap claims? Batch means of its own bank.


rule verification_critical_width_batches:
    input:
        discharges=expand("results/L{L}/discharges.parquet", L=LENGTHS),
        peaks="results/statistics/peaks.parquet",
        centres="results/statistics/critical_width_bootstrap.parquet",
    output:
        table=report(
            "results/verification/critical_width_batches.csv", category="Verification"
        ),
        summary=report(
            "results/verification/critical_width_batches_summary.csv",
            category="Verification",
        ),
        extrapolation=report(
            "results/verification/critical_width_batches_extrapolation.csv",
            category="Verification",
        ),
    log:
        "logs/verification/critical_width_batches.log",
    benchmark:
        "benchmarks/verification/critical_width_batches.tsv"
    params:
        batches=VERIFY["batches"],
        replicates=STATS["bootstrap"],
        seed=config["seed"],
        statistics=STATS,
    script:
        "../../scripts/verification_critical_width_batches.py"
