# pilesim: the discharge of a 2-D granular pile through a hole in its floor
# (Magalhaes, Moreira & Atman, Phys. Rev. E).  Rules chain: deposition -> bank
# of piles -> one discharge per outlet width -> statistics -> Figs 1-5.
from snakemake.utils import min_version, validate

min_version("9.0")


# --configfile FILE replaces the default instead of being merged into it:
# keys a study omits take the package defaults, never the default study's values.
if not workflow.overwrite_configfiles:

    configfile: "config/config.yaml"


validate(config, "config/schema.yaml")


include: "workflow/rules/common.smk"
include: "workflow/rules/deposit.smk"
include: "workflow/rules/discharge.smk"
include: "workflow/rules/statistics.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/report.smk"
include: "workflow/rules/verification.smk"


rule all:
    default_target: True
    input:
        FIGURES,
        "results/summary.csv",
        "results/summary.md",
        "results/config_used.yaml",
