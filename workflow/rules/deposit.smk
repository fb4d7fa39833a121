# Stage 1: pile deposition, in chunks of piles -> the bank shared by every width.


rule deposit_compile_kernels:
    output:
        KERNELS,
        # the machine the run starts on, for the provenance line of `pilesim readme`
        machine="benchmarks/machine.json",
    log:
        "logs/deposit_compile_kernels.log",
    benchmark:
        "benchmarks/deposit_compile_kernels.tsv"
    params:
        # an edit to any kernel changes the hash: the physics downstream reruns
        kernel_hash=KERNEL_HASH,
        numerics=NUMERICS,
    script:
        "../scripts/compile_kernels.py"


rule deposit_chunk:
    input:
        kernels=KERNELS,
    output:
        bank="results/L{L}/piles/chunk{k}.parquet",
        # wall times, apart from the bank: the bank's bytes are the same on every run
        timing="benchmarks/timing/deposit/L{L}_chunk{k}.parquet",
    log:
        "logs/deposit/L{L}_chunk{k}.log",
    benchmark:
        "benchmarks/deposit/L{L}_chunk{k}.tsv"
    priority: 10  # deposit first: discharges then keep both cores busy to the end
    params:
        length=lambda wc: float(wc.L),
        pile_ids=lambda wc: piles_of_chunk(wc.L, wc.k),
        seed=config["seed"],
        physics=PHYSICS,
        protocol=DEPOSITION,
    script:
        "../scripts/deposit.py"


rule deposit_bank_table:
    input:
        bank_chunks,
    output:
        "results/L{L}/bank.parquet",
    log:
        "logs/deposit/L{L}_bank_table.log",
    benchmark:
        "benchmarks/deposit/L{L}_bank_table.tsv"
    localrule: True
    script:
        "../scripts/bank_table.py"
