"""w1 and w2 from a smooth fit: the share of large avalanches against w as a logistic curve.

The paper reads its regime boundaries off F(s) by eye (Sec. III, Fig. 2): at w1 a second, large scale
appears; at w2 the small avalanches are gone.  Here a discharge is large when s >= s* (the split of
:func:`pilesim.analysis.regimes.size_model`), and P_large(w), the share of large discharges, is fitted by
binomial maximum likelihood with P_large = 1 / (1 + exp(-(w - c) / a)), a > 0.  Then w1 is where
P_large = ``THRESHOLD`` (the large scale appears) and w2 where P_small = 1 - P_large = ``THRESHOLD``
(the small ones are gone): w1,2 = c -+ a ln((1 - t) / t).  Their intervals resample piles.  Unlike a
rule that needs every discharge at and beyond w2 to be large, this estimate does not move right as the
sample grows: :func:`smooth_boundaries` also gives it on a quarter and a half of the piles.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

from .statistics import height_matrix, length_picks

#: P_large at w1, and P_small at w2: "appears", "gone"
THRESHOLD = 0.05


def logistic(w, centre: float, scale: float):
    return 1.0 / (1.0 + np.exp(-(np.asarray(w, float) - centre) / scale))


def fit_logistic(widths, large, total) -> tuple[float, float]:
    """(c, a) of the binomial maximum-likelihood logistic through ``large`` of ``total`` at each width;
    NaN when the counts have no transition (no large discharge, or no small one)."""
    w, k, n = (np.asarray(x, float) for x in (widths, large, total))
    keep = n > 0
    w, k, n = w[keep], k[keep], n[keep]
    if k.sum() == 0 or k.sum() == n.sum() or w.size < 2:
        return math.nan, math.nan
    share = k / n

    def nll(theta):
        p = np.clip(logistic(w, theta[0], math.exp(theta[1])), 1e-12, 1 - 1e-12)
        return -float(np.sum(k * np.log(p) + (n - k) * np.log1p(-p)))

    centre0 = float(np.interp(0.5, np.maximum.accumulate(share), w)) if share.max() > share.min() else w.mean()
    best = minimize(nll, [centre0, math.log(0.3)], method="Nelder-Mead", options={"xatol": 1e-6, "fatol": 1e-9})
    return float(best.x[0]), float(math.exp(best.x[1]))


def crossings(centre: float, scale: float, threshold: float = THRESHOLD) -> tuple[float, float]:
    """(w1, w2): where P_large = threshold, and where P_small = threshold."""
    half = scale * math.log((1.0 - threshold) / threshold)
    return centre - half, centre + half


def _counts(large: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return np.nansum(large, axis=0), np.isfinite(large).sum(axis=0)


def logistic_replicates(discharges, length: float, split: float, replicates: int, seed: int):
    """(widths, large [pile, w], c, a, pile-bootstrap replicates of (c, a) that found a transition)."""
    widths, _, s = height_matrix(discharges, length, "avalanche_size")
    large = np.where(np.isfinite(s), s >= split, np.nan)
    centre, scale = fit_logistic(widths, *_counts(large))
    reps = [
        fit_logistic(widths, *_counts(large[pick])) for pick in length_picks(large.shape[0], replicates, seed, length)
    ]
    reps = np.array([r for r in reps if math.isfinite(r[0])]).reshape(-1, 2)
    return widths, large, centre, scale, reps


#: the thresholds of the bands of w1 and w2 (docs/reproduction.md, the referee's table): "appears"
#: and "gone" read from 0.5 % to 20 %
BAND_THRESHOLDS = (0.005, 0.05, 0.2)


def boundary_bands(
    discharges,
    length: float,
    split: float,
    replicates: int = 200,
    confidence: float = 0.95,
    seed: int = 0,
    thresholds=BAND_THRESHOLDS,
) -> dict:
    """w1 and w2 as bands: at each threshold t, w1(t) (P_large = t) and w2(t) (P_small = t) with
    their pile-bootstrap intervals; the band of w1 runs from the lower bound of w1 at the smallest t
    to the upper bound at the largest, that of w2 from the lower bound of w2 at the largest t to the
    upper bound at the smallest."""
    _, large, centre, scale, reps = logistic_replicates(discharges, length, split, replicates, seed)
    alpha = 0.5 * (1.0 - confidence)
    out = {"centre": centre, "scale": scale, "replicates": len(reps), "piles": int(large.shape[0]), "at": {}}
    for t in thresholds:
        values = crossings(centre, scale, t) if math.isfinite(centre) else (math.nan, math.nan)
        entry = {}
        for k, name in enumerate(("w1", "w2")):
            r = np.array([crossings(c, a, t)[k] for c, a in reps]) if len(reps) else np.array([])
            lo, hi = np.quantile(r, [alpha, 1 - alpha]) if r.size >= 20 else (math.nan, math.nan)
            entry[name] = (float(values[k]), float(lo), float(hi))
        out["at"][t] = entry
    small, big = min(thresholds), max(thresholds)
    out["w1_band"] = (out["at"][small]["w1"][1], out["at"][big]["w1"][2])
    out["w2_band"] = (out["at"][big]["w2"][1], out["at"][small]["w2"][2])
    return out


def smooth_boundaries(
    discharges, length: float, split: float, probes=(), replicates: int = 200, confidence: float = 0.95, seed: int = 0
) -> dict:
    """w1, w2 with pile-bootstrap intervals at one L, P_large at each of ``probes`` with its interval,
    the local grid spacing at each boundary, and w1, w2 from the first quarter and half of the piles."""
    widths, large, centre, scale, reps = logistic_replicates(discharges, length, split, replicates, seed)
    alpha = 0.5 * (1.0 - confidence)
    w1, w2 = crossings(centre, scale) if math.isfinite(centre) else (math.nan, math.nan)
    out = {"w1": w1, "w2": w2, "centre": centre, "scale": scale, "replicates": len(reps)}
    for name, k in (("w1", 0), ("w2", 1)):
        values = np.array([crossings(c, a)[k] for c, a in reps]) if len(reps) else np.array([])
        lo, hi = np.quantile(values, [alpha, 1 - alpha]) if values.size >= 20 else (math.nan, math.nan)
        out[f"{name}_lo"], out[f"{name}_hi"] = float(lo), float(hi)
        out[f"{name}_se"] = float(np.std(values, ddof=1)) if values.size > 1 else math.nan
        value = out[name]
        out[f"{name}_spacing"] = local_spacing(widths, value) if math.isfinite(value) else math.nan
    for probe in probes:
        values = np.array([logistic(probe, c, a) for c, a in reps]) if len(reps) else np.array([])
        p = float(logistic(probe, centre, scale)) if math.isfinite(centre) else math.nan
        lo, hi = np.quantile(values, [alpha, 1 - alpha]) if values.size >= 20 else (math.nan, math.nan)
        out[f"p_large_at_{probe:g}"] = (p, float(lo), float(hi))
    for share, name in ((0.25, "quarter"), (0.5, "half")):
        keep = max(2, int(round(share * large.shape[0])))
        c, a = fit_logistic(widths, *_counts(large[:keep]))
        out[f"{name}_piles"] = keep
        out[f"w1_{name}"], out[f"w2_{name}"] = crossings(c, a) if math.isfinite(c) else (math.nan, math.nan)
    return out


def local_spacing(widths, w: float) -> float:
    """The grid spacing around ``w``: the gap between the run's widths that enclose it."""
    grid = np.unique(np.asarray(widths, float))
    k = int(np.searchsorted(grid, w))
    if k <= 0 or k >= grid.size:
        return float(np.min(np.diff(grid))) if grid.size > 1 else math.nan
    return float(grid[k] - grid[k - 1])
