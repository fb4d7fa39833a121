# The time step of every stage at once: every observable at a range of steps against the finest.


rule verification_dt_observables_length:
    input:
        kernels=KERNELS,
    output:
        "results/verification/dt_observables/L{L}.csv",
    log:
        "logs/verification/dt_observables_L{L}.log",
    benchmark:
        "benchmarks/verification/dt_observables_L{L}.tsv"
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("dt", wc.L),
        widths=[float(w) for w in WIDTHS],
        dt_safeties=VERIFY["dt_safeties"],
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        protocol=DISCHARGE,
    script:
        "../../scripts/verification_dt_observables_length.py"


rule verification_dt_observables:
    input:
        expand("results/verification/dt_observables/L{L}.csv", L=DT_LENGTHS),
    output:
        table=report("results/verification/dt_observables.csv", category="Verification"),
        verdict=report(
            "results/verification/dt_observables_verdict.csv", category="Verification"
        ),
        figure=multiext("figures/verification/dt_observables", ".pdf", ".png"),
    log:
        "logs/verification/dt_observables.log",
    benchmark:
        "benchmarks/verification/dt_observables.tsv"
    script:
        "../../scripts/verification_dt_observables.py"
