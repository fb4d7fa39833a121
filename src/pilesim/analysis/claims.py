"""The paper's claims on w_c and <h>/L, judged on the joint fit of every discharge and on the sigma_h
peaks (docs/reproduction.md, "The referee's table: the rules, claim by claim"):

- "<h>/L tends to a step": theta of the best form with a finite limit (delta(L) ~ L^-theta);
- "the peak center moves to the right": the slope of the sigma_h peaks' w_c(L) against L;
- "w_c grows with L": d w_c/dL of the best form at every size run;
- "w_c tends to a finite value": the forms with a finite limit against those without (AIC);
- "w_c(inf) = 5.0 +- 0.1": w_inf of the paper's form (i), the peaks' linear fit beside it.

Every function returns rows of :func:`pilesim.analysis.verdicts.claim_row`; the joint fit is given
as its quantity table (``collapse_joint.csv``) and summary (``collapse_joint.json``).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.stats import norm

from .scaling import FINITE, FORMS, UNBOUNDED, finite_limit
from .verdicts import (
    AGREES,
    DIFFERS,
    INCONCLUSIVE,
    INFORMATION,
    NOT_RUN,
    claim_row,
    paper_se,
    side_verdict,
    z_verdict,
)


def _forms(summary: dict) -> dict:
    return summary.get("forms", {}) if summary else {}


def best_form(summary: dict, finite: bool | None = None) -> str | None:
    """The form of the smallest AIC (among those with a finite limit, or without one, if ``finite``
    says so); None without a joint fit."""
    forms = {f: v for f, v in _forms(summary).items() if finite is None or FORMS[f][1] == finite}
    return min(forms, key=lambda f: forms[f]["aic"]) if forms else None


def quantity(joint: pd.DataFrame, form: str | None, name: str):
    """The row of ``name`` under ``form`` in the joint fit's table, or None."""
    if form is None or joint.empty:
        return None
    hit = joint[(joint["form"] == form) & (joint["quantity"] == name)]
    return None if hit.empty else hit.iloc[0]


def _judged(verdict: str) -> str:
    """A value without an interval (its bootstrap did not give one) cannot be placed either side of 0."""
    return INCONCLUSIVE if verdict == NOT_RUN else verdict


def _samples(summary: dict) -> int:
    return int(summary.get("discharges", 0)) if summary else 0


def step_row(claim: dict, joint: pd.DataFrame, summary: dict) -> dict:
    """theta > 0 (the transition sharpens as L grows): agrees when its interval lies above 0, differs
    when below, inconclusive when it holds 0."""
    form = best_form(summary, finite=True)
    q = quantity(joint, form, "theta")
    quantity_name = "θ: the transition width δ(L) ∝ L^−θ"
    if q is None:
        return claim_row(claim, quantity_name, paper_reads="θ > 0", note=summary.get("why_not", "no joint fit"))
    note = (
        f"the best form with a finite limit ({form}); profile interval [{q['profile_lo']:.3g}, {q['profile_hi']:.3g}]"
    )
    return _above_zero_row(claim, quantity_name, q, summary, "θ > 0", note)


def _above_zero_row(claim: dict, name: str, q, summary: dict, paper_reads: str, note: str, length=math.nan) -> dict:
    """A joint-fit quantity ``q`` (its estimate, robust error and interval) judged by whether its
    interval lies above 0."""
    return claim_row(
        claim,
        name,
        length,
        paper_reads=paper_reads,
        value=q["estimate"],
        lo=q["lo"],
        hi=q["hi"],
        se=q["robust_se"],
        samples=_samples(summary),
        verdict=_judged(side_verdict(float(q["lo"]), float(q["hi"]), +1)),
        note=note,
    )


def peak_moves_right_row(claim: dict, peaks: pd.DataFrame, replicates: pd.DataFrame, confidence: float) -> dict:
    """The slope of the sigma_h peaks' w_c(L) against L over the sizes with a located peak, its
    interval from the peaks' bootstrap replicates (each replicate's w_c at every such size refitted):
    agrees when it lies above 0."""
    ok = peaks[peaks["ok"].astype(bool)].sort_values("L") if len(peaks) else peaks
    quantity_name = "d w_c/dL of the σ_h peaks"
    per = "w_c per L: " + ", ".join(f"{r.L:g}: {r.w_c:.3f}" for r in ok.itertuples())
    if len(ok) < 2:
        return claim_row(claim, quantity_name, paper_reads="> 0", note="fewer than two sizes with a located peak")
    x = ok["L"].to_numpy(float)
    value = float(np.polyfit(x, ok["w_c"].to_numpy(float), 1)[0])
    table = replicates[replicates["L"].isin(x)].pivot(index="replicate", columns="L", values="w_c")[x].to_numpy()
    table = table[np.all(np.isfinite(table), axis=1)]
    if len(table) < 20:
        return claim_row(claim, quantity_name, paper_reads="> 0", value=value, note=per + "; too few replicates")
    slopes = np.polyfit(x, table.T, 1)[0]
    alpha = 0.5 * (1.0 - confidence)
    lo, hi = (float(v) for v in np.quantile(slopes, [alpha, 1.0 - alpha]))
    return claim_row(
        claim,
        quantity_name,
        paper_reads="> 0",
        value=value,
        lo=lo,
        hi=hi,
        se=float(np.std(slopes, ddof=1)),
        samples=len(ok),
        verdict=side_verdict(lo, hi, +1),
        note=per,
    )


def grows_rows(claim: dict, joint: pd.DataFrame, summary: dict) -> list[dict]:
    """d w_c/dL of the best form at every size run, one row each: agrees where its interval lies
    above 0, differs where below (the claim: differs when one size differs, agrees when all agree)."""
    form = best_form(summary)
    rows = []
    for length in summary.get("lengths", []) if form else []:
        q = quantity(joint, form, f"dw_c_dL_{length:g}")
        if q is None:
            continue
        name = "d w_c/dL of the joint fit's best form"
        rows.append(_above_zero_row(claim, name, q, summary, "> 0", f"the best form ({form})", length))
    if not rows:
        rows.append(claim_row(claim, "d w_c/dL of the joint fit's best form", paper_reads="> 0", note="no joint fit"))
    return rows


def finite_row(claim: dict, summary: dict) -> dict:
    """The AIC of the best form with a finite limit minus that of the best without one: finite (<= -2)
    agrees, without limit (>= 2) differs, undecided is inconclusive."""
    quantity_name = "AIC: best finite form − best form without a limit"
    if not _forms(summary):
        return claim_row(claim, quantity_name, paper_reads="finite", note=summary.get("why_not", "no joint fit"))
    gap = float(summary["aic_finite_minus_unbounded"])
    reading = finite_limit(gap)
    verdict = AGREES if reading == FINITE else DIFFERS if reading == UNBOUNDED else INCONCLUSIVE
    forms = ", ".join(
        f"{f} {v['aic'] - min(u['aic'] for u in _forms(summary).values()):.1f}" for f, v in _forms(summary).items()
    )
    return claim_row(
        claim,
        quantity_name,
        paper_reads="finite",
        value=gap,
        samples=_samples(summary),
        verdict=verdict,
        note=f"{reading}; ΔAIC per form: {forms}",
    )


def infinity_rows(claim: dict, entry: dict, joint: pd.DataFrame, summary: dict, critical: dict, confidence: float):
    """w_inf of the paper's form (i) against 5.0 +- 0.1 (its error and its rounding); the sigma_h
    peaks' linear fit in 1/L beside it as information, by the same z."""
    zq = norm.ppf(0.5 + 0.5 * confidence)
    error = paper_se(entry)
    reads = entry.get("printed", "")
    rows = []
    q = quantity(joint, "inverse_L", "w_inf")
    name = "w_∞ of the joint fit, form (i) w_∞ − a/L"
    if q is None:
        rows.append(claim_row(claim, name, paper=entry["value"], paper_error=error, paper_reads=reads))
    else:
        se = (float(q["hi"]) - float(q["lo"])) / (2.0 * zq)
        z, verdict = z_verdict(float(q["estimate"]), se, float(entry["value"]), error, confidence)
        rows.append(
            claim_row(
                claim,
                name,
                paper=entry["value"],
                paper_error=error,
                paper_reads=reads,
                value=q["estimate"],
                lo=q["lo"],
                hi=q["hi"],
                se=se,
                samples=_samples(summary),
                z=z,
                verdict=verdict,
                note=f"profile interval [{q['profile_lo']:.3g}, {q['profile_hi']:.3g}]",
            )
        )
    name = "w_c(∞) of the σ_h peaks, linear in 1/L (the paper's own procedure)"
    if not critical.get("ok"):
        rows.append(
            claim_row(claim, name, paper=entry["value"], paper_error=error, paper_reads=reads, role=INFORMATION)
        )
        return rows
    lo, hi = float(critical["w_c_inf_lo"]), float(critical["w_c_inf_hi"])
    se = (hi - lo) / (2.0 * zq)
    z, verdict = z_verdict(float(critical["w_c_inf"]), se, float(entry["value"]), error, confidence)
    used = ", ".join(f"{x:g}" for x in critical.get("lengths_used", []))
    rows.append(
        claim_row(
            claim,
            name,
            paper=entry["value"],
            paper_error=error,
            paper_reads=reads,
            value=critical["w_c_inf"],
            lo=lo,
            hi=hi,
            se=se,
            samples=len(critical.get("lengths_used", [])),
            z=z,
            verdict=verdict,
            role=INFORMATION,
            note=f"from L = {used}",
        )
    )
    return rows
