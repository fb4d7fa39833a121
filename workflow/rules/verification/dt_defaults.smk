# The chosen defaults, every stage at its own step, against every stage at the finest step.


rule verification_dt_defaults_length:
    input:
        kernels=KERNELS,
    output:
        "results/verification/dt_defaults/L{L}.csv",
    log:
        "logs/verification/dt_defaults_L{L}.log",
    benchmark:
        "benchmarks/verification/dt_defaults_L{L}.tsv"
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("dt", wc.L),
        widths=[float(w) for w in WIDTHS],
        reference=min(VERIFY["dt_safeties"]),
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        physics=PHYSICS,
        deposition=DEPOSITION,
        protocol=DISCHARGE,
    script:
        "../../scripts/verification_dt_defaults_length.py"


rule verification_dt_defaults:
    input:
        expand("results/verification/dt_defaults/L{L}.csv", L=DT_LENGTHS),
    output:
        table=report("results/verification/dt_defaults.csv", category="Verification"),
        verdict=report(
            "results/verification/dt_defaults_verdict.csv", category="Verification"
        ),
    log:
        "logs/verification/dt_defaults.log",
    benchmark:
        "benchmarks/verification/dt_defaults.tsv"
    localrule: True
    script:
        "../../scripts/verification_dt_defaults.py"
