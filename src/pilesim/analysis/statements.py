"""The paper's qualitative statements against pilesim's: trends in L, the step of <h>/L in the limit,
and the exponential tails of F(s) (see :mod:`pilesim.analysis.comparison`)."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.stats import norm

from .statistics import height_matrix, length_picks
from .tails import tails
from .verdicts import AGREES, DIFFERS, INCONCLUSIVE, NOT_RUN, paper_row, trend_row


def drop_width(widths, mean) -> float:
    """Width in w over which <h>/L falls from 90 % to 10 % of its value at the smallest w (NaN if it does not)."""
    widths = np.asarray(widths, float)
    mean = np.asarray(mean, float)
    if mean.size < 2 or not mean[0] > 0:
        return np.nan
    top = mean[0]

    def crossing(level):
        below = np.nonzero(mean <= level * top)[0]
        if below.size == 0 or below[0] == 0:
            return np.nan
        k = below[0]
        m0, m1 = mean[k - 1], mean[k]
        return widths[k - 1] + (m0 - level * top) / (m0 - m1) * (widths[k] - widths[k - 1])

    return float(crossing(0.1) - crossing(0.9))


def trend_slope(x, y) -> float:
    x, y = np.asarray(x, float), np.asarray(y, float)
    good = np.isfinite(y)
    if good.sum() < 2:
        return np.nan
    return float(np.polyfit(x[good], y[good], 1)[0])


def step_fit(lengths, drops) -> tuple[float, float]:
    """(a, b) of drop width = a + b / L, least squares over the sizes with a drop (NaN if < 3)."""
    x, y = 1.0 / np.asarray(lengths, float), np.asarray(drops, float)
    good = np.isfinite(y)
    if good.sum() < 3:
        return np.nan, np.nan
    b, a = np.polyfit(x[good], y[good], 1)
    return float(a), float(b)


def step_row(entry, lengths, drops, drop_reps, samples, confidence) -> dict:
    """ "<h>/L tends to a step": its drop width extrapolated to L -> inf (a + b/L, the fit on every
    pile-resampled replicate giving the interval).  ``agrees``: the limit's interval contains 0 and
    the drop narrows (b's interval above 0); ``differs``: the limit's interval lies above 0 (the drop
    levels off at a finite width); ``inconclusive`` (not shown) otherwise."""
    per = "drop width per L: " + ", ".join(f"{L:g}: {x:.2f}" for L, x in zip(lengths, drops))
    quantity = "drop width of <h>/L at L -> inf (a + b/L)"
    a, b = step_fit(lengths, drops)
    fits = np.array([step_fit(lengths, col) for col in np.array(drop_reps).T]) if len(drop_reps) else np.empty((0, 2))
    fits = fits[np.all(np.isfinite(fits), axis=1)] if fits.size else fits
    if not np.isfinite(a) or len(fits) < 20:
        return paper_row(quantity, np.nan, entry, np.nan, np.nan, np.nan, np.nan, samples, per, verdict=NOT_RUN)
    alpha = 0.5 * (1.0 - confidence)
    lo, hi = (float(q) for q in np.quantile(fits[:, 0], [alpha, 1.0 - alpha]))
    b_lo = float(np.quantile(fits[:, 1], alpha))
    if lo <= 0.0 <= hi and b_lo > 0.0:
        verdict = AGREES
    elif lo > 0.0:
        verdict = DIFFERS
    else:
        verdict = INCONCLUSIVE
    se = float(np.std(fits[:, 0], ddof=1))
    note = f"{per}; b = {b:.3g} (lower {100 * (1 - alpha):.1f} % bound {b_lo:.3g})"
    row = paper_row(quantity, np.nan, entry, a, lo, hi, se, samples, note, verdict=verdict)
    row["z"] = a / se if se > 0 else np.nan
    return row


def statement_rows(
    paper: dict,
    discharges: pd.DataFrame,
    heights: pd.DataFrame,
    sigma_reps: pd.DataFrame,
    critical: dict,
    replicates: int,
    confidence: float,
    seed: int,
) -> list[dict]:
    entries = {e["name"]: e for e in paper["statements"]}
    lengths = sorted(float(L) for L in heights["L"].unique())
    samples = int(discharges.groupby("L")["pile_id"].nunique().sum()) if len(discharges) else 0
    rows = []

    # <h>/L steepens: the drop width, per L, on the mean curve and on pile-resampled replicates
    drops, drop_reps = [], []
    for length in lengths:
        widths, _, h = height_matrix(discharges, length)
        drops.append(drop_width(widths, np.nanmean(h, axis=0)))
        picks = length_picks(h.shape[0], replicates, seed, length)
        drop_reps.append([drop_width(widths, np.nanmean(h[p], axis=0)) for p in picks])
    entry = entries["mean_height_steepens"]
    rows.append(step_row(entry, lengths, drops, drop_reps, samples, confidence))

    # the sigma_h peak moves right: the sampled maximum per L, and per bootstrap replicate
    entry = entries["peak_moves_right"]
    tops, top_reps = [], []
    for length in lengths:
        t = heights[heights["L"] == length].sort_values("w")
        tops.append(float(t["w"].iloc[int(np.argmax(t["sigma_h_over_L"].to_numpy()))]))
        r = sigma_reps[sigma_reps["L"] == length].pivot(index="replicate", columns="w", values="sigma_h_over_L")
        top_reps.append(r.columns.to_numpy(float)[np.argmax(r.to_numpy(), axis=1)])
    per = "sampled maximum of sigma_h per L: " + ", ".join(f"{L:g}: {x:g}" for L, x in zip(lengths, tops))
    reps = [trend_slope(lengths, col) for col in np.array(top_reps).T] if len(lengths) >= 2 else []
    value = trend_slope(lengths, tops) if len(lengths) >= 2 else np.nan
    rows.append(trend_row(entry, "d(w at the sigma_h maximum)/dL", value, reps, per, samples, confidence))

    # w_c grows with L: the slope of the extrapolation (negative in 1/L)
    entry = entries["critical_width_grows"]
    if critical.get("ok"):
        zq = norm.ppf(0.5 + 0.5 * confidence)
        slope, se = float(critical["slope"]), float(critical["slope_se"])
        reps = np.random.default_rng(seed).normal(slope, se, 4000)  # the fit's normal interval
        row = trend_row(entry, "d w_c / d(1/L)", slope, reps, "slope of the linear fit in 1/L", samples, confidence)
        row["pilesim_lo"], row["pilesim_hi"] = slope - zq * se, slope + zq * se
        rows.append(row)
    else:
        rows.append(
            paper_row("d w_c / d(1/L)", np.nan, entry, np.nan, np.nan, np.nan, np.nan, samples, "", verdict=NOT_RUN)
        )
    for row, e in zip(rows[-3:], (entries["mean_height_steepens"], entries["peak_moves_right"], entry)):
        row["quantity"] = f"{row['quantity']}: {e['what']}"
        row["paper"] = 0.0 if e["name"] == "mean_height_steepens" else float(e["sign"])
    rows[-3]["paper_reads"] = "0 (a step)"
    return rows


def tail_rows(paper: dict, discharges: pd.DataFrame) -> list[dict]:
    """F(s) below w1 "follows a single exponential law": per L, the exponential against the power law
    (:mod:`pilesim.analysis.tails`) at every width below the paper's w1 with enough avalanches.
    ``agrees`` when the exponential is preferred (AIC by at least 2) at every such width, ``differs``
    when the power law is at any, ``inconclusive`` otherwise; the value is the share of widths
    preferring the exponential, the note each width's AIC difference (positive: exponential)."""
    entry = {e["name"]: e for e in paper["statements"]}["exponential_tails"]
    below = float(entry["below_w"])
    rows = []
    fits = tails(discharges[discharges["w"] < below - 1e-9]) if len(discharges) else pd.DataFrame()
    for length in sorted(discharges["L"].unique()) if len(discharges) else []:
        f = fits[(fits["L"] == length) & (fits["preferred"] != "too few avalanches")] if len(fits) else fits
        quantity = f"F(s) below w = {below:g}, exponential against power law: {entry['what']}"
        samples = int(discharges[(discharges["L"] == length) & (discharges["w"] < below - 1e-9)].shape[0])
        if not len(f):
            row = paper_row(quantity, float(length), {}, np.nan, np.nan, np.nan, np.nan, samples, verdict=NOT_RUN)
            row["paper"], row["paper_reads"] = 1.0, "exponential"
            rows.append(row)
            continue
        prefers = f["preferred"].to_numpy()
        verdict = (
            AGREES if (prefers == "exponential").all() else DIFFERS if (prefers == "power law").any() else INCONCLUSIVE
        )
        note = "delta AIC per w: " + ", ".join(f"{w:g}: {d:+.1f}" for w, d in zip(f["w"], f["delta_aic"]))
        row = paper_row(
            quantity,
            float(length),
            {},
            float((prefers == "exponential").mean()),
            np.nan,
            np.nan,
            np.nan,
            samples,
            note,
            verdict=verdict,
        )
        row["paper"], row["paper_reads"] = 1.0, "exponential"
        rows.append(row)
    return rows
