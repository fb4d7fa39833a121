"""The paper's claims on the discharge avalanches, judged where it makes them (docs/reproduction.md,
"The referee's table: the rules, claim by claim"):

- F(s) a single exponential below w = 2.9 at L = 75 (the other sizes beside it, as information);
- w1 = 2.9 and w2 = 4.0 at L = 75, as bands over the thresholds of "appears" and "gone";
- the two regimes coexist between them: some width there both collapses and clogs;
- no SOC: below w1, the size scale of the clogged avalanches does not grow with L.

Every function returns rows of :func:`pilesim.analysis.verdicts.claim_row`.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
from scipy.stats import beta

from .boundaries import BAND_THRESHOLDS, boundary_bands
from .collapse import COLLAPSE_HEIGHT
from .statistics import length_picks
from .tails import tails
from .verdicts import AGREES, DIFFERS, INCONCLUSIVE, INFORMATION, NOT_RUN, claim_row

EPS = 1e-9


def exponential_rows(claim: dict, discharges: pd.DataFrame) -> list[dict]:
    """Per L, the exponential against the power law at every run w below the claim's width with
    enough avalanches: agrees when every such w prefers the exponential (AIC by 2), differs when one
    prefers the power law, inconclusive otherwise.  The verdict counts at the claim's L only."""
    below, where = float(claim["below_w"]), float(claim["L"])
    d = discharges[discharges["w"] < below - EPS]
    fits = tails(d) if len(d) else pd.DataFrame(columns=["L", "w", "preferred"])
    lengths = [where] + sorted(set(discharges["L"].unique()) - {where})  # the counted size first
    rows = []
    for length in lengths:
        f = fits[(fits["L"] == length) & (fits["preferred"] != "too few avalanches")]
        role = None if math.isclose(length, where) else INFORMATION
        quantity = f"share of w < {below:g} whose F(s) prefers the exponential law"
        samples = int((d["L"] == length).sum())
        if f.empty:
            rows.append(claim_row(claim, quantity, length, paper_reads="1 (every w)", samples=samples, role=role))
            continue
        prefers = f["preferred"].to_numpy()
        verdict = (
            AGREES if (prefers == "exponential").all() else DIFFERS if (prefers == "power law").any() else INCONCLUSIVE
        )
        note = "ΔAIC per w (positive: exponential): " + ", ".join(
            f"{w:g}: {x:+.1f}" for w, x in zip(f["w"], f["delta_aic"])
        )
        rows.append(
            claim_row(
                claim,
                quantity,
                length,
                paper_reads="1 (every w)",
                value=float((prefers == "exponential").mean()),
                samples=samples,
                verdict=verdict,
                role=role,
                note=note,
            )
        )
    return rows


def band_row(
    claim: dict,
    entry: dict,
    discharges: pd.DataFrame,
    split: float,
    replicates: int,
    confidence: float,
    seed: int,
    bands: dict | None = None,
) -> dict:
    """w1 or w2 (``entry``) as a band of the logistic fit of P_large over the thresholds
    :data:`BAND_THRESHOLDS`: agrees when the paper's value, with its reading resolution, meets the band;
    differs when it lies outside.  ``bands``: :func:`boundary_bands` already computed at this L."""
    name, length = entry["name"], float(entry["L"])
    what = "P_large" if name == "w1" else "P_small"
    quantity = f"{name}: where {what} = " + ", ".join(f"{100 * t:g} %" for t in BAND_THRESHOLDS)
    paper = float(entry["value"])
    paper_lo, paper_hi = paper - float(entry["error"]), paper + float(entry["error"])
    reads = f"{entry.get('printed', paper)}, read on a 0.2 grid: [{paper_lo:g}, {paper_hi:g}]"
    if not (discharges["L"] == length).any() or not math.isfinite(split):
        return claim_row(claim, quantity, length, paper=paper, paper_reads=reads, note="this L is not run")
    b = bands or boundary_bands(discharges, length, split, replicates, confidence, seed)
    lo, hi = b[f"{name}_band"]
    values = [b["at"][t][name][0] for t in BAND_THRESHOLDS]
    note = f"{name} at " + ", ".join(f"{100 * t:g} %: {v:.2f}" for t, v in zip(BAND_THRESHOLDS, values))
    note += f"; logistic centre {b['centre']:.2f}, scale {b['scale']:.3f}; s* = {split:g}"
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return claim_row(claim, quantity, length, paper=paper, paper_reads=reads, samples=b["piles"], note=note)
    verdict = AGREES if paper_lo <= hi and paper_hi >= lo else DIFFERS
    middle = values[BAND_THRESHOLDS.index(0.05)] if 0.05 in BAND_THRESHOLDS else 0.5 * (lo + hi)
    return claim_row(
        claim,
        quantity,
        length,
        paper=paper,
        paper_error=float(entry["error"]),
        paper_reads=reads,
        value=middle,
        lo=lo,
        hi=hi,
        samples=b["piles"],
        verdict=verdict,
        note=note,
    )


def clopper_pearson(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """The exact binomial interval of k successes in n."""
    alpha = 1.0 - confidence
    lo = 0.0 if k == 0 else float(beta.ppf(0.5 * alpha, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1.0 - 0.5 * alpha, k + 1, n - k))
    return lo, hi


def coexistence_row(claim: dict, discharges: pd.DataFrame, confidence: float) -> dict:
    """Every run w in the claim's range at its L: collapses (h = 0) and clogs counted; agrees when
    some w has both, each share's Clopper-Pearson interval above 0; differs when none has."""
    length = float(claim["L"])
    first, last = (float(x) for x in claim["between"])
    d = discharges[(discharges["L"] == length) & (discharges["w"] >= first - EPS) & (discharges["w"] <= last + EPS)]
    quantity = f"widths in [{first:g}, {last:g}] with both collapses and clogs"
    if d.empty:
        return claim_row(claim, quantity, length, paper_reads="some", note="no width run there")
    parts, both = [], 0
    for w, g in d.groupby("w"):
        n = len(g)
        k = int((g["centre_height"] / g["L"] <= COLLAPSE_HEIGHT).sum())
        lo_c, _ = clopper_pearson(k, n, confidence)
        lo_k, _ = clopper_pearson(n - k, n, confidence)
        both += lo_c > 0 and lo_k > 0
        parts.append(f"{w:g}: {k}/{n}")
    return claim_row(
        claim,
        quantity,
        length,
        paper_reads="some",
        value=both,
        samples=len(d),
        verdict=AGREES if both else DIFFERS,
        note="collapsed/discharged per w: " + ", ".join(parts),
    )


def clogged_sizes(discharges: pd.DataFrame, length: float, widths) -> np.ndarray:
    """[pile, w] avalanche size of each clogged discharge (h > 0) at one L, over all its piles (the
    bootstrap's rows); NaN where the pile collapsed or was not discharged."""
    g = discharges[discharges["L"] == length]
    clogged = g["avalanche_size"].astype(float).where(g["centre_height"] / g["L"] > COLLAPSE_HEIGHT)
    table = g.assign(s=clogged).pivot_table(index="pile_id", columns="w", values="s", aggfunc="first", dropna=False)
    return table.reindex(columns=widths).to_numpy(float)


def _means(sizes: dict, lengths, picks: dict | None = None) -> np.ndarray:
    """(W, len(lengths)) mean clogged size per (w, L), each L's piles taken as ``picks[L]``."""
    cols = []
    for length in lengths:
        s = sizes[length] if picks is None else sizes[length][picks[length]]
        with warnings.catch_warnings():  # a width where no pile clogged: NaN, said so by the mean
            warnings.simplefilter("ignore", RuntimeWarning)
            cols.append(np.nanmean(s, axis=0))
    return np.stack(cols, axis=1)


def _exponent(means: np.ndarray, lengths) -> float:
    """kappa of ln <s>_{w,L} = alpha_w + kappa ln L, least squares over the cells with <s> > 0 (each
    width its own intercept): the slope of the within-width deviations."""
    x = np.log(np.asarray(lengths, float))[None, :].repeat(means.shape[0], 0)
    good = np.isfinite(means) & (means > 0)
    y = np.where(good, np.log(np.where(good, means, 1.0)), np.nan)
    x = np.where(good, x, np.nan)
    keep = good.sum(axis=1) >= 2
    if not keep.any():
        return math.nan
    dx = x[keep] - np.nanmean(x[keep], axis=1, keepdims=True)
    dy = y[keep] - np.nanmean(y[keep], axis=1, keepdims=True)
    den = np.nansum(dx * dx)
    return float(np.nansum(dx * dy) / den) if den > 0 else math.nan


def no_soc_rows(claim: dict, discharges: pd.DataFrame, replicates: int, confidence: float, seed: int) -> list[dict]:
    """At every run w up to the claim's width, the mean size of the clogged avalanches (h > 0) against
    L: one exponent kappa common to those widths (ln <s> = alpha_w + kappa ln L) with its pile-bootstrap
    interval, the claim's row (agrees when the interval reaches 0 or lies below it, differs when above
    0: the scale grows with the system); each width's own exponent beside it, as information."""
    top = float(claim["below_w"])
    d = discharges[discharges["w"] <= top + EPS]
    lengths = sorted(d["L"].unique())
    quantity = f"κ: ⟨s⟩ of the clogged avalanches ∝ L^κ at w ≤ {top:g}"
    counts = d.groupby("w")["L"].nunique()
    widths = sorted(float(w) for w, n in counts.items() if n >= 2)
    if len(lengths) < 2 or not widths:
        return [claim_row(claim, quantity, paper_reads="κ ≤ 0 (no growth)", note="fewer than two sizes")]
    sizes = {length: clogged_sizes(d, length, widths) for length in lengths}
    means = _means(sizes, lengths)
    picks = {length: length_picks(sizes[length].shape[0], replicates, seed, length) for length in lengths}
    boot = [_means(sizes, lengths, {length: picks[length][b] for length in lengths}) for b in range(replicates)]
    clogged = int(sum(np.isfinite(x).sum() for x in sizes.values()))
    alpha = 0.5 * (1.0 - confidence)

    def interval(values):
        values = values[np.isfinite(values)]
        if values.size < 20:
            return math.nan, math.nan, math.nan
        lo, hi = np.quantile(values, [alpha, 1.0 - alpha])
        return float(lo), float(hi), float(np.std(values, ddof=1))

    kappa = _exponent(means, lengths)
    lo, hi, se = interval(np.array([_exponent(m, lengths) for m in boot]))
    verdict = NOT_RUN if not math.isfinite(lo) else DIFFERS if lo > 0 else AGREES
    per_w = ", ".join(
        f"{w:g}: " + "/".join("—" if not np.isfinite(v) else f"{v:.1f}" for v in means[i]) for i, w in enumerate(widths)
    )
    rows = [
        claim_row(
            claim,
            quantity,
            paper_reads="κ ≤ 0 (no growth)",
            value=kappa,
            lo=lo,
            hi=hi,
            se=se,
            samples=clogged,
            verdict=verdict,
            note=f"⟨s⟩ per w at L = {'/'.join(f'{x:g}' for x in lengths)}: {per_w}",
        )
    ]
    for i, w in enumerate(widths):
        k = _exponent(means[i : i + 1], lengths)
        lo_w, hi_w, se_w = interval(np.array([_exponent(m[i : i + 1], lengths) for m in boot]))
        verdict_w = NOT_RUN if not math.isfinite(lo_w) else DIFFERS if lo_w > 0 else AGREES
        rows.append(
            claim_row(
                claim,
                f"κ at w = {w:g}",
                paper_reads="κ ≤ 0",
                value=k,
                lo=lo_w,
                hi=hi_w,
                se=se_w,
                samples=int(sum(np.isfinite(x[:, i]).sum() for x in sizes.values())),
                verdict=verdict_w,
                role=INFORMATION,
            )
        )
    return rows
