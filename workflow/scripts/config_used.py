# Thin: unpack snakemake, call pilesim.
from pilesim import pipeline

pipeline.setup_logging(snakemake.log[0])
import yaml

from pilesim.pile import atomic_write


def write(tmp):
    with open(tmp, "w") as fh:
        yaml.safe_dump(dict(snakemake.params.config), fh, sort_keys=True)


atomic_write(snakemake.output[0], write)
