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
        steps=VERIFY["leaves_out_steps"],
        free_fall_length=VERIFY["free_fall_length"],
        seeds=VERIFY["seeds"],
    script:
        "../../scripts/verification_leaves_out.py"
