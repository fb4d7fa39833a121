"""The paper, side by side: every number it reports against pilesim's, with a verdict.

The paper's values live in ``pilesim/data/paper_values.yaml`` (with the citation and how each
"+-" is read); this module only measures and compares.  Each row has the paper's value and error,
pilesim's value with its interval and sample size, the difference in units of the combined error
z = (pilesim - paper) / sqrt(se_pilesim^2 + se_paper^2), and a verdict:

- ``agrees`` (|z| <= the two-sided quantile of the confidence, 1.96 at 95 %), ``differs`` otherwise;
- for a trend the paper states (a sign): ``agrees`` when pilesim's interval of the trend lies on the
  paper's side of zero, ``differs`` when it lies on the other side, ``inconclusive`` when it
  contains zero;
- for "<h>/L tends to a step": its drop width extrapolated to L -> inf (:func:`step_row`), which
  can answer ``inconclusive`` (not shown) as well as ``agrees`` and ``differs``;
- ``not run at this configuration`` when the study has no data for it (a size not run, too few
  sizes for a trend, no extrapolation);
- ``not judged: fewer than 5 piles`` for a value measured over too few piles for its standard error
  to mean anything (:data:`MIN_PILES`): the value and its interval are shown, no verdict.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.stats import norm

from .statistics import height_matrix, length_picks
from .tails import tails

NOT_RUN = "not run at this configuration"
AGREES, DIFFERS, INCONCLUSIVE = "agrees", "differs", "inconclusive"
#: fewest piles behind a mean (N, a regime boundary) for a verdict on it
MIN_PILES = 5
NOT_JUDGED = f"not judged: fewer than {MIN_PILES} piles"


def paper_se(entry: dict) -> float:
    """The standard error of a paper value from its quoted error and how the error is read."""
    kind, err = entry["error_kind"], float(entry["error"])
    if kind == "spread":
        return err / math.sqrt(float(entry["samples"]))
    if kind == "resolution":  # a half grid step: uniform over the step
        return 2.0 * err / math.sqrt(12.0)
    if kind == "standard_error":
        return err
    raise ValueError(f"unknown error_kind {kind!r} in the paper's values")


def _row(quantity, length, entry, value, lo, hi, se, samples, note="", verdict=None, confidence=0.95, min_samples=0):
    zq = norm.ppf(0.5 + 0.5 * confidence)
    z = np.nan
    if verdict is None:
        if not np.isfinite(value):
            verdict = NOT_RUN
        elif samples < min_samples or not np.isfinite(se):
            verdict = NOT_JUDGED
        else:
            combined = math.hypot(se, paper_se(entry))
            z = (value - float(entry["value"])) / combined if combined > 0 else np.inf
            verdict = AGREES if abs(z) <= zq else DIFFERS
    return {
        "quantity": quantity,
        "L": length,
        "paper": float(entry["value"]) if "value" in entry else np.nan,
        "paper_error": float(entry["error"]) if "error" in entry else np.nan,
        "paper_error_kind": entry.get("error_kind", ""),
        "paper_samples": entry.get("samples", np.nan),
        "pilesim": value,
        "pilesim_lo": lo,
        "pilesim_hi": hi,
        "pilesim_se": se,
        "samples": samples,
        "z": z,
        "verdict": verdict,
        "note": note,
        # what the paper says, where it is words rather than a number or a sign (else "")
        "paper_reads": "",
    }


def grains_rows(paper: dict, banks: pd.DataFrame, confidence: float) -> list[dict]:
    zq = norm.ppf(0.5 + 0.5 * confidence)
    rows = []
    for entry in paper["grains_per_pile"]:
        length = float(entry["L"])
        g = banks[banks["L"] == length]["N"].to_numpy(float)
        if g.size == 0:
            rows.append(_row("N", length, entry, np.nan, np.nan, np.nan, np.nan, 0, "this L is not run"))
            continue
        mean = float(g.mean())
        sd = float(g.std(ddof=1)) if g.size > 1 else np.nan
        se = sd / math.sqrt(g.size) if g.size > 1 else np.inf
        spread_z = (mean - float(entry["value"])) / math.hypot(sd, float(entry["error"]))
        note = (
            f"pile-to-pile spread: pilesim {sd:.1f}, paper {float(entry['error']):g}; "
            f"the difference is {spread_z:+.2f} combined spreads"
        )
        rows.append(
            _row(
                "N",
                length,
                entry,
                mean,
                mean - zq * se,
                mean + zq * se,
                se,
                g.size,
                note,
                confidence=confidence,
                min_samples=MIN_PILES,
            )
        )
    return rows


def boundary_rows(paper: dict, boundaries: pd.DataFrame, confidence: float) -> list[dict]:
    zq = norm.ppf(0.5 + 0.5 * confidence)
    rows = []
    for entry in paper["regime_boundaries"]:
        name, length = entry["name"], float(entry["L"])
        b = boundaries[boundaries["L"] == length]
        quantity = f"{name}: {entry['what']}"
        if b.empty:
            rows.append(_row(quantity, length, entry, np.nan, np.nan, np.nan, np.nan, 0, "this L is not run"))
            continue
        b = b.iloc[0]
        value, lo, hi, step = float(b[name]), float(b[f"{name}_lo"]), float(b[f"{name}_hi"]), float(b["grid_step"])
        if not np.isfinite(value):
            where = "below the smallest width run" if value == -np.inf else "not reached on the widths run"
            rows.append(
                _row(quantity, length, entry, np.nan, np.nan, np.nan, np.nan, int(b["piles"]), where, verdict=NOT_RUN)
            )
            continue
        boot = (hi - lo) / (2 * zq) if np.isfinite(lo) else 0.0
        se = math.hypot(boot, step / math.sqrt(12.0))  # the bootstrap and the run's own grid resolution
        note = f"midpoint of the grid widths around the change (step {step:g}); split size s* = {b['split']:g}"
        rows.append(
            _row(
                quantity,
                length,
                entry,
                value,
                (lo if np.isfinite(lo) else value) - 0.5 * step,
                (hi if np.isfinite(hi) else value) + 0.5 * step,
                se,
                int(b["piles"]),
                note,
                confidence=confidence,
                min_samples=MIN_PILES,
            )
        )
    return rows


def critical_row(paper: dict, critical: dict, peaks: pd.DataFrame, confidence: float) -> dict:
    entry = paper["critical_width_infinity"]
    quantity = "w_c(inf): linear extrapolation of w_c(L) in 1/L"
    used = [f"{L:g}" for L in critical.get("lengths_used", [])]
    flagged = peaks[~peaks["ok"]] if "ok" in peaks else peaks.iloc[0:0]
    note = f"from L = {', '.join(used)}" if used else "fewer than two sizes with a w_c"
    if len(flagged):
        note += "; left out: " + "; ".join(f"L = {r['L']:g} ({r['flag'] or 'no fit'})" for _, r in flagged.iterrows())
    if not critical.get("ok"):
        return _row(quantity, np.nan, entry, np.nan, np.nan, np.nan, np.nan, 0, note, verdict=NOT_RUN)
    zq = norm.ppf(0.5 + 0.5 * confidence)
    lo, hi = float(critical["w_c_inf_lo"]), float(critical["w_c_inf_hi"])
    se = (hi - lo) / (2 * zq)
    return _row(quantity, np.nan, entry, float(critical["w_c_inf"]), lo, hi, se, len(used), note, confidence=confidence)


# ---------------------------------------------------------------------- the qualitative statements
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


def _slope(x, y) -> float:
    x, y = np.asarray(x, float), np.asarray(y, float)
    good = np.isfinite(y)
    if good.sum() < 2:
        return np.nan
    return float(np.polyfit(x[good], y[good], 1)[0])


def _trend_row(entry, quantity, value, replicates, per_length: str, samples, confidence) -> dict:
    alpha = 0.5 * (1.0 - confidence)
    reps = np.asarray(replicates, float)
    reps = reps[np.isfinite(reps)]
    if not np.isfinite(value) or reps.size < 20:
        return _row(quantity, np.nan, entry, np.nan, np.nan, np.nan, np.nan, samples, per_length, verdict=NOT_RUN)
    lo, hi = (float(q) for q in np.quantile(reps, [alpha, 1.0 - alpha]))
    sign = int(entry["sign"])
    if (sign > 0 and lo > 0) or (sign < 0 and hi < 0):
        verdict = AGREES
    elif (sign > 0 and hi < 0) or (sign < 0 and lo > 0):
        verdict = DIFFERS
    else:
        verdict = INCONCLUSIVE
    se = float(np.std(reps, ddof=1))
    row = _row(quantity, np.nan, entry, value, lo, hi, se, samples, per_length, verdict=verdict)
    row["paper"] = float(sign)
    row["z"] = value / se if se > 0 else np.nan
    return row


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
        return _row(quantity, np.nan, entry, np.nan, np.nan, np.nan, np.nan, samples, per, verdict=NOT_RUN)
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
    row = _row(quantity, np.nan, entry, a, lo, hi, se, samples, note, verdict=verdict)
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
    reps = [_slope(lengths, col) for col in np.array(top_reps).T] if len(lengths) >= 2 else []
    value = _slope(lengths, tops) if len(lengths) >= 2 else np.nan
    rows.append(_trend_row(entry, "d(w at the sigma_h maximum)/dL", value, reps, per, samples, confidence))

    # w_c grows with L: the slope of the extrapolation (negative in 1/L)
    entry = entries["critical_width_grows"]
    if critical.get("ok"):
        zq = norm.ppf(0.5 + 0.5 * confidence)
        slope, se = float(critical["slope"]), float(critical["slope_se"])
        reps = np.random.default_rng(seed).normal(slope, se, 4000)  # the fit's normal interval
        row = _trend_row(entry, "d w_c / d(1/L)", slope, reps, "slope of the linear fit in 1/L", samples, confidence)
        row["pilesim_lo"], row["pilesim_hi"] = slope - zq * se, slope + zq * se
        rows.append(row)
    else:
        rows.append(_row("d w_c / d(1/L)", np.nan, entry, np.nan, np.nan, np.nan, np.nan, samples, "", verdict=NOT_RUN))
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
            rows.append(_row(quantity, float(length), {}, np.nan, np.nan, np.nan, np.nan, samples, verdict=NOT_RUN))
            continue
        prefers = f["preferred"].to_numpy()
        verdict = (
            AGREES if (prefers == "exponential").all() else DIFFERS if (prefers == "power law").any() else INCONCLUSIVE
        )
        note = "delta AIC per w: " + ", ".join(f"{w:g}: {d:+.1f}" for w, d in zip(f["w"], f["delta_aic"]))
        row = _row(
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


def paper_comparison(
    paper: dict,
    banks: pd.DataFrame,
    discharges: pd.DataFrame,
    heights: pd.DataFrame,
    sigma_reps: pd.DataFrame,
    peaks: pd.DataFrame,
    critical: dict,
    boundaries: pd.DataFrame,
    replicates: int = 1000,
    confidence: float = 0.95,
    seed: int = 0,
) -> pd.DataFrame:
    rows = grains_rows(paper, banks, confidence)
    rows += boundary_rows(paper, boundaries, confidence)
    rows.append(critical_row(paper, critical, peaks, confidence))
    rows += statement_rows(paper, discharges, heights, sigma_reps, critical, replicates, confidence, seed)
    rows += tail_rows(paper, discharges)
    return pd.DataFrame(rows)


def _num(x, fmt="{:.3g}") -> str:
    return "" if x is None or (isinstance(x, float) and not np.isfinite(x)) else fmt.format(x)


def comparison_markdown(table: pd.DataFrame, paper: dict, confidence: float) -> str:
    head = [
        f"Reference: {paper['citation'].strip()}",
        "",
        f"pilesim: mean or fitted value with its {100 * confidence:.0f} % interval; z: difference in units of the"
        " combined standard error (for a trend: pilesim's over its bootstrap error; the paper column is the sign"
        " it states).",
        "",
        "| quantity | L | paper | pilesim [interval] | n | z | verdict | note |",
        "|---|---|---|---|---|---|---|---|",
    ]
    lines = []
    for _, r in table.iterrows():
        paper_cell = (
            r.get("paper_reads") or (("+" if r["paper"] > 0 else "−") + " (trend)")
            if r["paper_error_kind"] == ""
            else f"{_num(r['paper'])} ± {_num(r['paper_error'])} ({r['paper_error_kind']})"
        )
        value = (
            "—"
            if not np.isfinite(r["pilesim"])
            else f"{_num(r['pilesim'], '{:.4g}')} [{_num(r['pilesim_lo'])}, {_num(r['pilesim_hi'])}]"
        )
        lines.append(
            f"| {r['quantity']} | {_num(r['L'], '{:g}')} | {paper_cell} | {value} | {int(r['samples'])} | "
            f"{_num(r['z'], '{:+.2f}')} | {r['verdict']} | {r['note']} |"
        )
    counts = table["verdict"].value_counts()
    tail = ["", "Verdicts: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + "."]
    return "\n".join(head + lines + tail) + "\n"
