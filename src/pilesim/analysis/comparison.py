"""The paper, claim by claim: every claim it makes judged once, where it makes it, against its numbers
as printed (docs/reproduction.md, "The referee's table: the rules, claim by claim").

The claims, their words and the paper's values live in ``pilesim/data/paper_values.yaml``; this module
assembles the rows (:mod:`.claims` for w_c and <h>/L, :mod:`.avalanche_claims` for F(s) and the
avalanches, N_L and its spread here), counts the verdicts by claim and writes the table.  A claim
tested at several sizes or widths has one row per part and one verdict (:func:`verdicts.claim_verdict`);
N_L is the calibration's target and is never counted as a prediction; rows marked ``information``
stand beside a prediction and are never counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy.stats import chi2, norm

from . import avalanche_claims, claims
from .verdicts import (
    AGREES,
    CALIBRATED,
    DIFFERS,
    INCONCLUSIVE,
    INFORMATION,
    MIN_PILES,
    NOT_JUDGED,
    NOT_RUN,
    PREDICTION,
    claim_row,
    claim_verdict,
    paper_se,
    z_verdict,
)

__all__ = ["AGREES", "DIFFERS", "INCONCLUSIVE", "MIN_PILES", "NOT_JUDGED", "NOT_RUN", "StudyResults", "paper_se"]


@dataclass(frozen=True)
class StudyResults:
    """What the comparison reads of one finished study: the banks (N per pile), every discharge, the
    sigma_h peaks with their bootstrap replicates and linear extrapolation, the regime split s* per L,
    and the joint fit of the collapse probability (its quantity table and its summary)."""

    banks: pd.DataFrame
    discharges: pd.DataFrame
    peaks: pd.DataFrame = field(default_factory=pd.DataFrame)
    peak_replicates: pd.DataFrame = field(default_factory=pd.DataFrame)
    critical: dict = field(default_factory=dict)
    boundaries: pd.DataFrame = field(default_factory=pd.DataFrame)
    joint: pd.DataFrame = field(default_factory=pd.DataFrame)
    joint_summary: dict = field(default_factory=dict)


def _claims(paper: dict) -> dict:
    return {c["name"]: c for c in paper["claims"]}


def grains_rows(paper: dict, banks: pd.DataFrame, confidence: float) -> list[dict]:
    """N_L per size against the paper's printed mean: z with the error of its mean (spread/sqrt(samples))
    and the rounding of its last digit; the calibration's target."""
    claim = _claims(paper)["grains_per_pile"]
    rows = []
    for entry in paper["grains_per_pile"]:
        length = float(entry["L"])
        n = banks.loc[banks["L"] == length, "N"].to_numpy(float)
        error = paper_se(entry)
        common = {"paper": entry["value"], "paper_error": error, "paper_reads": entry["printed"]}
        if n.size == 0:
            rows.append(claim_row(claim, "N_L", length, **common, note="this L is not run"))
            continue
        mean = float(n.mean())
        se = float(n.std(ddof=1)) / math.sqrt(n.size) if n.size >= MIN_PILES else math.nan
        z, verdict = z_verdict(mean, se, float(entry["value"]), error, confidence)
        zq = norm.ppf(0.5 + 0.5 * confidence)
        rows.append(
            claim_row(
                claim,
                "N_L",
                length,
                **common,
                value=mean,
                lo=mean - zq * se,
                hi=mean + zq * se,
                se=se,
                samples=n.size,
                z=z,
                verdict=verdict,
                note=f"the paper's error: {float(entry['error']):g}/√{int(entry['samples'])} ⊕ rounding "
                f"{float(entry['step']):g}/√12",
            )
        )
    return rows


def spread_p(sd: float, n: int, sigma_lo: float, sigma_hi: float) -> tuple[float, float]:
    """The largest two-sided p of (n - 1) s^2 / sigma^2 against chi2_{n-1} over sigma in
    [sigma_lo, sigma_hi], and the sigma that gives it (p is largest where the statistic is chi2's
    median, so the best sigma is that one clipped to the interval)."""
    dof = n - 1
    best = sd * math.sqrt(dof / chi2.median(dof))
    sigma = min(max(best, sigma_lo), sigma_hi)
    x = dof * sd * sd / (sigma * sigma)
    return float(min(1.0, 2.0 * min(chi2.cdf(x, dof), chi2.sf(x, dof)))), sigma


def spread_rows(paper: dict, banks: pd.DataFrame, confidence: float) -> list[dict]:
    """The spread of N_L per size against the paper's "+-" read as the pile-to-pile spread, sigma in the
    rounding interval of the printed "+-": agrees when the chi2 test of the sample variance gives
    p >= 1 - confidence for some such sigma, differs otherwise."""
    claim = _claims(paper)["grains_spread"]
    rows = []
    for entry in paper["grains_per_pile"]:
        length, err, step = float(entry["L"]), float(entry["error"]), float(entry["step"])
        sigma_lo, sigma_hi = err - 0.5 * step, err + 0.5 * step
        common = {"paper": err, "paper_reads": f"{entry['printed']}: σ in [{sigma_lo:g}, {sigma_hi:g}]"}
        n = banks.loc[banks["L"] == length, "N"].to_numpy(float)
        if n.size == 0:
            rows.append(claim_row(claim, "sd of N_L", length, **common, note="this L is not run"))
            continue
        if n.size < MIN_PILES:
            rows.append(claim_row(claim, "sd of N_L", length, **common, samples=n.size, verdict=NOT_JUDGED))
            continue
        sd, dof = float(n.std(ddof=1)), n.size - 1
        alpha = 1.0 - confidence
        lo = sd * math.sqrt(dof / chi2.ppf(1.0 - 0.5 * alpha, dof))
        hi = sd * math.sqrt(dof / chi2.ppf(0.5 * alpha, dof))
        p, sigma = spread_p(sd, n.size, sigma_lo, sigma_hi)
        rows.append(
            claim_row(
                claim,
                "sd of N_L",
                length,
                **common,
                value=sd,
                lo=lo,
                hi=hi,
                samples=n.size,
                verdict=AGREES if p >= alpha else DIFFERS,
                note=f"χ² of the sample variance on {dof} dof: p = {p:.2g} at σ = {sigma:.3g}",
            )
        )
    return rows


def paper_comparison(
    paper: dict, study: StudyResults, replicates: int = 1000, confidence: float = 0.95, seed: int = 0
) -> pd.DataFrame:
    """Every claim's rows, in the order of the paper's ``claims``."""
    c = _claims(paper)
    d = study.discharges
    rows = grains_rows(paper, study.banks, confidence) + spread_rows(paper, study.banks, confidence)
    rows += avalanche_claims.exponential_rows(c["exponential_below_w1"], d)
    bands = {}
    for entry in paper["regime_boundaries"]:
        length = float(entry["L"])
        b = study.boundaries[study.boundaries["L"] == length] if len(study.boundaries) else study.boundaries
        split = float(b["split"].iloc[0]) if len(b) else math.nan
        if length not in bands and math.isfinite(split) and (d["L"] == length).any():
            bands[length] = avalanche_claims.boundary_bands(d, length, split, replicates, confidence, seed)
        rows.append(
            avalanche_claims.band_row(
                c[entry["name"]], entry, d, split, replicates, confidence, seed, bands=bands.get(length)
            )
        )
    rows.append(avalanche_claims.coexistence_row(c["coexistence"], d, confidence))
    rows.append(claims.step_row(c["step"], study.joint, study.joint_summary))
    rows.append(claims.peak_moves_right_row(c["peak_moves_right"], study.peaks, study.peak_replicates, confidence))
    rows += claims.grows_rows(c["critical_width_grows"], study.joint, study.joint_summary)
    rows.append(claims.finite_row(c["finite_limit"], study.joint_summary))
    rows += claims.infinity_rows(
        c["critical_width_infinity"],
        paper["critical_width_infinity"],
        study.joint,
        study.joint_summary,
        study.critical,
        confidence,
    )
    rows += avalanche_claims.no_soc_rows(c["no_soc"], d, replicates, confidence, seed)
    return pd.DataFrame(rows)


def tally(table: pd.DataFrame) -> pd.DataFrame:
    """One row per claim: its role and its one verdict over its counted parts (the predictions' rows,
    or the calibrated rows), in the table's order."""
    out = []
    for name, g in table.groupby("claim", sort=False):
        role = CALIBRATED if (g["role"] == CALIBRATED).any() else PREDICTION
        parts = g[g["role"] == role]["verdict"]
        out.append({"claim": name, "title": g["title"].iloc[0], "role": role, "verdict": claim_verdict(parts)})
    return pd.DataFrame(out)


def tally_line(table: pd.DataFrame) -> str:
    """The README's count: the predictions by verdict, and how the calibrated N_L came out."""
    t = tally(table)
    pred = t[t["role"] == PREDICTION]["verdict"].value_counts()
    order = [AGREES, DIFFERS, INCONCLUSIVE, NOT_RUN]
    counts = ", ".join(f"{pred[k]} {k}" for k in order if k in pred)
    n = table[(table["role"] == CALIBRATED) & (table["verdict"] != NOT_RUN)]
    within = int((n["verdict"] == AGREES).sum())
    return (
        f"{int(pred.sum())} predictions: {counts}. N_L is calibrated (not a prediction): "
        f"{within} of {len(n)} sizes within the paper's printed value."
    )


def number_cell(x, fmt="{:.3g}") -> str:
    """``x`` formatted for a table cell; empty for a missing or non-finite value."""
    return "" if x is None or (isinstance(x, float) and not np.isfinite(x)) else fmt.format(x)


def _value_cell(r) -> str:
    if not np.isfinite(r["pilesim"]):
        return "—"
    interval = (
        f" [{number_cell(r['pilesim_lo'])}, {number_cell(r['pilesim_hi'])}]"
        if np.isfinite(r["pilesim_lo"]) and np.isfinite(r["pilesim_hi"])
        else ""
    )
    return f"{number_cell(r['pilesim'], '{:.4g}')}{interval}"


def comparison_markdown(table: pd.DataFrame, paper: dict, confidence: float) -> str:
    """The table by claim (each claim's verdict on its first row, its parts after), the tally, and
    the claims in the paper's words."""
    verdicts = tally(table).set_index("claim")
    numbers = {name: k + 1 for k, name in enumerate(verdicts.index)}
    lines = [
        f"Reference: {paper['citation'].strip()}",
        "",
        f"One verdict per claim (**bold**; counted unless calibrated), then its parts. pilesim: value with its "
        f"{100 * confidence:.0f} % interval; the paper's values carry the rounding of their last printed digit.",
        "",
        "| # | claim (section) | verdict | L | what is measured | paper | pilesim [interval] | n | z | part | note |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    seen = set()
    for _, r in table.iterrows():
        first = r["claim"] not in seen
        seen.add(r["claim"])
        v = verdicts.loc[r["claim"]]
        head = (
            f"{numbers[r['claim']]} | {r['title']} ({r['section']}) | **{v['verdict']}**"
            + (" (calibrated)" if v["role"] == CALIBRATED else "")
            if first
            else " | | "
        )
        part = r["verdict"] + (" (information)" if r["role"] == INFORMATION else "")
        lines.append(
            f"| {head} | {number_cell(r['L'], '{:g}')} | {r['quantity']} | {r['paper_reads']} | {_value_cell(r)} "
            f"| {int(r['samples'])} | {number_cell(r['z'], '{:+.2f}')} | {part} | {r['note']} |"
        )
    lines += ["", tally_line(table), "", "The claims in the paper's words:", ""]
    lines += [f"{numbers[c['name']]}. {c['section']}: “{c['words']}”" for c in paper["claims"] if c["name"] in numbers]
    return "\n".join(lines) + "\n"


def claims_markdown(table: pd.DataFrame, paper: dict) -> str:
    """The README's view of the table: one row per claim with its verdict and its first part's numbers,
    and the tally; every part, its note and the paper's words are in the whole table
    (:func:`comparison_markdown`, ``results/paper_comparison.md``)."""
    verdicts = tally(table).set_index("claim")
    lines = [
        f"Reference: {paper['citation'].strip()}",
        "",
        "| # | claim (section) | verdict | L | what is measured | paper | pilesim [interval] | z |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k, (name, g) in enumerate(table.groupby("claim", sort=False)):
        r, v = g.iloc[0], verdicts.loc[name]
        verdict = f"**{v['verdict']}**" + (" (calibrated)" if v["role"] == CALIBRATED else "")
        lines.append(
            f"| {k + 1} | {r['title']} ({r['section']}) | {verdict} | {number_cell(r['L'], '{:g}')} | {r['quantity']}"
            f"{' (and more parts)' if len(g) > 1 else ''} | {r['paper_reads']} | {_value_cell(r)} "
            f"| {number_cell(r['z'], '{:+.2f}')} |"
        )
    return "\n".join([*lines, "", tally_line(table)]) + "\n"
