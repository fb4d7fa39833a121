# Extreme cases: w = 0, w >= L, w below the smallest grain, tiny L, mu = 0 and 10, k_t = 0, equal
# grains, one grain, heavy and mild initial overlaps, negative or non-finite input.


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
        "../../scripts/verification_extreme_cases.py"
