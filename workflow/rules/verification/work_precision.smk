# Work-precision: the error of each analytic scene against the wall time it cost, per numerical
# knob (the time step, the skin).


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
        "../../scripts/verification_work_precision.py"
