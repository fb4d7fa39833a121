"""The verdicts of the comparison with the paper, and one row of it (see :mod:`pilesim.analysis.comparison`)."""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import norm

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


def paper_row(
    quantity, length, entry, value, lo, hi, se, samples, note="", verdict=None, confidence=0.95, min_samples=0
):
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


def trend_row(entry, quantity, value, replicates, per_length: str, samples, confidence) -> dict:
    alpha = 0.5 * (1.0 - confidence)
    reps = np.asarray(replicates, float)
    reps = reps[np.isfinite(reps)]
    if not np.isfinite(value) or reps.size < 20:
        return paper_row(quantity, np.nan, entry, np.nan, np.nan, np.nan, np.nan, samples, per_length, verdict=NOT_RUN)
    lo, hi = (float(q) for q in np.quantile(reps, [alpha, 1.0 - alpha]))
    sign = int(entry["sign"])
    if (sign > 0 and lo > 0) or (sign < 0 and hi < 0):
        verdict = AGREES
    elif (sign > 0 and hi < 0) or (sign < 0 and lo > 0):
        verdict = DIFFERS
    else:
        verdict = INCONCLUSIVE
    se = float(np.std(reps, ddof=1))
    row = paper_row(quantity, np.nan, entry, value, lo, hi, se, samples, per_length, verdict=verdict)
    row["paper"] = float(sign)
    row["z"] = value / se if se > 0 else np.nan
    return row
