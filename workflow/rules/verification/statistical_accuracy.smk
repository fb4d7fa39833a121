# Statistical accuracy: what the paper's observables do when a numerical knob moves (N(L) and
# <h>/L at three widths), and what more piles buy.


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
        settings=of_study(VERIFY, "statistical_accuracy"),
        seed=config["seed"],
    script:
        "../../scripts/verification_statistical_accuracy.py"
