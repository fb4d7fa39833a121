# What each scene leaves out: each skipped piece of work, its wall time skipped and done (and the
# work counted where it can be), and whether the results agree.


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
        settings=of_study(VERIFY, "leaves_out"),
    script:
        "../../scripts/verification_leaves_out.py"
