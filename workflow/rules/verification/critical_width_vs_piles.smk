# w_c against the number of piles in the default study's own banks, with the cost of each.


rule verification_critical_width_vs_piles:
    input:
        discharges=expand("results/L{L}/discharges.parquet", L=LENGTHS),
        deposit_times=lambda wc: timing_tables("deposit"),
        discharge_times=lambda wc: timing_tables("discharge"),
    output:
        report(
            "results/verification/critical_width_vs_piles.csv", category="Verification"
        ),
    log:
        "logs/verification/critical_width_vs_piles.log",
    benchmark:
        "benchmarks/verification/critical_width_vs_piles.tsv"
    params:
        model=STATS["peak"],
        window=STATS["peak_window"],
        seed=config["seed"],
    script:
        "../../scripts/verification_critical_width_vs_piles.py"
