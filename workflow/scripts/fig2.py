# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
import pandas as pd

from pilesim.plots import figures

p = snakemake.params
figures.fig2(pd.read_parquet(snakemake.input[0]), p.length, p.widths, snakemake.output, p.style)
