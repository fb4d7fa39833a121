# What a refined width grid buys: uniform grids against refined ones on the same discharges.


rule verification_refinement_length:
    input:
        kernels=KERNELS,
    output:
        "results/verification/refinement/L{L}.csv",
    log:
        "logs/verification/refinement_L{L}.log",
    benchmark:
        "benchmarks/verification/refinement_L{L}.tsv"
    params:
        length=lambda wc: float(wc.L),
        piles=lambda wc: study_piles("refine", wc.L),
        grids=VERIFY["refine_grids"],
        seed=config["seed"],
        replicates=STATS["bootstrap"],
        confidence=STATS["confidence"],
        protocol=DISCHARGE,
        statistics=STATS,
    script:
        "../../scripts/verification_refinement_length.py"


rule verification_refinement:
    input:
        expand("results/verification/refinement/L{L}.csv", L=REFINE_LENGTHS),
    output:
        csv=report("results/verification/refinement.csv", category="Verification"),
        md="results/verification/refinement.md",
    log:
        "logs/verification/refinement.log",
    benchmark:
        "benchmarks/verification/refinement.tsv"
    localrule: True
    script:
        "../../scripts/verification_refinement.py"
