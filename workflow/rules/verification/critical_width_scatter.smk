# Is w_c's bootstrap error the error it claims? Independent banks against their own errors.


rule verification_critical_width_scatter_bank:
    input:
        kernels=KERNELS,
    output:
        "results/verification/critical_width_scatter/L{L}_seed{seed}.parquet",
    log:
        "logs/verification/critical_width_scatter_L{L}_seed{seed}.log",
    benchmark:
        "benchmarks/verification/critical_width_scatter_L{L}_seed{seed}.tsv"
    wildcard_constraints:
        seed=r"\d+",
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("scatter", wc.L),
        seed=lambda wc: int(wc.seed),
        widths=RESOLVED["widths"],
        physics=PHYSICS,
        deposition=DEPOSITION,
        protocol=DISCHARGE,
    script:
        "../../scripts/verification_critical_width_scatter_bank.py"


rule verification_critical_width_scatter:
    input:
        expand(
            "results/verification/critical_width_scatter/L{L}_seed{seed}.parquet",
            L=SCATTER_LENGTHS,
            seed=VERIFY["scatter_seeds"],
        ),
    output:
        table=report(
            "results/verification/critical_width_scatter.csv", category="Verification"
        ),
        summary=report(
            "results/verification/critical_width_scatter_summary.csv",
            category="Verification",
        ),
    log:
        "logs/verification/critical_width_scatter.log",
    benchmark:
        "benchmarks/verification/critical_width_scatter.tsv"
    # the banks' bootstrap fits are independent: up to 4 cores, capped by --cores
    threads: 4
    params:
        replicates=STATS["bootstrap"],
        statistics=STATS,
    script:
        "../../scripts/verification_critical_width_scatter.py"
