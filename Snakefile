# pilesim: the discharge of a 2-D granular pile through a hole in its floor
# (Magalhaes, Moreira & Atman, Phys. Rev. E).  Rules chain: deposition -> bank
# of piles -> one discharge per outlet width -> statistics -> Figs 1-5 -> the
# comparison with the paper.
from snakemake.utils import min_version

min_version("9.0")


# The default study; --configfile and --config update it, key by key (Snakemake's
# documented behaviour); --replace-workflow-config replaces it instead.
configfile: "config/config.yaml"


# the study (what a scenario copies), then what is built on it
include: "workflow/study.smk"
include: "workflow/rules/verification.smk"
include: "workflow/rules/movies.smk"
include: "workflow/rules/scenarios.smk"
include: "workflow/rules/beyond.smk"


rule all:
    default_target: True
    input:
        FIGURES,
        COMPARISON,
        "results/summary.csv",
        "results/summary.md",
        "results/config_used.yaml",
    localrule: True
