# Thin: unpack snakemake, call pilesim.verification for the rule that runs it.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.verification(snakemake.rule, dict(snakemake.input), dict(snakemake.params), snakemake.output[0])
