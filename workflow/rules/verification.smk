# Verification (snakemake --cores 2 verification): error against run time,
# stability on stiff and extreme cases, and what each scene leaves out.


rule verification_work_precision:
    input:
        kernels=KERNELS,
    output:
        report("results/verification/work_precision.csv", category="Verification"),
    log:
        "logs/verification/work_precision.log",
    benchmark:
        "benchmarks/verification/work_precision.tsv"
    script:
        "../scripts/verification_work_precision.py"


rule verification_statistical_accuracy:
    input:
        kernels=KERNELS,
    output:
        report("results/verification/statistical_accuracy.csv", category="Verification"),
    log:
        "logs/verification/statistical_accuracy.log",
    benchmark:
        "benchmarks/verification/statistical_accuracy.tsv"
    params:
        length=VERIFY["length"],
        piles=VERIFY["piles"],
        widths=VERIFY["widths"],
        seed=config["seed"],
    script:
        "../scripts/verification_statistical_accuracy.py"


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
        "../scripts/verification_critical_width_vs_piles.py"


rule verification_stability:
    input:
        kernels=KERNELS,
    output:
        report("results/verification/stability.csv", category="Verification"),
    log:
        "logs/verification/stability.log",
    benchmark:
        "benchmarks/verification/stability.tsv"
    params:
        kns=VERIFY["stiff_kn"],
        ratios=VERIFY["kt_over_kn"],
    script:
        "../scripts/verification_stability.py"


rule verification_extreme_cases:
    input:
        kernels=KERNELS,
    output:
        report("results/verification/extreme_cases.csv", category="Verification"),
    log:
        "logs/verification/extreme_cases.log",
    benchmark:
        "benchmarks/verification/extreme_cases.tsv"
    script:
        "../scripts/verification_extreme_cases.py"


rule verification_leaves_out:
    input:
        kernels=KERNELS,
    output:
        report("results/verification/leaves_out.csv", category="Verification"),
    log:
        "logs/verification/leaves_out.log",
    benchmark:
        "benchmarks/verification/leaves_out.tsv"
    params:
        steps=VERIFY["leaves_out_steps"],
        free_fall_length=VERIFY["free_fall_length"],
        seeds=VERIFY["seeds"],
    script:
        "../scripts/verification_leaves_out.py"


rule verification_stop_rule:
    input:
        kernels=KERNELS,
    output:
        table=report("results/verification/stop_rule.csv", category="Verification"),
        summary=report(
            "results/verification/stop_rule_summary.csv", category="Verification"
        ),
        bound=report(
            "results/verification/stop_rule_bound.csv", category="Verification"
        ),
    log:
        "logs/verification/stop_rule.log",
    benchmark:
        "benchmarks/verification/stop_rule.tsv"
    params:
        lengths=VERIFY["stop_rule_lengths"],
        widths=[float(w) for w in WIDTHS],
        piles=VERIFY["stop_rule_piles"],
        margins=VERIFY["stop_rule_margins"],
        creep=VERIFY["stop_rule_creep"],
        seed=config["seed"],
        protocol=DISCHARGE,
    script:
        "../scripts/verification_stop_rule.py"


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
        "../scripts/verification_dt_observables_length.py"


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
        "../scripts/verification_dt_observables.py"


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
        "../scripts/verification_dt_defaults_length.py"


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
        "../scripts/verification_dt_defaults.py"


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
        "../scripts/verification_dt_stage_length.py"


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
        "../scripts/verification_dt_stage.py"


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
        windows=VERIFY["rain_stop_windows"],
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        physics=PHYSICS,
        deposition=DEPOSITION,
        protocol=DISCHARGE,
    script:
        "../scripts/verification_rain_stop_length.py"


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
        "../scripts/verification_rain_stop.py"


rule verification_figures:
    input:
        work_precision="results/verification/work_precision.csv",
        statistical="results/verification/statistical_accuracy.csv",
        piles="results/verification/critical_width_vs_piles.csv",
    output:
        report(
            expand(
                "figures/verification/{name}.{ext}",
                name=[
                    "work_precision",
                    "statistical_accuracy",
                    "critical_width_vs_piles",
                ],
                ext=["pdf", "png"],
            ),
            caption="../report/verification.rst",
            category="Verification",
        ),
    log:
        "logs/verification/figures.log",
    benchmark:
        "benchmarks/verification/figures.tsv"
    localrule: True
    script:
        "../scripts/verification_figures.py"


rule verification_pile_count:
    input:
        kernels=KERNELS,
        paper=paper_values_path(),
    output:
        csv=report("results/verification/pile_count.csv", category="Verification"),
        md="results/verification/pile_count.md",
    log:
        "logs/verification/pile_count.log",
    benchmark:
        "benchmarks/verification/pile_count.tsv"
    params:
        lengths=VERIFY["pile_count_lengths"],
        piles=VERIFY["pile_count_piles"],
        seed=config["seed"],
    script:
        "../scripts/verification_pile_count.py"


# Is w_c's bootstrap error the error it claims? Independent banks against their own errors.
# A bank's discharges are the expensive half; its w_c is read from them in the summary, so a change
# of the estimator reruns the summary alone.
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
        "../scripts/verification_critical_width_scatter_bank.py"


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
        "../scripts/verification_critical_width_scatter.py"


# What a refined width grid buys: uniform grids against refined ones on the same discharges.
rule verification_refinement_length:
    input:
        kernels=KERNELS,
    output:
        "results/verification/refinement/L{L}.csv",
    log:
        "logs/verification/refinement_L{L}.log",
    benchmark:
        "benchmarks/verification/refinement_L{L}.tsv"
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("refine", wc.L),
        grids=VERIFY["refine_grids"],
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        confidence=STATS["confidence"],
        protocol=DISCHARGE,
        statistics=STATS,
    script:
        "../scripts/verification_refinement_length.py"


rule verification_refinement:
    input:
        expand("results/verification/refinement/L{L}.csv", L=REFINE_LENGTHS),
    output:
        csv=report("results/verification/refinement.csv", category="Verification"),
        md="results/verification/refinement.md",
    log:
        "logs/verification/refinement.log",
    benchmark:
        "benchmarks/verification/refinement.tsv"
    localrule: True
    script:
        "../scripts/verification_refinement.py"


rule verification:
    input:
        rules.verification_refinement.output,
        rules.verification_dt_defaults.output,
        rules.verification_pile_count.output,
        rules.verification_figures.output,
        rules.verification_stability.output,
        rules.verification_extreme_cases.output,
        rules.verification_leaves_out.output,
        rules.verification_stop_rule.output,
        rules.verification_dt_observables.output,
        rules.verification_rain_stop.output,
        rules.verification_critical_width_scatter.output,
        expand(
            "results/verification/dt_{stage}_verdict.csv",
            stage=["discharge", "relaxation", "rain"],
        ),
    localrule: True
