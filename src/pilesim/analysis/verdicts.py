"""The verdicts of the comparison with the paper, and one row of it (see :mod:`pilesim.analysis.comparison`).

A row tests one claim of the paper (``claim``, its ``section`` and ``words``) at one size, or over all
of them; ``role`` says whether its verdict counts: ``prediction`` (counted in the tally),
``calibrated`` (the calibration rule's target, N_L: shown, never counted) or ``information``
(beside a prediction, never counted).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import norm

NOT_RUN = "not run at this configuration"
AGREES, DIFFERS, INCONCLUSIVE = "agrees", "differs", "inconclusive"
#: fewest piles behind a mean (N, a regime boundary) for a verdict on it
MIN_PILES = 5
NOT_JUDGED = f"not judged: fewer than {MIN_PILES} piles"
PREDICTION, CALIBRATED, INFORMATION = "prediction", "calibrated", "information"


def rounding_sd(entry: dict) -> float:
    """The sd of the rounding of a printed value's last digit: uniform over its step (0 without one)."""
    return float(entry.get("step", 0.0)) / math.sqrt(12.0)


def paper_se(entry: dict) -> float:
    """The standard error of a paper value as printed: its quoted error read as ``error_kind`` says,
    with the rounding of its last printed digit (``step``) in quadrature.  A ``resolution`` (a value
    read on a grid) is its own rounding: uniform over twice the quoted half step."""
    kind, err = entry["error_kind"], float(entry["error"])
    if kind == "spread":
        quoted = err / math.sqrt(float(entry["samples"]))
    elif kind == "resolution":
        return 2.0 * err / math.sqrt(12.0)
    elif kind == "standard_error":
        quoted = err
    else:
        raise ValueError(f"unknown error_kind {kind!r} in the paper's values")
    return math.hypot(quoted, rounding_sd(entry))


def z_verdict(value, se, paper, paper_error, confidence: float) -> tuple[float, str]:
    """z = (pilesim - paper) / sqrt(se^2 + paper_error^2) and agrees when |z| <= the two-sided
    quantile of ``confidence``; (NaN, NOT_RUN) without a value, (NaN, NOT_JUDGED) without an error."""
    if not np.isfinite(value):
        return math.nan, NOT_RUN
    if not np.isfinite(se):
        return math.nan, NOT_JUDGED
    combined = math.hypot(se, paper_error)
    z = (value - paper) / combined if combined > 0 else math.copysign(math.inf, value - paper)
    return float(z), AGREES if abs(z) <= norm.ppf(0.5 + 0.5 * confidence) else DIFFERS


def side_verdict(lo: float, hi: float, sign: int) -> str:
    """A sign the paper states against an interval: agrees when the interval lies on the paper's side
    of 0, differs when on the other, inconclusive when it holds 0; not run without one."""
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return NOT_RUN
    if (sign > 0 and lo > 0) or (sign < 0 and hi < 0):
        return AGREES
    if (sign > 0 and hi < 0) or (sign < 0 and lo > 0):
        return DIFFERS
    return INCONCLUSIVE


def claim_row(
    claim: dict,
    quantity: str,
    length=math.nan,
    *,
    paper=math.nan,
    paper_error=math.nan,
    paper_reads: str = "",
    value=math.nan,
    lo=math.nan,
    hi=math.nan,
    se=math.nan,
    samples: int = 0,
    z=math.nan,
    verdict: str = NOT_RUN,
    role: str | None = None,
    note: str = "",
) -> dict:
    """One row of the table: the claim it tests, the paper's value as printed and its error (all of
    it: the quoted one and the rounding), pilesim's value with its interval, z and the verdict."""
    return {
        "claim": claim["name"],
        "title": claim.get("title", claim["name"]),
        "role": role or claim["role"],
        "section": claim["section"],
        "words": claim["words"],
        "quantity": quantity,
        "L": float(length),
        "paper": float(paper),
        "paper_error": float(paper_error),
        "paper_reads": paper_reads,
        "pilesim": float(value),
        "pilesim_lo": float(lo),
        "pilesim_hi": float(hi),
        "pilesim_se": float(se),
        "samples": int(samples),
        "z": float(z),
        "verdict": verdict,
        "note": note,
    }


def claim_verdict(verdicts) -> str:
    """A claim tested at several sizes or widths, over the parts run: differs when one differs, agrees
    when every one agrees, inconclusive otherwise (a part not judged among them); not run when no
    part was run."""
    v = [str(x) for x in verdicts if str(x) != NOT_RUN]
    if not v:
        return NOT_RUN
    if DIFFERS in v:
        return DIFFERS
    if all(x == AGREES for x in v):
        return AGREES
    return INCONCLUSIVE
