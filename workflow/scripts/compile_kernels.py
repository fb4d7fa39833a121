# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
pipeline.compile_kernels(snakemake.output[0])
