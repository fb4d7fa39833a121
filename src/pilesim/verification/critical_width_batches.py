"""Is a study's own w_c error the one its bootstrap claims? Batch means of its own bank.

Per-pile seeds make a bank's piles independent, so a bank splits into disjoint batches of consecutive
piles, each an independent bank of its own (with five batches of the five-times study, each holds the
default study's pile count, batch 0 the default study's own piles). Each batch's w_c(L) is fitted as
the statistics stage fits the whole bank: the same widths, model, window, weights, replicates and seed,
its bootstrap unwidened.

Two questions, per L and pooled over L (docs/reproduction.md, "The precision run's own error"):

* the whole bank's error: b batches of 1/b of its piles scatter with variance b se² if the whole
  bank's bootstrap error se is right; chi^2 = sum((w_b - mean)^2) / (b se^2) on b - 1 degrees of
  freedom, and r = sqrt(chi^2/dof) is how much wider its error is. The widening this gives the whole
  bank, ``max(1, r t/z)`` (:func:`widening`), carries the uncertainty of a scale read from few
  degrees of freedom and never narrows the bootstrap;
* the batches' own: their scatter against their own bootstrap errors, the scatter study's question
  (:mod:`.critical_width_scatter`) at the batches' pile count.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..analysis import fits, statistics
from .critical_width_scatter import scatter_in_own_errors


def batch_piles(pile_ids, batches: int) -> list[np.ndarray]:
    """The piles of each batch: the sorted ids split into ``batches`` runs of consecutive piles whose
    sizes differ by at most one (the first ones the larger)."""
    if int(batches) < 2:
        raise ValueError(f"batch means need at least 2 batches, got {batches!r}")
    return np.array_split(np.sort(np.unique(np.asarray(pile_ids))), int(batches))


def batch_critical_widths(
    discharges: pd.DataFrame,
    batches: int,
    replicates: int,
    seed: int,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
    weights: str | None = None,
    confidence: float = 0.95,
) -> pd.DataFrame:
    """One row per (L, batch): its piles (count, first and last id), its w_c with its bootstrap's own
    error and interval (NaN where the fit is no w_c, with the reason in ``flag``)."""
    rows = []
    for length in sorted(discharges["L"].unique()):
        d = discharges[discharges["L"] == length]
        for b, ids in enumerate(batch_piles(d["pile_id"], batches)):
            row = {"L": float(length), "batch": b, "piles": int(ids.size), "first_pile": -1, "last_pile": -1}
            row.update({"w_c": np.nan, "se": np.nan, "lo": np.nan, "hi": np.nan})
            if ids.size:
                row.update({"first_pile": int(ids[0]), "last_pile": int(ids[-1])})
            if ids.size < 2:
                rows.append({**row, "flag": "fewer than 2 piles"})
                continue
            _, _, c = statistics.critical_width_of(
                d[d["pile_id"].isin(ids)], float(length), replicates, seed, model, window, 1.0, weights, confidence
            )
            if c.ok:
                row.update({"w_c": c.fit.centre, "se": c.se, "lo": c.lo, "hi": c.hi})
            rows.append({**row, "flag": c.flag})
    return pd.DataFrame(rows)


def batch_summary(batches: pd.DataFrame, peaks: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """Per L: the batches with a w_c, their mean and standard deviation, the whole bank's w_c and
    bootstrap error (``peaks``: the statistics stage's table, ``w_c_bootstrap_se`` before any widening),
    the batch-means error sd/sqrt(b) and chi^2 of the batches against the whole bank's error, and
    chi^2 against their own errors, each with its ratio sqrt(chi^2/dof) and p; ``error_scale``, the
    widening the whole bank's ratio gives (:func:`widening`). A last row (L NaN) pools all over L: its
    ``error_scale`` is the one of docs/reproduction.md's rule."""
    whole = peaks.set_index("L")
    rows = []
    for length, g in batches.groupby("L"):
        wc, _, own = scatter_in_own_errors(g)  # the batches against their own errors: the scatter study's
        n = wc.size
        located = float(length) in whole.index and bool(whole.loc[float(length), "ok"])
        se_whole = float(whole.loc[float(length), "w_c_bootstrap_se"]) if located else np.nan
        dof = n - 1 if n > 1 and located else 0
        row = {
            "L": float(length),
            "batches": len(g),
            "batches_with_w_c": n,
            "piles_per_batch": int(g["piles"].min()),
            "mean_w_c": float(wc.mean()) if n else np.nan,
            "sd_w_c": float(np.std(wc, ddof=1)) if n > 1 else np.nan,
            "whole_w_c": float(whole.loc[float(length), "w_c"]) if located else np.nan,
            "whole_bootstrap_se": se_whole,
            "batch_means_se": float(np.std(wc, ddof=1) / math.sqrt(n)) if n > 1 else np.nan,
            "dof": dof,
            "chi2_whole": float(np.sum((wc - wc.mean()) ** 2) / (len(g) * se_whole**2)) if dof else np.nan,
            "chi2_own": own,
        }
        rows.append(row | ratios(row, max(n - 1, 0)))
    # pooled: each chi^2 summed over the L that have its degrees of freedom (a batch's own chi^2 needs
    # no whole-bank w_c)
    own_dof = sum(r["batches_with_w_c"] - 1 for r in rows if r["batches_with_w_c"] > 1)
    pooled = {"L": np.nan, "batches": sum(r["batches"] for r in rows), "dof": sum(r["dof"] for r in rows)}
    pooled["batches_with_w_c"] = sum(r["batches_with_w_c"] for r in rows)
    pooled["chi2_whole"] = sum(r["chi2_whole"] for r in rows if r["dof"]) if pooled["dof"] else np.nan
    pooled["chi2_own"] = sum(r["chi2_own"] for r in rows if r["batches_with_w_c"] > 1) if own_dof else np.nan
    table = pd.DataFrame([*rows, pooled | ratios(pooled, own_dof)])
    table["error_scale"] = widening(table["ratio_whole"], table["dof"], confidence)
    return table


def ratios(row: dict, own_dof: int) -> dict:
    """A summary row's ratios sqrt(chi^2/dof) and p-values: against the whole bank's error (on the
    row's ``dof``) and against the batches' own (on ``own_dof``); NaN without a degree of freedom."""
    from scipy.stats import chi2

    out = {}
    for name, stat, dof in (("whole", row["chi2_whole"], row["dof"]), ("own", row["chi2_own"], own_dof)):
        ok = dof > 0 and np.isfinite(stat)
        out[f"ratio_{name}"] = math.sqrt(stat / dof) if ok else np.nan
        out[f"p_{name}"] = float(chi2.sf(stat, dof)) if ok else np.nan
    return out


def batch_study(
    discharges: pd.DataFrame,
    peaks: pd.DataFrame,
    centres: pd.DataFrame,
    batches: int,
    replicates: int,
    seed: int,
    statistics: dict,
) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """The study's three tables (the batches, their summary, w_c(inf) under each widening) from a study's
    discharges and its statistics stage's ``peaks`` and w_c(L) replicates (``centres``), with the
    estimator of the configuration's ``statistics`` (peak, peak_window, peak_weights, confidence)."""
    s = statistics
    estimator = (s["peak"], s["peak_window"], s["peak_weights"], s["confidence"])
    table = batch_critical_widths(discharges, int(batches), int(replicates), int(seed), *estimator)
    summary = batch_summary(table, peaks, s["confidence"])
    return table, summary, extrapolation_by_widening(peaks, centres, summary, s["confidence"])


def rewidened(peaks: pd.DataFrame, centres: pd.DataFrame, scales: dict) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The statistics stage's peak table and w_c(L) replicates with each L's widening ``scales[L]`` in
    place of the one they were written with (``peaks.error_scale``): the replicates moved about each
    estimate, the errors scaled from the bootstrap's own."""
    peaks, centres = peaks.copy(), centres.copy()
    for length, row in peaks.set_index("L").iterrows():
        at, wc = centres["L"] == length, float(row["w_c"])
        raw = wc + (centres.loc[at, "w_c"] - wc) / float(row["error_scale"])
        centres.loc[at, "w_c"] = wc + float(scales[length]) * (raw - wc)
        peaks.loc[peaks["L"] == length, "w_c_se"] = float(row["w_c_bootstrap_se"]) * float(scales[length])
    return peaks, centres


def extrapolation_by_widening(
    peaks: pd.DataFrame, centres: pd.DataFrame, summary: pd.DataFrame, confidence: float = 0.95
) -> pd.DataFrame:
    """w_c(inf) with its interval under each widening of the w_c(L): as the statistics stage widened
    them (``configured``), the pile bootstrap alone, the batch means pooled over L (the rule of
    docs/reproduction.md) and each L its own batch-means widening; NaN where a widening is not measured."""
    configured = peaks.set_index("L")["error_scale"].astype(float).to_dict()
    own = summary.dropna(subset=["L"]).set_index("L")["error_scale"].to_dict()
    pooled = float(summary.iloc[-1]["error_scale"])
    widenings = {
        "configured": configured,
        "pile bootstrap alone": dict.fromkeys(configured, 1.0),
        "batch means, pooled": dict.fromkeys(configured, pooled),
        "batch means, each L its own": {length: own.get(length, np.nan) for length in configured},
    }
    located = peaks[peaks["ok"].astype(bool)]
    rows = []
    for name, scales in widenings.items():
        row = {"widening": name, "scales": ", ".join(f"{k:g}: {v:.3f}" for k, v in scales.items())}
        if all(np.isfinite(scales[length]) for length in located["L"]):
            r = statistics.critical_width_at_infinity(*rewidened(peaks, centres, scales), confidence)
            if r["ok"]:
                lo, hi = r["w_c_inf_lo"], r["w_c_inf_hi"]
                row |= {"w_c_inf": r["w_c_inf"], "lo": lo, "hi": hi, "half_width": 0.5 * (hi - lo)}
        rows.append(row)
    return pd.DataFrame(rows, columns=["widening", "scales", "w_c_inf", "lo", "hi", "half_width"])


def widening(ratio, dof, confidence: float = 0.95):
    """The widening a measured ratio gives an error: max(1, ratio t(dof) / z), t and z the two-sided
    quantiles at ``confidence`` (so that a scale read from few degrees of freedom carries its own
    uncertainty, and a bootstrap is never narrowed); NaN without a degree of freedom."""
    from scipy.stats import norm, t

    ratio, dof = np.asarray(ratio, float), np.asarray(dof, float)
    q = 0.5 * (1.0 + confidence)
    with np.errstate(invalid="ignore"):
        scale = np.maximum(1.0, ratio * t.ppf(q, np.where(dof > 0, dof, np.nan)) / norm.ppf(q))
    return np.where((dof > 0) & np.isfinite(ratio), scale, np.nan)
