# The configuration as run, for the report (snakemake --report report.html).


rule report_config:
    output:
        report(
            "results/config_used.yaml",
            caption="../report/config.rst",
            category="Configuration",
        ),
    log:
        "logs/report_config.log",
    benchmark:
        "benchmarks/report_config.tsv"
    localrule: True
    params:
        config=RESOLVED,
    script:
        "../scripts/config_used.py"
