"""Does w_half(L) have the error its interval claims? Batch means of a study's own bank, for the
estimator of every discharge (docs/model.md, "The collapse probability").

The σ_h peak's batch study (:mod:`.critical_width_batches`) found its batches scattering wider than
their bootstrap and set a widening. This is the same test of the collapse probability's w_half(L),
with no widening: the bank split into disjoint batches of consecutive piles per L (per-pile seeds
make them independent banks), each batch's w_half fitted as the collapse stage fits the whole bank
(the same link, replicates and seed), its claimed standard error read from its own 95 % interval
(the studentised pile bootstrap: half its width over z). Per L and pooled over L
(docs/reproduction.md, "w_c from every discharge: the batches' test"):

* against the batches' own errors: chi^2 = sum((w_b - w_bar)^2 / se_b^2), w_bar their
  inverse-variance mean, on b - 1 degrees of freedom;
* against the whole bank's: b batches of 1/b of its piles scatter with variance b se^2 if the whole
  bank's error se is right, chi^2 = sum((w_b - mean)^2) / (b se^2) on b - 1.

Each chi^2 is judged against chi^2_dof's central 95 % range: above it the errors are too narrow,
below it too wide.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from ..analysis import collapse as cp
from .critical_width_batches import batch_piles, ratios


def claimed_se(lo: float, hi: float, confidence: float = 0.95) -> float:
    """The standard error an interval claims: half its width over the two-sided normal quantile."""
    return float((hi - lo) / (2.0 * stats.norm.ppf(0.5 * (1.0 + confidence))))


def batch_half_widths(
    discharges: pd.DataFrame, link: str, batches: int, replicates: int, seed: int, confidence: float = 0.95
) -> pd.DataFrame:
    """One row per (L, batch): its piles (count, first and last id), its w_half with its interval and
    the error that interval claims, or NaN with the reason the fit gives none (``why_not``)."""
    rows = []
    for length in sorted(discharges["L"].unique()):
        d = discharges[discharges["L"] == length]
        for b, ids in enumerate(batch_piles(d["pile_id"], batches)):
            row = {"L": float(length), "batch": b, "piles": int(ids.size), "first_pile": -1, "last_pile": -1}
            row |= {"w_half": np.nan, "lo": np.nan, "hi": np.nan, "se": np.nan, "why_not": ""}
            if ids.size:
                row |= {"first_pile": int(ids[0]), "last_pile": int(ids[-1])}
            fit, _ = cp.size_estimate(
                d[d["pile_id"].isin(ids)], float(length), link, replicates, seed, confidence, profiles=False
            )
            lo, hi = fit.get("w_half_lo", np.nan), fit.get("w_half_hi", np.nan)
            if not fit["located"]:
                row["why_not"] = fit["why_not"]
            elif not (np.isfinite(lo) and np.isfinite(hi)):
                few = ids.size < cp.MIN_INTERVAL_PILES
                row["why_not"] = (
                    f"no interval ({'fewer than 5 piles' if few else 'unbounded: replicates ran to a bound'})"
                )
            else:
                row |= {"w_half": fit["w_half"], "lo": lo, "hi": hi, "se": claimed_se(lo, hi, confidence)}
            rows.append(row)
    return pd.DataFrame(rows)


def central_range(dof: int, confidence: float = 0.95) -> tuple[float, float]:
    """chi^2_dof's central ``confidence`` range; NaN without a degree of freedom."""
    if dof <= 0:
        return np.nan, np.nan
    q = 0.5 * (1.0 - confidence)
    return float(stats.chi2.ppf(q, dof)), float(stats.chi2.ppf(1.0 - q, dof))


def _verdicts(row: dict, own_dof: int, confidence: float) -> dict:
    """Each chi^2's central range and whether it lies inside ("within"), above ("too narrow") or
    below it ("too wide")."""
    out = {}
    for name, dof in (("whole", row["dof"]), ("own", own_dof)):
        lo, hi = central_range(dof, confidence)
        stat = row[f"chi2_{name}"]
        verdict = "" if not np.isfinite(stat) else "too narrow" if stat > hi else "too wide" if stat < lo else "within"
        out |= {f"chi2_{name}_lo": lo, f"chi2_{name}_hi": hi, f"verdict_{name}": verdict}
    return out


def batch_half_summary(batches: pd.DataFrame, sizes: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """Per L: the batches with a w_half, their mean and spread, the whole bank's w_half and the error
    its interval claims (``sizes``: the collapse stage's table), chi^2 against the whole bank's error
    and against the batches' own, each with its ratio sqrt(chi^2/dof), p, central range and verdict. A
    last row (L NaN) pools each chi^2 over the L that have its degrees of freedom."""
    whole = sizes.set_index("L")
    rows = []
    for length, g in batches.groupby("L"):
        g = g[np.isfinite(g["w_half"])]
        w, se, n = g["w_half"].to_numpy(float), g["se"].to_numpy(float), len(g)
        row = {"L": float(length), "batches": int((batches["L"] == length).sum()), "batches_with_w_half": n}
        row["piles_per_batch"] = int(batches.loc[batches["L"] == length, "piles"].min())
        at = whole.loc[float(length)] if float(length) in whole.index else {}
        located = (
            bool(len(at)) and np.isfinite(at.get("w_half_lo", np.nan)) and np.isfinite(at.get("w_half_hi", np.nan))
        )
        se_whole = claimed_se(at["w_half_lo"], at["w_half_hi"], confidence) if located else np.nan
        row |= {
            "mean_w_half": float(w.mean()) if n else np.nan,
            "sd_w_half": float(np.std(w, ddof=1)) if n > 1 else np.nan,
            "whole_w_half": float(at["w_half"]) if located else np.nan,
            "whole_se": se_whole,
            "dof": n - 1 if n > 1 and located else 0,
        }
        row["chi2_whole"] = float(np.sum((w - w.mean()) ** 2) / (n * se_whole**2)) if row["dof"] else np.nan
        mean = np.sum(w / se**2) / np.sum(1.0 / se**2) if n > 1 else np.nan
        row["chi2_own"] = float(np.sum(((w - mean) / se) ** 2)) if n > 1 else np.nan
        own_dof = max(n - 1, 0)
        rows.append(row | ratios(row, own_dof) | _verdicts(row, own_dof, confidence))
    own_dof = sum(r["batches_with_w_half"] - 1 for r in rows if r["batches_with_w_half"] > 1)
    pooled = {"L": np.nan, "batches": sum(r["batches"] for r in rows), "dof": sum(r["dof"] for r in rows)}
    pooled["batches_with_w_half"] = sum(r["batches_with_w_half"] for r in rows)
    pooled["chi2_whole"] = sum(r["chi2_whole"] for r in rows if r["dof"]) if pooled["dof"] else np.nan
    pooled["chi2_own"] = sum(r["chi2_own"] for r in rows if r["batches_with_w_half"] > 1) if own_dof else np.nan
    pooled |= ratios(pooled, own_dof) | _verdicts(pooled, own_dof, confidence)
    return pd.DataFrame([*rows, pooled])


def batch_study(
    discharges: pd.DataFrame,
    sizes: pd.DataFrame,
    link: str,
    batches: int,
    replicates: int,
    seed: int,
    confidence: float,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The batches' table and its summary, with the collapse stage's link (``link``) and its table of
    the whole bank (``sizes``)."""
    table = batch_half_widths(discharges, link, int(batches), int(replicates), int(seed), confidence)
    return table, batch_half_summary(table, sizes, confidence)
