# Stability: stiff contacts (k_n up to 1e6, two k_t/k_n), and the measured stability bound against
# the derived one.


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
        settings=of_study(VERIFY, "stability"),
    script:
        "../../scripts/verification_stability.py"
