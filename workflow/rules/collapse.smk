# Stage 3b: the collapse probability of every discharge -> w_half(L) per size and the joint fit
# over L (four forms of w_c(L), w_c(inf), the transition's sharpening theta, predictions).


rule collapse:
    input:
        expand("results/L{L}/discharges.parquet", L=LENGTHS),
    output:
        sizes="results/statistics/collapse_sizes.csv",
        replicates="results/statistics/collapse_bootstrap.parquet",
        joint="results/statistics/collapse_joint.csv",
        summary="results/statistics/collapse_joint.json",
    log:
        "logs/statistics/collapse.log",
    benchmark:
        "benchmarks/statistics/collapse.tsv"
    localrule: True
    params:
        link=STATS["collapse_link"],
        replicates=STATS["bootstrap"],
        confidence=STATS["confidence"],
        seed=config["seed"],
    script:
        "../scripts/collapse.py"
