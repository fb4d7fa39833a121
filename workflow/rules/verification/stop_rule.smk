# The discharge's stop rule (neighbourhood margin, creep tolerance) against a fixed run of its
# time cap.


rule verification_stop_rule:
    input:
        kernels=KERNELS,
    output:
        table=report("results/verification/stop_rule.csv", category="Verification"),
        summary=report(
            "results/verification/stop_rule_summary.csv", category="Verification"
        ),
        bound=report(
            "results/verification/stop_rule_bound.csv", category="Verification"
        ),
    log:
        "logs/verification/stop_rule.log",
    benchmark:
        "benchmarks/verification/stop_rule.tsv"
    params:
        settings=of_study(VERIFY, "stop_rule"),
        widths=[float(w) for w in WIDTHS],
        seed=config["seed"],
        protocol=DISCHARGE,
    script:
        "../../scripts/verification_stop_rule.py"
