"""The collapse estimators tested on studies whose truth is known (docs/verification.md, "w_c from
every discharge"): synthetic studies of :mod:`.collapse_synthetic` at the default's sizes, piles and
grid, each estimated as a real one is, and

- **coverage**: how often the 95 % intervals of w_half(L) and w_inf contain the truth;
- **bias**: the mean estimate minus the truth, on all of the piles and on a quarter and a half of
  them (nested: piles 0 ... n/4 - 1, 0 ... n/2 - 1), so that a bias that grows as the bank shrinks
  shows as a drift;
- **the form's choice**: how often the rule of docs/model.md ("What 'finite' means here") finds a
  finite limit, and how often none.

``python -m pilesim.verification.collapse_coverage --studies 200 --out FILE.csv`` writes the table.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np
import pandas as pd

from ..analysis import collapse, scaling
from ..io import write_csv
from . import collapse_synthetic as synthetic

TRUTHS = {"paper_like": synthetic.paper_like_truth, "unbounded": synthetic.unbounded_truth}
FRACTIONS = (0.25, 0.5, 1.0)


def subset(discharges: pd.DataFrame, fraction: float) -> pd.DataFrame:
    """The first ceil(fraction n) piles of every size."""
    keep = []
    for _, d in discharges.groupby("L"):
        ids = np.sort(d["pile_id"].unique())
        keep.append(d[d["pile_id"].isin(ids[: int(np.ceil(fraction * ids.size))])])
    return pd.concat(keep, ignore_index=True)


def estimate(discharges, link: str, replicates: int, seed: int, forms) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """The per-size rows and the joint fit (its quantities' rows and comparison) of one study."""
    sizes = pd.DataFrame(
        [
            collapse.size_estimate(discharges, length, link, replicates, seed)[0]
            for length in sorted(discharges["L"].unique())
        ]
    )
    joint, summary = scaling.joint_estimate(discharges, sizes, link, replicates, seed, forms=forms, profiles=False)
    return sizes, joint, summary


def study_rows(
    study: int, truth: str, discharges, link: str, replicates: int, seed: int, forms, fractions=FRACTIONS
) -> list[dict]:
    """One row per (fraction, quantity) of one study: estimate, interval, truth, covered."""
    critical, _ = TRUTHS[truth]()
    rows = []
    for fraction in fractions:
        sizes, joint, summary = estimate(subset(discharges, fraction), link, replicates, seed, forms)
        part = [
            {
                "quantity": f"w_half_{int(r.L)}",
                "estimate": r.w_half if r.located else np.nan,
                "lo": getattr(r, "w_half_lo", np.nan) if r.located else np.nan,
                "hi": getattr(r, "w_half_hi", np.nan) if r.located else np.nan,
                "truth": float(critical(r.L)),
            }
            for r in sizes.itertuples()
        ]
        limit = float(critical(1e12))
        part += [
            {"quantity": f"w_inf_{r.form}", "estimate": r.estimate, "lo": r.lo, "hi": r.hi, "truth": limit}
            for r in joint[joint["quantity"] == "w_inf"].itertuples()
        ]
        part.append({"quantity": "aic_gap", "estimate": summary.get("aic_finite_minus_unbounded", np.nan)})
        rows += [dict(row, study=study, truth_name=truth, fraction=fraction) for row in part]
    return rows


def run(
    studies: int,
    seed: int = 51,
    truth: str = "paper_like",
    replicates: int = 199,
    link: str = "probit",
    forms=("inverse_L",),
    piles=None,
    fractions=FRACTIONS,
) -> pd.DataFrame:
    """Every study's rows; study i draws from the stream (seed, i), so adding studies keeps the others."""
    critical, delta = TRUTHS[truth]()
    rows = []
    for i in range(studies):
        rng = np.random.default_rng([seed, i])
        d = synthetic.draw_study(rng, critical, delta, piles=piles)
        rows += study_rows(i, truth, d, link, replicates, seed + i, forms, fractions)
    out = pd.DataFrame(rows)
    out["covered"] = (out["lo"] <= out["truth"]) & (out["truth"] <= out["hi"])
    return out


def summary(rows: pd.DataFrame) -> pd.DataFrame:
    """Per (truth, fraction, quantity): studies, located, with an interval, coverage, bias with its
    standard error and one study's sd; for ``aic_gap`` the shares the rule calls finite and without
    limit."""
    out = []
    for (truth, fraction, quantity), g in rows.groupby(["truth_name", "fraction", "quantity"], sort=False):
        located = g["estimate"].notna()
        row = {"truth": truth, "fraction": fraction, "quantity": quantity, "studies": int(len(g))}
        row.update({"located": int(located.sum()), "mean": float(g["estimate"].mean())})
        if quantity == "aic_gap":
            # the rule of docs/model.md: finite when the best finite form's AIC is 2 below the best
            # unbounded one's, without limit when the reverse, else not decided
            row["finite"] = float((g["estimate"] <= -2.0).mean())
            row["without_limit"] = float((g["estimate"] >= 2.0).mean())
        else:
            err = (g["estimate"] - g["truth"])[located]
            with_interval = located & g["lo"].notna() & g["hi"].notna()
            row["with_interval"] = int(with_interval.sum())
            row["coverage"] = float(g["covered"][with_interval].mean()) if with_interval.any() else np.nan
            row["bias"] = float(err.mean())
            row["sd"] = float(err.std(ddof=1))
            row["bias_se"] = row["sd"] / np.sqrt(max(err.size, 1))
        out.append(row)
    return pd.DataFrame(out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.verification.collapse_coverage", description=__doc__)
    ap.add_argument("--studies", type=int, default=200)
    ap.add_argument("--truth", choices=sorted(TRUTHS), default="paper_like")
    ap.add_argument("--replicates", type=int, default=199)
    ap.add_argument("--seed", type=int, default=51)
    ap.add_argument("--forms", nargs="+", default=["inverse_L"], choices=sorted(scaling.FORMS))
    ap.add_argument("--out", required=True)
    args = ap.parse_args(argv)
    rows = run(args.studies, args.seed, args.truth, args.replicates, forms=tuple(args.forms))
    write_csv(summary(rows), args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
