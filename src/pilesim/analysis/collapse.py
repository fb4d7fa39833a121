"""The collapse probability of one size (docs/model.md, "The collapse probability"): every discharge
either collapses (its centre height h is 0, the pile split in two: the paper's <h> ~ 0 state) or
clogs, and P_c(w) = F((w - w_half)/delta) is fitted to all of them by binomial maximum likelihood.

w_half(L), where P_c = 1/2, is the size's critical width from every discharge.  Its interval
resamples piles (a pile's discharges at different w share one pile and are not independent): the
studentised pile bootstrap, each replicate's w_half over its own pile-robust (sandwich) error, so
that a size of few piles gets the wider interval it needs; the profile-likelihood interval beside
it (which reads the discharges as independent) and the pile-robust standard error.  A size whose
widths do not bracket its transition gets no w_half and says why.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import stats

from . import binomial
from .statistics import length_picks

#: a discharge collapses when h/L <= this (0: h = 0 exactly, no grain over the centre)
COLLAPSE_HEIGHT = 0.0
#: delta is kept inside these bounds (in d): narrower than any grid, wider than any
DELTA_BOUNDS = (1e-3, 20.0)
#: w_half may go this far beyond the widths run before it counts as run off
W_MARGIN = 2.0
#: a size of fewer piles gets w_half without an interval: a bootstrap of 4 piles has 35 distinct
#: resamples, and over 2 piles the studentised interval covers about 40 % (docs/verification.md)
MIN_INTERVAL_PILES = 5


def outcomes(discharges: pd.DataFrame, length: float, threshold: float = COLLAPSE_HEIGHT):
    """(widths (W,), pile ids (G,), y (G, W)): 1 where pile g collapsed at width w, 0 where it
    clogged, NaN where it was not discharged there."""
    d = discharges[discharges["L"] == float(length)].copy()
    d["collapsed"] = (d["centre_height"] / d["L"] <= threshold).astype(float)
    table = d.pivot_table(index="pile_id", columns="w", values="collapsed", aggfunc="first")
    return table.columns.to_numpy(float), table.index.to_numpy(), table.to_numpy(float)


def weighted_counts(y: np.ndarray, weights: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Collapses k and discharges n per cell, (B, C), with each pile counted ``weights`` (B, G)
    times (None: once, B = 1)."""
    present = ~np.isnan(y)
    yy = np.where(present, y, 0.0)
    weights = np.ones((1, y.shape[0])) if weights is None else np.asarray(weights, float)
    return weights @ yy, weights @ present.astype(float)


def multiplicities(picks: np.ndarray, piles: int) -> np.ndarray:
    """(B, G) how often each pile is drawn in each replicate of ``picks`` (B, G) row indices."""
    out = np.zeros((picks.shape[0], piles))
    np.add.at(out, (np.repeat(np.arange(picks.shape[0]), picks.shape[1]), picks.ravel()), 1.0)
    return out


def size_predictor(w: np.ndarray):
    """eta = (w - w_half) / delta, theta = (w_half, ln delta)."""
    w = np.asarray(w, float)[None, :]
    return lambda theta: (w - theta[:, :1]) / np.exp(theta[:, 1:2])


def _bounds(w: np.ndarray):
    lo = np.array([w.min() - W_MARGIN, math.log(DELTA_BOUNDS[0])])
    hi = np.array([w.max() + W_MARGIN, math.log(DELTA_BOUNDS[1])])
    return lo, hi


def fit_size(w: np.ndarray, k: np.ndarray, n: np.ndarray, link: str) -> binomial.Fit:
    """The maximum-likelihood (w_half, ln delta) of one size's counts per width, from a grid of starts."""
    centres = np.linspace(w.min(), w.max(), 7)
    starts = np.array([[c, math.log(s)] for c in centres for s in (0.15, 0.5, 1.5)])
    lo, hi = _bounds(w)
    return binomial.best_of_starts(link, size_predictor(w), starts, k[0], n[0], lo, hi)


def bracket_reason(w: np.ndarray, k: np.ndarray, n: np.ndarray, fit: binomial.Fit) -> str:
    """Why a size's fit locates no w_half ("" when it does): no collapse or no clog among its
    discharges, a fit that did not converge, a w_half outside the widths run, or a delta at its bound."""
    if k.sum() == 0:
        return "no discharge collapsed"
    if k.sum() == n.sum():
        return "every discharge collapsed"
    centre, delta = float(fit.theta[0, 0]), float(math.exp(fit.theta[0, 1]))
    # a fit that ran off the widths or to a bound of delta is named as such first: it is also one
    # that scoring cannot settle
    if not (w.min() <= centre <= w.max()):
        return f"w_half = {centre:.2f} lies outside the widths run ({w.min():g} ... {w.max():g})"
    if delta <= 1.01 * DELTA_BOUNDS[0] or delta >= 0.99 * DELTA_BOUNDS[1]:
        return f"delta = {delta:.3g} ran to its bound"
    if not fit.converged[0]:
        return "the fit did not converge"
    return ""


def studentised_interval(
    estimate: float, se: float, replicates: np.ndarray, replicate_se: np.ndarray, confidence: float
) -> tuple[float, float]:
    """The bootstrap-t interval: [est - t_hi se, est - t_lo se] with t_lo, t_hi the percentiles of
    (replicate - est) / replicate_se; a replicate that ran to a bound (NaN) counts as an infinite t
    on its side, so that it widens the interval instead of vanishing from it."""
    alpha = 1.0 - confidence
    t = (replicates - estimate) / replicate_se
    t = np.where(np.isfinite(t), t, np.where(np.isnan(replicates), np.inf, t))
    t = np.sort(t)
    t_lo, t_hi = _order_statistic(t, alpha / 2.0), _order_statistic(t, 1.0 - alpha / 2.0)
    return estimate - t_hi * se, estimate - t_lo * se


def _order_statistic(sorted_values: np.ndarray, q: float) -> float:
    """The q-quantile as the order statistic ceil(q B) (no interpolation across an infinity)."""
    i = int(np.clip(math.ceil(q * sorted_values.size) - 1, 0, sorted_values.size - 1))
    return float(sorted_values[i])


def profile_interval(w, k, n, link: str, fit: binomial.Fit, confidence: float = 0.95) -> tuple[float, float]:
    """The profile-likelihood interval of w_half (the discharges read as independent): where
    min over delta of -ln L rises by chi2_1(confidence)/2 above the best; NaN on a side not crossed
    within the margin beyond the widths."""
    lo, hi = _bounds(w)
    grid = np.linspace(lo[0], hi[0], 801)
    ww = np.asarray(w, float)[None, :]

    def predictor(theta):
        return (ww - grid[:, None]) / np.exp(theta[:, :1])

    starts = np.full((grid.size, 1), fit.theta[0, 1])
    kk, nn = np.broadcast_to(k, (grid.size, k.shape[-1])), np.broadcast_to(n, (grid.size, n.shape[-1]))
    prof = binomial.fisher_fit(link, predictor, starts, kk, nn, lo[1:], hi[1:]).nll
    rise = prof - min(float(fit.nll[0]), float(np.min(prof))) - 0.5 * stats.chi2.ppf(confidence, 1)
    return crossing(grid, rise, float(fit.theta[0, 0]))


def crossing(grid: np.ndarray, rise: np.ndarray, centre: float) -> tuple[float, float]:
    """The two points about ``centre`` where ``rise`` crosses 0 upward, linearly interpolated."""
    i0 = int(np.clip(np.searchsorted(grid, centre), 1, grid.size - 2))
    out = []
    for order in (range(i0, 0, -1), range(i0, grid.size - 1)):
        value = math.nan
        for i in order:
            j = i - 1 if order.step == -1 else i + 1
            if rise[i] <= 0 < rise[j]:
                value = float(grid[i] + (grid[j] - grid[i]) * (-rise[i]) / (rise[j] - rise[i]))
                break
        out.append(value)
    return out[0], out[1]


def size_estimate(
    discharges: pd.DataFrame,
    length: float,
    link: str,
    replicates: int,
    seed: int,
    confidence: float = 0.95,
    threshold: float = COLLAPSE_HEIGHT,
    profiles: bool = True,
) -> tuple[dict, np.ndarray]:
    """One size's row (w_half with its three intervals, delta, counts, why not located) and its
    bootstrap replicates of w_half (NaN where a replicate ran to a bound).  The replicates draw the
    piles the sigma_h bootstrap draws (:func:`pilesim.analysis.statistics.length_picks`), so the
    two estimates' difference has paired replicates."""
    w, ids, y = outcomes(discharges, length, threshold)
    k, n = weighted_counts(y)
    fit = fit_size(w, k, n, link)
    reason = bracket_reason(w, k[0], n[0], fit)
    row = {
        "L": float(length),
        "link": link,
        "piles": int(ids.size),
        "discharges": int(n.sum()),
        "collapses": int(k.sum()),
        "nll": float(fit.nll[0]),
        "located": not reason,
        "why_not": reason,
    }
    reps = np.full(replicates, np.nan)
    if reason:
        return row, reps
    if not replicates:  # the fit alone (a form's comparison needs no interval)
        row.update({"w_half": float(fit.theta[0, 0]), "delta": float(math.exp(fit.theta[0, 1]))})
        return row, reps
    weights = multiplicities(length_picks(ids.size, replicates, seed, length), ids.size)
    kb, nb = weighted_counts(y, weights)
    lo, hi = _bounds(w)
    boot = binomial.fisher_fit(link, size_predictor(w), np.repeat(fit.theta, replicates, 0), kb, nb, lo, hi)
    centres = boot.theta[:, 0]
    at_bound = (centres <= lo[0] + 1e-9) | (centres >= hi[0] - 1e-9) | ~boot.converged
    reps = np.where(at_bound, np.nan, centres)
    predictor = size_predictor(w)
    se = math.sqrt(max(binomial.cluster_covariance(link, predictor, fit.theta, y)[0, 0, 0], 0.0))
    rep_se = np.sqrt(np.maximum(binomial.cluster_covariance(link, predictor, boot.theta, y, weights)[:, 0, 0], 0.0))
    # a replicate of one L whose robust error is 0 (every drawn pile alike) carries no t: it sits
    # at its side's end, as a replicate at a bound does
    reps_t = np.where(rep_se > 0, reps, np.nan)
    t_lo, t_hi = studentised_interval(float(fit.theta[0, 0]), se, reps_t, np.where(rep_se > 0, rep_se, 1.0), confidence)
    p_lo, p_hi = profile_interval(w, k, n, link, fit, confidence) if profiles else (math.nan, math.nan)
    if ids.size < MIN_INTERVAL_PILES:
        t_lo = t_hi = math.nan
    row.update(
        {
            "w_half": float(fit.theta[0, 0]),
            "w_half_lo": t_lo,
            "w_half_hi": t_hi,
            "w_half_se": float(np.nanstd(reps, ddof=1)),
            "w_half_robust_se": se,
            "w_half_profile_lo": p_lo,
            "w_half_profile_hi": p_hi,
            "delta": float(math.exp(fit.theta[0, 1])),
            "delta_se": float(np.nanstd(np.exp(boot.theta[~at_bound, 1]), ddof=1)),
            "replicates_at_bound": int(at_bound.sum()),
        }
    )
    return row, reps


def choose_link(discharges: pd.DataFrame, lengths, threshold: float = COLLAPSE_HEIGHT) -> tuple[str, dict]:
    """The rule of docs/model.md: the link of the smallest AIC summed over the sizes (every link has
    the same two parameters per size, so AIC orders them as -ln L does); its AIC per link."""
    aic = {}
    for link in binomial.LINKS:
        total = 0.0
        for length in lengths:
            w, _, y = outcomes(discharges, length, threshold)
            k, n = weighted_counts(y)
            total += 2.0 * float(fit_size(w, k, n, link).nll[0]) + 4.0
        aic[link] = total
    return min(binomial.LINKS, key=lambda name: aic[name]), aic


def predicted_peak(discharges: pd.DataFrame, length: float, row: dict, threshold: float = COLLAPSE_HEIGHT) -> dict:
    """Where sigma_h peaks if h is 0 with probability p (collapse) and otherwise has the clogged
    state's mean H(w) and spread sigma_H(w): sigma_h^2 = p (1 - p) H^2 + (1 - p) sigma_H^2, with p the
    fitted P_c(w) and H, sigma_H of the clogged discharges at each width (h/L, linear in between).
    For H, sigma_H constant the peak is at p* = 1/2 - sigma_H^2 / (2 H^2): left of w_half."""
    d = discharges[discharges["L"] == float(length)]
    h = d["centre_height"] / d["L"]
    clogged = d[h > threshold].assign(h=h[h > threshold])
    by_w = clogged.groupby("w")["h"]
    w_run, mean, var = by_w.mean().index.to_numpy(float), by_w.mean().to_numpy(), by_w.var(ddof=0).to_numpy()
    grid = np.linspace(float(d["w"].min()), float(d["w"].max()), 4001)
    p = binomial.link_cdf(row["link"], (grid - row["w_half"]) / row["delta"])
    big_h, var_h = np.interp(grid, w_run, mean), np.interp(grid, w_run, var)
    sigma2 = p * (1.0 - p) * big_h**2 + (1.0 - p) * var_h
    i = int(np.argmax(sigma2))
    at_half = int(np.argmin(np.abs(grid - row["w_half"])))
    return {
        "w_peak_predicted": float(grid[i]),
        "p_at_peak": float(p[i]),
        "p_star_constant_H": float(0.5 - var_h[at_half] / (2.0 * big_h[at_half] ** 2)),
        "clogged_H_at_w_half": float(big_h[at_half]),
        "clogged_sigma_H_at_w_half": float(math.sqrt(var_h[at_half])),
    }
