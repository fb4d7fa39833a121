# pilesim: the discharge of a 2-D granular pile through a hole in its floor
# (Magalhaes, Moreira & Atman, Phys. Rev. E).  Rules chain: deposition -> bank
# of piles -> one discharge per outlet width -> statistics -> Figs 1-5 -> the
# comparison with the paper.
from snakemake.utils import min_version, validate

from pilesim.config import numbers_from_text

min_version("9.0")


# The default study; --configfile and --config update it, key by key (Snakemake's
# documented behaviour); --replace-workflow-config replaces it instead.
configfile: "config/config.yaml"


# items of --config lists and mappings arrive as text: read numbers as numbers
config.update(numbers_from_text(config))
validate(config, "config/schema.yaml")


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/deposit.smk"
include: "workflow/rules/discharge.smk"
include: "workflow/rules/statistics.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/comparison.smk"
include: "workflow/rules/report.smk"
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
