# Stage 3: F(s) and its regimes, <h>/L and sigma_h/L with bootstrap intervals, peak fits -> w_c(L),
# the finite-size extrapolation -> w_c(inf), and the summary table.


rule statistics_cdf:
    input:
        expand("results/L{L}/discharges.parquet", L=LENGTHS),
    output:
        "results/statistics/avalanche_cdf.parquet",
    log:
        "logs/statistics/cdf.log",
    benchmark:
        "benchmarks/statistics/cdf.tsv"
    localrule: True
    script:
        "../scripts/cdf.py"


rule statistics_heights:
    input:
        expand("results/L{L}/discharges.parquet", L=LENGTHS),
    output:
        table="results/statistics/heights.parquet",
        replicates="results/statistics/sigma_bootstrap.parquet",
    log:
        "logs/statistics/heights.log",
    benchmark:
        "benchmarks/statistics/heights.tsv"
    localrule: True
    params:
        replicates=STATS["bootstrap"],
        confidence=STATS["confidence"],
        seed=config["seed"],
    script:
        "../scripts/heights.py"


rule statistics_regimes:
    input:
        expand("results/L{L}/discharges.parquet", L=LENGTHS),
    output:
        table="results/statistics/regimes.parquet",
        boundaries="results/statistics/regime_boundaries.csv",
    log:
        "logs/statistics/regimes.log",
    benchmark:
        "benchmarks/statistics/regimes.tsv"
    localrule: True
    params:
        replicates=STATS["bootstrap"],
        confidence=STATS["confidence"],
        seed=config["seed"],
    script:
        "../scripts/regimes.py"


rule statistics_peaks:
    input:
        table="results/statistics/heights.parquet",
        replicates="results/statistics/sigma_bootstrap.parquet",
    output:
        table="results/statistics/peaks.parquet",
        replicates="results/statistics/critical_width_bootstrap.parquet",
    log:
        "logs/statistics/peaks.log",
    benchmark:
        "benchmarks/statistics/peaks.tsv"
    localrule: True
    # the bootstrap's peak fits are independent: up to 4 cores, capped by --cores (a local rule:
    # on a cluster it runs beside Snakemake itself, capped by --local-cores)
    threads: 4
    params:
        model=STATS["peak"],
        window=STATS["peak_window"],
        confidence=STATS["confidence"],
        error_scale=STATS["w_c_error_scale"],
        weights=STATS["peak_weights"],
    script:
        "../scripts/peaks.py"


rule statistics_critical_width:
    input:
        table="results/statistics/peaks.parquet",
        replicates="results/statistics/critical_width_bootstrap.parquet",
    output:
        "results/statistics/critical_width.json",
    log:
        "logs/statistics/critical_width.log",
    benchmark:
        "benchmarks/statistics/critical_width.tsv"
    localrule: True
    params:
        confidence=STATS["confidence"],
    script:
        "../scripts/critical_width.py"


rule statistics_summary:
    input:
        banks=expand("results/L{L}/bank.parquet", L=LENGTHS),
        peaks="results/statistics/peaks.parquet",
        critical="results/statistics/critical_width.json",
        sizes="results/statistics/collapse_sizes.csv",
        joint="results/statistics/collapse_joint.json",
        quantities="results/statistics/collapse_joint.csv",
    output:
        csv="results/summary.csv",
        md=report(
            "results/summary.md", caption="../report/summary.rst", category="Summary"
        ),
    log:
        "logs/statistics/summary.log",
    benchmark:
        "benchmarks/statistics/summary.tsv"
    localrule: True
    script:
        "../scripts/summary.py"
