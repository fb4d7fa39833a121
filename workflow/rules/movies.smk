# A discharge to watch: snakemake --cores 2 movies/L75_w4.2_pile0.gif (or .mp4 where ffmpeg is
# installed).  Frames are recorded in this rule only: the study's discharges record none.


rule movie:
    input:
        kernels=KERNELS,
        bank=lambda wc: bank_chunk_of_pile(wc.L, wc.pile),
    output:
        "movies/L{L}_w{w}_pile{pile}.{ext}",
    log:
        "logs/movies/L{L}_w{w}_pile{pile}_{ext}.log",
    benchmark:
        "benchmarks/movies/L{L}_w{w}_pile{pile}_{ext}.tsv"
    wildcard_constraints:
        pile=r"[0-9]+",
        ext="gif|mp4",
    params:
        pile_id=lambda wc: int(wc.pile),
        w=lambda wc: float(wc.w),
        physics=PHYSICS,
        protocol=DISCHARGE,
    script:
        "../scripts/movie.py"
