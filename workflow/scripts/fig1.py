# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
import pandas as pd

from pilesim.pile import Pile
from pilesim.plots import figures

pile = Pile.read_parquet(snakemake.input.bank, pile_id=snakemake.params.pile_id)
snapshots = []
for path in snakemake.input.snapshots:
    s = pd.read_parquet(path)
    grains = s[s["grain"] >= 0]
    arch = grains.loc[grains["in_arch"], "grain"].to_numpy()
    snapshots.append({"w": float(s["w"].iloc[0]), "grains": grains, "arch": arch if arch.size else None,
                      "avalanche_size": int(s["avalanche_size"].iloc[0]),
                      "centre_height": float(s["centre_height"].iloc[0])})
figures.fig1(pile, snapshots, snakemake.output, snakemake.params.style)
