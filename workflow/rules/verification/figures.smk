# The figures of the work-precision, statistical-accuracy and w_c-against-piles studies.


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
            caption="../../report/verification.rst",
            category="Verification",
        ),
    log:
        "logs/verification/figures.log",
    benchmark:
        "benchmarks/verification/figures.tsv"
    localrule: True
    script:
        "../../scripts/verification_figures.py"
