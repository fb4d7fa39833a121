# Stage 2: one discharge per (L, w, chunk of bank piles), and the tidy table per L.


rule discharge_chunk:
    input:
        kernels=KERNELS,
        bank="results/L{L}/piles/chunk{k}.parquet",
    output:
        table="results/L{L}/discharge/w{w}/chunk{k}.parquet",
        # wall times, apart from the results: those are the same bytes on every run
        timing="benchmarks/timing/discharge/L{L}_w{w}_chunk{k}.parquet",
    log:
        "logs/discharge/L{L}_w{w}_chunk{k}.log",
    benchmark:
        "benchmarks/discharge/L{L}_w{w}_chunk{k}.tsv"
    params:
        w=lambda wc: float(wc.w),
        physics=PHYSICS,
        protocol=DISCHARGE,
    script:
        "../scripts/discharge.py"


# Widths where they matter (widths.refine): once every pile is discharged on the coarse grid,
# sigma_h(w) there says where the peak is, and the finer widths around it join the grid of that L.
# One checkpoint for every L, not one per L: a checkpoint that finishes while grouped discharge
# jobs run (profiles/slurm groups them) makes Snakemake 9 regroup the running groups, and it then
# fails with a KeyError when they finish. After every coarse discharge, no grouped job is running.
checkpoint discharge_refine_widths:
    input:
        unpack(coarse_chunks),
    output:
        expand("results/L{L}/refined_widths.json", L=LENGTHS),
    log:
        "logs/discharge/refine_widths.log",
    benchmark:
        "benchmarks/discharge/refine_widths.tsv"
    localrule: True
    params:
        lengths=LENGTHS,
        widths=RESOLVED["widths"],
    script:
        "../scripts/refine_widths.py"


rule discharge_table:
    input:
        discharge_chunks,
    output:
        "results/L{L}/discharges.parquet",
    log:
        "logs/discharge/L{L}_table.log",
    benchmark:
        "benchmarks/discharge/L{L}_table.tsv"
    localrule: True
    script:
        "../scripts/concat_tables.py"


# Fig. 1's pile: the candidates' discharges at the figure's widths, the first pile
# that ends as the paper's panels do, and its snapshots (grains, arch, contact forces).
rule discharge_fig1_pile:
    input:
        kernels=KERNELS,
        banks=fig1_banks,
    output:
        choice=f"results/L{shown_length('fig1')}/fig1/pile.json",
        grains=fig1_snapshots(),
        contacts=fig1_snapshots("_contacts"),
    log:
        "logs/discharge/fig1_pile.log",
    benchmark:
        "benchmarks/discharge/fig1_pile.tsv"
    params:
        pile_id=FIGS["fig1"]["pile"],
        candidates=len(fig1_piles()),
        widths=[float(w) for w in fig1_widths()],
        outcomes=FIGS["fig1"]["outcomes"],
        physics=PHYSICS,
        protocol=DISCHARGE,
    script:
        "../scripts/fig1_pile.py"
