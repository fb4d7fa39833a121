# N, the grains per pile, under each open choice of the deposition protocol, against the paper's.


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
        settings=of_study(VERIFY, "pile_count"),
        seed=config["seed"],
    script:
        "../../scripts/verification_pile_count.py"
