# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
import pandas as pd

from pilesim.plots import figures

figures.fig3(pd.read_parquet(snakemake.input[0]), snakemake.output, snakemake.params.style)
