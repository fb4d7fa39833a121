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


rule discharge_table:
    input:
        discharge_chunks,
    output:
        "results/L{L}/discharges.parquet",
    log:
        "logs/discharge/L{L}_table.log",
    benchmark:
        "benchmarks/discharge/L{L}_table.tsv"
    script:
        "../scripts/concat_tables.py"


rule discharge_snapshot:
    input:
        kernels=KERNELS,
        bank=lambda wc: bank_chunk_of_pile(wc.L, FIGS["fig1"]["pile"]),
    output:
        grains="results/L{L}/snapshots/w{w}.parquet",
        contacts="results/L{L}/snapshots/w{w}_contacts.parquet",
    log:
        "logs/discharge/L{L}_snapshot_w{w}.log",
    benchmark:
        "benchmarks/discharge/L{L}_snapshot_w{w}.tsv"
    params:
        pile_id=FIGS["fig1"]["pile"],
        w=lambda wc: float(wc.w),
        physics=PHYSICS,
        protocol=DISCHARGE,
    script:
        "../scripts/snapshot.py"
