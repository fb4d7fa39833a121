# Stage 4: Figs 1-5.  Each figure has its own style params, so a style change
# reruns only that figure.


rule figures_fig1:
    input:
        banks=fig1_banks,
        choice=rules.discharge_fig1_pile.output.choice,
        snapshots=rules.discharge_fig1_pile.output.grains,
    output:
        pdf=report("figures/fig1.pdf", caption="../report/fig1.rst", category="Figures"),
        png="figures/fig1.png",
    log:
        "logs/figures/fig1.log",
    benchmark:
        "benchmarks/figures/fig1.tsv"
    localrule: True
    params:
        style=FIGS["fig1"]["style"],
    script:
        "../scripts/fig1.py"


rule figures_fig1_forces:
    input:
        banks=fig1_banks,
        choice=rules.discharge_fig1_pile.output.choice,
        contacts=rules.discharge_fig1_pile.output.contacts,
    output:
        pdf=report(
            "figures/fig1_forces.pdf",
            caption="../report/fig1_forces.rst",
            category="Figures",
        ),
        png="figures/fig1_forces.png",
    log:
        "logs/figures/fig1_forces.log",
    benchmark:
        "benchmarks/figures/fig1_forces.tsv"
    localrule: True
    params:
        widths=[float(w) for w in fig1_widths()],
        style=FIGS["fig1"]["style"],
    script:
        "../scripts/fig1_forces.py"


rule figures_fig2:
    input:
        cdf="results/statistics/avalanche_cdf.parquet",
        regimes="results/statistics/regimes.parquet",
    output:
        pdf=report("figures/fig2.pdf", caption="../report/fig2.rst", category="Figures"),
        png="figures/fig2.png",
    log:
        "logs/figures/fig2.log",
    benchmark:
        "benchmarks/figures/fig2.tsv"
    localrule: True
    params:
        length=float(shown_length("fig2")),
        widths=FIGS["fig2"]["widths"],
        style=FIGS["fig2"]["style"],
    script:
        "../scripts/fig2.py"


rule figures_collapse_probability:
    input:
        "results/statistics/regimes.parquet",
    output:
        pdf=report(
            "figures/collapse_probability.pdf",
            caption="../report/collapse_probability.rst",
            category="Figures",
        ),
        png="figures/collapse_probability.png",
    log:
        "logs/figures/collapse_probability.log",
    benchmark:
        "benchmarks/figures/collapse_probability.tsv"
    localrule: True
    params:
        style=FIGS["fig2"]["style"],
    script:
        "../scripts/collapse_probability.py"


rule figures_collapse_scaling:
    input:
        regimes="results/statistics/regimes.parquet",
        joint="results/statistics/collapse_joint.json",
    output:
        pdf=report(
            "figures/collapse_scaling.pdf",
            caption="../report/collapse_scaling.rst",
            category="Figures",
        ),
        png="figures/collapse_scaling.png",
    log:
        "logs/figures/collapse_scaling.log",
    benchmark:
        "benchmarks/figures/collapse_scaling.tsv"
    localrule: True
    params:
        style=FIGS["fig5"]["style"],
    script:
        "../scripts/collapse_scaling.py"


rule figures_fig3:
    input:
        "results/statistics/heights.parquet",
    output:
        pdf=report("figures/fig3.pdf", caption="../report/fig3.rst", category="Figures"),
        png="figures/fig3.png",
    log:
        "logs/figures/fig3.log",
    benchmark:
        "benchmarks/figures/fig3.tsv"
    localrule: True
    params:
        style=FIGS["fig3"]["style"],
    script:
        "../scripts/fig3.py"


rule figures_fig4:
    input:
        heights="results/statistics/heights.parquet",
        peaks="results/statistics/peaks.parquet",
    output:
        pdf=report("figures/fig4.pdf", caption="../report/fig4.rst", category="Figures"),
        png="figures/fig4.png",
    log:
        "logs/figures/fig4.log",
    benchmark:
        "benchmarks/figures/fig4.tsv"
    localrule: True
    params:
        style=FIGS["fig4"]["style"],
    script:
        "../scripts/fig4.py"


rule figures_fig5:
    input:
        peaks="results/statistics/peaks.parquet",
        critical="results/statistics/critical_width.json",
        sizes="results/statistics/collapse_sizes.csv",
        joint="results/statistics/collapse_joint.json",
    output:
        pdf=report("figures/fig5.pdf", caption="../report/fig5.rst", category="Figures"),
        png="figures/fig5.png",
    log:
        "logs/figures/fig5.log",
    benchmark:
        "benchmarks/figures/fig5.tsv"
    localrule: True
    params:
        style=FIGS["fig5"]["style"],
    script:
        "../scripts/fig5.py"
