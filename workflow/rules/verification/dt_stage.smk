# One stage at a time given its own step: the discharges of one bank, the relaxation after one
# rain, the rain.


rule verification_dt_stage_length:
    input:
        kernels=KERNELS,
    output:
        "results/verification/dt_{stage}/L{L}.csv",
    log:
        "logs/verification/dt_{stage}_L{L}.log",
    benchmark:
        "benchmarks/verification/dt_{stage}_L{L}.tsv"
    wildcard_constraints:
        stage="discharge|relaxation|rain",
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("dt", wc.L),
        widths=[float(w) for w in WIDTHS],
        dt_safeties=VERIFY["dt_stage_safeties"],
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        physics=PHYSICS,
        deposition=DEPOSITION,
        protocol=DISCHARGE,
    script:
        "../../scripts/verification_dt_stage_length.py"


rule verification_dt_stage:
    input:
        expand("results/verification/dt_{{stage}}/L{L}.csv", L=DT_LENGTHS),
    output:
        table=report("results/verification/dt_{stage}.csv", category="Verification"),
        verdict=report(
            "results/verification/dt_{stage}_verdict.csv", category="Verification"
        ),
        figure=multiext("figures/verification/dt_{stage}", ".pdf", ".png"),
    log:
        "logs/verification/dt_{stage}.log",
    benchmark:
        "benchmarks/verification/dt_{stage}.tsv"
    wildcard_constraints:
        stage="discharge|relaxation|rain",
    script:
        "../../scripts/verification_dt_stage.py"
