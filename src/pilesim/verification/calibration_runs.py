"""The calibration rule's runs (docs/reproduction.md, "The calibration rule", item 2): each candidate
reading deposits the same piles (seed 2010, piles 0 ... n - 1 per L) and every pile is one row of
docs/calibration_piles.csv, which :mod:`.calibration` judges.

``python -m pilesim.verification.calibration_runs CHOICE --out FILE [--lengths ...] [--piles ...]``
deposits one candidate's piles (a combination of two is ``a+b``) and writes its rows atomically.
"""

from __future__ import annotations

import argparse
import math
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
    and CPU seconds, its centre height and the highest release and the deepest overlap of its rain. The
    engine is compiled first (a small pile, not recorded), so that no pile's seconds hold the compilation,
    and the cost is read from CPU seconds: the wall also counts whatever else shares the cores."""
    params = candidate_params(choice)
    deposit(10.0, seed, params, pile_id=0)
    rows = []
    for length, count in piles.items():
        for k in range(count):
            wall0, cpu0 = time.perf_counter(), time.process_time()
            pile = deposit(float(length), seed, params, pile_id=k)
            wall, cpu = time.perf_counter() - wall0, time.process_time() - cpu0
            layers, a = pile.meta["rain_layers"], pile.arrays()
            rows.append(
                {
                    "choice": choice,
                    "L": float(length),
                    "pile": k,
                    "N": pile.n,
                    "equilibrium": bool(pile.meta["equilibrium"]),
                    "wall_s": round(wall, 3),
                    "cpu_s": round(cpu, 3),
                    "centre_height": centre_height(a["positions"][:, 0], a["positions"][:, 1], a["diameters"]),
                    "release_max": max(layers["release_height"]),
                    "peak_overlap": pile.meta["peak_overlap"],
                }
            )
    return pd.DataFrame(rows)


def rain_effect(piles: pd.DataFrame) -> pd.DataFrame:
    """The corrected rain against the one before it on the same piles (docs/rain_release_piles.csv:
    one row per pile and ``rain``, ``before`` or ``after``): per L the piles, N and h/L before and
    after with their standard errors, the paired shifts, the highest release after, and the deepest
    overlap of the rain before and after."""
    rows = []
    for length, g in piles.groupby("L"):
        b = g[g["rain"] == "before"].set_index("pile")
        a = g[g["rain"] == "after"].set_index("pile")
        common = b.index.intersection(a.index)
        b, a = b.loc[common], a.loc[common]
        dn, dh = a["N"] - b["N"], (a["centre_height"] - b["centre_height"]) / length
        root = math.sqrt(len(common))
        rows.append(
            {
                "L": float(length),
                "piles": len(common),
                "N_before": b["N"].mean(),
                "N_before_se": b["N"].std(ddof=1) / root,
                "N_after": a["N"].mean(),
                "N_after_se": a["N"].std(ddof=1) / root,
                "N_shift": dn.mean(),
                "N_shift_se": dn.std(ddof=1) / root,
                "h_over_L_before": (b["centre_height"] / length).mean(),
                "h_over_L_after": (a["centre_height"] / length).mean(),
                "h_over_L_shift": dh.mean(),
                "h_over_L_shift_se": dh.std(ddof=1) / root,
                "release_max_after": a["release_max"].max(),
                "overlap_max_before": b["peak_overlap"].max(),
                "overlap_max_after": a["peak_overlap"].max(),
                "at_rest": bool(a["equilibrium"].all() and b["equilibrium"].all()),
            }
        )
    return pd.DataFrame(rows)


def rain_effect_markdown(piles: pd.DataFrame) -> str:
    t = rain_effect(piles)
    lines = [
        "| L | piles | N before | N after | shift | h/L before → after | shift | highest release after "
        "| deepest overlap before → after |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in t.itertuples():
        lines.append(
            f"| {r.L:g} | {r.piles} | {r.N_before:.1f} ± {r.N_before_se:.1f} | {r.N_after:.1f} ± {r.N_after_se:.1f} "
            f"| {r.N_shift:+.1f} ± {r.N_shift_se:.1f} | {r.h_over_L_before:.3f} → {r.h_over_L_after:.3f} "
            f"| {r.h_over_L_shift:+.4f} ± {r.h_over_L_shift_se:.4f} | {r.release_max_after:g} "
            f"| {r.overlap_max_before:.3f} → {r.overlap_max_after:.3f} |"
        )
    return "\n".join(lines) + "\n"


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
