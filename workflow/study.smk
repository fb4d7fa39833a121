# The study itself: deposition -> bank of piles -> one discharge per outlet width ->
# statistics -> Figs 1-5 -> the comparison with the paper.  The Snakefile includes it, and
# each named scenario runs it again as a Snakemake module (workflow/rules/scenarios.smk): a
# scenario copies these rules only, never verification, movies or beyond.
from snakemake.utils import validate

from pilesim.config import numbers_from_text

# items of --config lists and mappings arrive as text: read numbers as numbers
config.update(numbers_from_text(config))
validate(config, "../config/schema.yaml")


report: "report/workflow.rst"


include: "rules/common.smk"
include: "rules/deposit.smk"
include: "rules/discharge.smk"
include: "rules/statistics.smk"
include: "rules/collapse.smk"
include: "rules/figures.smk"
include: "rules/comparison.smk"
include: "rules/report.smk"
