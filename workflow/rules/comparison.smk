# Stage 5: the paper, side by side -- every claim it makes judged once, where it makes it,
# against its numbers as printed.  The paper's values are a versioned data file of the package (an input:
# editing it reruns this rule alone).
from pilesim.io import paper_values_path


rule comparison_paper:
    input:
        paper=paper_values_path(),
        banks=expand("results/L{L}/bank.parquet", L=LENGTHS),
        discharges=expand("results/L{L}/discharges.parquet", L=LENGTHS),
        peaks="results/statistics/peaks.parquet",
        peak_replicates="results/statistics/critical_width_bootstrap.parquet",
        critical="results/statistics/critical_width.json",
        boundaries="results/statistics/regime_boundaries.csv",
        joint="results/statistics/collapse_joint.csv",
        joint_summary="results/statistics/collapse_joint.json",
    output:
        csv=report(
            "results/paper_comparison.csv",
            caption="../report/paper_comparison.rst",
            category="Summary",
            labels={"table": "the paper, side by side"},
        ),
        md=report(
            "results/paper_comparison.md",
            caption="../report/paper_comparison.rst",
            category="Summary",
            labels={"table": "the paper, side by side (markdown)"},
        ),
    log:
        "logs/comparison/paper.log",
    benchmark:
        "benchmarks/comparison/paper.tsv"
    localrule: True
    params:
        replicates=STATS["bootstrap"],
        confidence=STATS["confidence"],
        seed=config["seed"],
    script:
        "../scripts/paper_comparison.py"
