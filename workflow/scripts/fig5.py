# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
import json

import pandas as pd

from pilesim.plots import figures

i = snakemake.input
with open(i.critical) as fh:
    critical = json.load(fh)
figures.fig5(pd.read_parquet(i.peaks), critical, snakemake.output, snakemake.params.style)
