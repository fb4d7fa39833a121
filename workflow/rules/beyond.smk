# Beyond the paper (snakemake --cores 2 beyond): the base study and every named
# scenario side by side -- critical width per study, crystalline order of the bank
# piles, finite against vanishing critical width, blocking arches.
STUDIES = ["base", *SCENARIOS]
BEYOND_TABLES = {
    name: f"results/beyond/{name}.csv"
    for name in ("scenarios", "order", "clogging", "arches")
}
BEYOND_FIGURES = {
    name: [f"figures/beyond/{name}.pdf", f"figures/beyond/{name}.png"]
    for name in ("critical_width", "mean_height", "order", "clogging", "arches")
}


rule beyond_analysis:
    input:
        all_study_files,
    output:
        findings="results/beyond/findings.md",
        tables=list(BEYOND_TABLES.values()),
        figures=[path for paths in BEYOND_FIGURES.values() for path in paths],
    log:
        "logs/beyond/analysis.log",
    benchmark:
        "benchmarks/beyond/analysis.tsv"
    localrule: True
    params:
        studies={study: study_files(study) for study in STUDIES},
        replicates=config["beyond"]["bootstrap"],
        confidence=STATS["confidence"],
        seed=config["seed"],
        out={**BEYOND_TABLES, "findings": "results/beyond/findings.md"},
        figures=BEYOND_FIGURES,
        style=config["beyond"]["style"],
    script:
        "../scripts/beyond_analysis.py"


rule beyond:
    input:
        rules.beyond_analysis.output,
        [f"scenarios/{name}/results/summary.md" for name in SCENARIOS],
        [f"scenarios/{name}/results/paper_comparison.md" for name in SCENARIOS],
    localrule: True
