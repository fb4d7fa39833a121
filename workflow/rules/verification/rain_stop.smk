# The rain's stop rule: the stationary window (layers), one bank per window discharged at every
# width.


rule verification_rain_stop_length:
    input:
        kernels=KERNELS,
    output:
        "results/verification/rain_stop/L{L}.csv",
    log:
        "logs/verification/rain_stop_L{L}.log",
    benchmark:
        "benchmarks/verification/rain_stop_L{L}.tsv"
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("dt", wc.L),
        widths=[float(w) for w in WIDTHS],
        settings=of_study(VERIFY, "rain_stop"),
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        physics=PHYSICS,
        deposition=DEPOSITION,
        protocol=DISCHARGE,
    script:
        "../../scripts/verification_rain_stop_length.py"


rule verification_rain_stop:
    input:
        expand("results/verification/rain_stop/L{L}.csv", L=DT_LENGTHS),
    output:
        table=report("results/verification/rain_stop.csv", category="Verification"),
        summary=report(
            "results/verification/rain_stop_summary.csv", category="Verification"
        ),
        figure=multiext("figures/verification/rain_stop", ".pdf", ".png"),
    log:
        "logs/verification/rain_stop.log",
    benchmark:
        "benchmarks/verification/rain_stop.tsv"
    script:
        "../../scripts/verification_rain_stop.py"
