"""``python -m pilesim.cost``: the prediction of one configuration, as JSON."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import yaml

from .. import cost
from .calibration import Calibration
from .prediction import predict


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.cost", description=cost.__doc__.splitlines()[0])
    ap.add_argument("--configfile", default="config/paper.yaml", help="the configuration to predict")
    ap.add_argument("--results", default="results", help="results/ of the calibration run")
    ap.add_argument("--benchmarks", default="benchmarks", help="benchmarks/ of the calibration run")
    ap.add_argument("--cores", type=int, default=256, help="P: cores available at once")
    ap.add_argument(
        "--group-size",
        type=int,
        default=None,
        help="at most N discharge chunks per cluster job, each of the costliest (1: no groups, a local run); "
        "by default the SLURM profile's groups: one bank chunk at every coarse width, then at its refined widths",
    )
    args = ap.parse_args(argv)
    with open(args.configfile) as fh:
        config = yaml.safe_load(fh)
    cal = Calibration(Path(args.results), Path(args.benchmarks))
    out = predict(config, cal, args.cores, args.group_size)
    out["configfile"] = args.configfile
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
