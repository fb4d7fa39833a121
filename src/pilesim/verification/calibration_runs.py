"""The calibration rule's runs (docs/reproduction.md, "The calibration rule", item 2): each candidate
reading deposits the same piles (seed 2010, piles 0 ... n - 1 per L) and every pile is one row of
docs/calibration_piles.csv, which :mod:`.calibration` judges.

``python -m pilesim.verification.calibration_runs CHOICE --out FILE [--lengths ...] [--piles ...]``
deposits one candidate's piles (a combination of two is ``a+b``) and writes its rows atomically.
"""

from __future__ import annotations

import argparse
import sys
import time

import pandas as pd

from ..deposition import deposit
from ..discharge import centre_height
from ..io import write_csv
from ..params import Params

#: each reading of the paper's text as the Params values it changes (docs/model.md, "Readings of the
#: paper"); "default" is Params' own default, the reading of 0.1.0 ... 0.3.0 (the scenario `literal`)
READINGS: dict[str, dict] = {
    "default": {},
    "stack_units": {"force_unit": "stack"},
    "tangential_printed": {"tangential_law": "printed"},
    "damping_lightest": {"damping_mass": "lightest"},
    "damping_heaviest": {"damping_mass": "heaviest"},
    "dispersion_sd": {"diameter_min": 0.9134, "diameter_max": 1.0866},
    "clip_tensile": {"clip_tensile": True},
}
#: the rule's piles per L (item 2): a standard error of at most 3 % of N at the default's spreads
RULE_PILES = {25.0: 48, 50.0: 16, 75.0: 8, 100.0: 6, 125.0: 8}
RULE_SEED = 2010


def candidate_params(choice: str) -> Params:
    """The Params of a candidate: one reading, or two joined by '+' (never two values of one key)."""
    values: dict = {}
    for part in choice.split("+"):
        if part not in READINGS:
            raise ValueError(f"unknown candidate reading {part!r}; one of {sorted(READINGS)}")
        clash = set(values) & set(READINGS[part])
        if clash:
            raise ValueError(f"candidate {choice!r} sets {sorted(clash)} twice")
        values.update(READINGS[part])
    return Params(**values)


def deposit_candidate(choice: str, piles: dict[float, int], seed: int = RULE_SEED) -> pd.DataFrame:
    """One row per deposited pile of ``choice``: N, whether it reached the bank's equilibrium, its wall
    seconds on one core, its centre height and the highest release and the deepest overlap of its rain."""
    params = candidate_params(choice)
    rows = []
    for length, count in piles.items():
        for k in range(count):
            wall0 = time.perf_counter()
            pile = deposit(float(length), seed, params, pile_id=k)
            wall = time.perf_counter() - wall0
            layers, a = pile.meta["rain_layers"], pile.arrays()
            rows.append(
                {
                    "choice": choice,
                    "L": float(length),
                    "pile": k,
                    "N": pile.n,
                    "equilibrium": bool(pile.meta["equilibrium"]),
                    "wall_s": round(wall, 3),
                    "centre_height": centre_height(a["positions"][:, 0], a["positions"][:, 1], a["diameters"]),
                    "release_max": max(layers["release_height"]),
                    "peak_overlap": pile.meta["peak_overlap"],
                }
            )
    return pd.DataFrame(rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.verification.calibration_runs", description=__doc__)
    ap.add_argument("choice", help="a reading, or two joined by '+': " + ", ".join(READINGS))
    ap.add_argument("--out", required=True, help="the CSV to write (one row per pile)")
    ap.add_argument("--lengths", type=float, nargs="+", default=list(RULE_PILES), help="the sizes to run")
    ap.add_argument("--piles", type=int, nargs="+", default=None, help="piles per size (default: the rule's)")
    ap.add_argument("--seed", type=int, default=RULE_SEED)
    args = ap.parse_args(argv)
    counts = args.piles or [RULE_PILES.get(length, 8) for length in args.lengths]
    if len(counts) != len(args.lengths):
        ap.error("--piles needs one count per length")
    try:
        candidate_params(args.choice)
    except ValueError as exc:
        ap.error(str(exc))
    table = deposit_candidate(args.choice, dict(zip(args.lengths, counts)), args.seed)
    write_csv(table, args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
