# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
import pandas as pd

from pilesim.plots import figures

i = snakemake.input
figures.fig4(pd.read_parquet(i.heights), pd.read_parquet(i.peaks), snakemake.output, snakemake.params.style)
