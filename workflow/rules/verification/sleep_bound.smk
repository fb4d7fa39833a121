# What sleeping grains could save in the deposition: the share of the rain's and the relaxation's
# grain-steps spent on grains that are still, under several thresholds, before any is built.


rule verification_sleep_bound:
    input:
        kernels=KERNELS,
    output:
        report("results/verification/sleep_bound.csv", category="Verification"),
    log:
        "logs/verification/sleep_bound.log",
    benchmark:
        "benchmarks/verification/sleep_bound.tsv"
    params:
        settings=of_study(VERIFY, "sleep_bound"),
        physics=PHYSICS,
        protocol=DEPOSITION,
        seed=config["seed"],
    script:
        "../../scripts/verification_sleep_bound.py"
