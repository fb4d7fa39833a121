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

from .boundaries import THRESHOLD, smooth_boundaries
from .statements import statement_rows, tail_rows
from .verdicts import (
    AGREES,
    DIFFERS,
    INCONCLUSIVE,
    MIN_PILES,
    NOT_JUDGED,
    NOT_RUN,
    paper_row,
    paper_se,
)

__all__ = ["AGREES", "DIFFERS", "INCONCLUSIVE", "MIN_PILES", "NOT_JUDGED", "NOT_RUN", "paper_se"]


def grains_rows(paper: dict, banks: pd.DataFrame, confidence: float) -> list[dict]:
    zq = norm.ppf(0.5 + 0.5 * confidence)
    rows = []
    for entry in paper["grains_per_pile"]:
        length = float(entry["L"])
        g = banks[banks["L"] == length]["N"].to_numpy(float)
        if g.size == 0:
            rows.append(paper_row("N", length, entry, np.nan, np.nan, np.nan, np.nan, 0, "this L is not run"))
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
            paper_row(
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


def boundary_rows(
    paper: dict, boundaries: pd.DataFrame, discharges: pd.DataFrame, confidence: float, replicates: int, seed: int
) -> list[dict]:
    """w1 and w2 from the logistic fit of the share of large avalanches (:mod:`pilesim.analysis.boundaries`),
    with their pile-bootstrap intervals and, in the note, the same fit on a quarter and a half of the
    piles and the local grid spacing; then P_large at the paper's w1 and P_small at its w2 against the
    threshold that defines them."""
    rows, probes, fits = [], [], {}
    for entry in paper["regime_boundaries"]:
        name, length = entry["name"], float(entry["L"])
        b = boundaries[boundaries["L"] == length]
        quantity = f"{name}: {entry['what']}"
        if b.empty:
            rows.append(paper_row(quantity, length, entry, np.nan, np.nan, np.nan, np.nan, 0, "this L is not run"))
            continue
        b = b.iloc[0]
        if length not in fits:  # one fit (and its bootstrap) per L serves w1, w2 and both probes there
            probe_widths = [float(e["value"]) for e in paper["regime_boundaries"] if float(e["L"]) == length]
            fits[length] = smooth_boundaries(
                discharges, length, float(b["split"]), probe_widths, replicates, confidence, seed
            )
        fit = fits[length]
        value, piles = fit[name], int(b["piles"])
        if not np.isfinite(value):
            note = "no transition of the share of large avalanches on the widths run"
            rows.append(
                paper_row(quantity, length, entry, np.nan, np.nan, np.nan, np.nan, piles, note, verdict=NOT_RUN)
            )
            continue
        where = f"P_large = {THRESHOLD:g}" if name == "w1" else f"P_small = {THRESHOLD:g}"
        note = (
            f"where {where} on the logistic fit; {fit['quarter_piles']} piles: {fit[name + '_quarter']:.2f}, "
            f"{fit['half_piles']}: {fit[name + '_half']:.2f}, all: {value:.2f}; local grid spacing "
            f"{fit[name + '_spacing']:g}; s* = {b['split']:g}"
        )
        row = paper_row(
            quantity,
            length,
            entry,
            value,
            fit[f"{name}_lo"],
            fit[f"{name}_hi"],
            fit[f"{name}_se"],
            piles,
            note,
            confidence=confidence,
            min_samples=MIN_PILES,
        )
        rows.append(row)
        p, lo, hi = fit[f"p_large_at_{float(entry['value']):g}"]
        share, what = (p, "P_large") if name == "w1" else (1.0 - p, "P_small")
        lo, hi = (lo, hi) if name == "w1" else (1.0 - hi, 1.0 - lo)
        probe = {"value": THRESHOLD, "error": 0.0, "error_kind": "standard_error"}
        probes.append(
            paper_row(
                f"{what} at the paper's {name} = {float(entry['value']):g}: {THRESHOLD:.0%} defines {name}",
                length,
                probe,
                share,
                lo,
                hi,
                (hi - lo) / (2 * norm.ppf(0.5 + 0.5 * confidence)),
                piles,
                "on the logistic fit",
                confidence=confidence,
                min_samples=MIN_PILES,
            )
        )
    return rows + probes


def critical_row(paper: dict, critical: dict, peaks: pd.DataFrame, confidence: float) -> dict:
    entry = paper["critical_width_infinity"]
    quantity = "w_c(inf): linear extrapolation of w_c(L) in 1/L"
    used = [f"{L:g}" for L in critical.get("lengths_used", [])]
    flagged = peaks[~peaks["ok"]] if "ok" in peaks else peaks.iloc[0:0]
    note = f"from L = {', '.join(used)}" if used else "fewer than two sizes with a w_c"
    if len(flagged):
        note += "; left out: " + "; ".join(f"L = {r['L']:g} ({r['flag'] or 'no fit'})" for _, r in flagged.iterrows())
    if not critical.get("ok"):
        return paper_row(quantity, np.nan, entry, np.nan, np.nan, np.nan, np.nan, 0, note, verdict=NOT_RUN)
    zq = norm.ppf(0.5 + 0.5 * confidence)
    lo, hi = float(critical["w_c_inf_lo"]), float(critical["w_c_inf_hi"])
    se = (hi - lo) / (2 * zq)
    return paper_row(
        quantity, np.nan, entry, float(critical["w_c_inf"]), lo, hi, se, len(used), note, confidence=confidence
    )


# ---------------------------------------------------------------------- the qualitative statements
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
    rows += boundary_rows(paper, boundaries, discharges, confidence, replicates, seed)
    rows.append(critical_row(paper, critical, peaks, confidence))
    rows += statement_rows(paper, discharges, heights, sigma_reps, critical, replicates, confidence, seed)
    rows += tail_rows(paper, discharges)
    return pd.DataFrame(rows)


def number_cell(x, fmt="{:.3g}") -> str:
    """``x`` formatted for a table cell; empty for a missing or non-finite value."""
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
            else f"{number_cell(r['paper'])} ± {number_cell(r['paper_error'])} ({r['paper_error_kind']})"
        )
        interval = (
            f" [{number_cell(r['pilesim_lo'])}, {number_cell(r['pilesim_hi'])}]"
            if np.isfinite(r["pilesim_lo"]) and np.isfinite(r["pilesim_hi"])
            else ""
        )
        value = "—" if not np.isfinite(r["pilesim"]) else f"{number_cell(r['pilesim'], '{:.4g}')}{interval}"
        lines.append(
            f"| {r['quantity']} | {number_cell(r['L'], '{:g}')} | {paper_cell} | {value} | {int(r['samples'])} | "
            f"{number_cell(r['z'], '{:+.2f}')} | {r['verdict']} | {r['note']} |"
        )
    counts = table["verdict"].value_counts()
    tail = ["", "Verdicts: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + "."]
    return "\n".join(head + lines + tail) + "\n"
