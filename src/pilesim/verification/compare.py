"""How the verification studies compare two samples: the statistics every study shares.

A study runs the same observables twice (at two time steps, two engines, two rules) and asks
whether they differ: :func:`deviation` for two independent estimates, :func:`paired_z` for two
runs of the same piles, a two-sample KS test for a distribution; :func:`difference_counts` and
:func:`verdict` turn a table of such comparisons into counts against chance (95 % each, and
family-wise by Holm's step-down, :func:`holm_rejections`).
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd

from ..analysis import statistics
from ..discharge import DischargeProtocol, discharge
from ..errors import StabilityError
from ..params import Params

#: the two-sided 95 % quantile of the normal distribution
Z95 = 1.959964
#: heights closer than this (in d) are the same height: the identity criterion of the stop-rule study
HEIGHT_RESOLUTION = 1e-3


def discharge_bank(bank, widths, params: Params | None, protocol: DischargeProtocol):
    """Every pile of ``bank`` discharged at every width: (rows, CPU s, error or ''); an unstable
    discharge stops the sweep and keeps the rows done before it."""
    rows = []
    t0 = time.process_time()
    try:
        for p in bank:
            for w in widths:
                rows.append(discharge(p, float(w), params, protocol).row())
    except StabilityError as exc:
        return pd.DataFrame(rows), time.process_time() - t0, str(exc)[:200]
    return pd.DataFrame(rows), time.process_time() - t0, ""


def deviation(value: float, error: float, ref: float, ref_error: float) -> float:
    """z of two independent estimates: their difference over the combined error. 0 where neither has
    a value (no peak fitted at this size: no difference to detect) or both are exact and equal (every
    pile drained: h = 0 at this w); NaN where only one has a value or no error judges the difference."""
    err = math.hypot(error, ref_error) if np.isfinite(error) and np.isfinite(ref_error) else np.nan
    if not np.isfinite(value) and not np.isfinite(ref):
        return 0.0
    if err > 0:
        return (value - ref) / err
    if value == ref:
        return 0.0
    return np.nan


def p_values(compared: pd.DataFrame) -> np.ndarray:
    """Each comparison's two-sided p: the KS test's where there is one, else from z (an undefined
    z, e.g. a peak fitted at one step only, is a difference: p = 0)."""
    from scipy.stats import norm

    z = compared["z"].to_numpy(dtype=float)
    ks = compared["ks_p"].to_numpy(dtype=float)
    from_z = np.where(np.isfinite(z), 2.0 * norm.sf(np.abs(np.nan_to_num(z, nan=0.0))), 0.0)
    return np.where(np.isfinite(ks), ks, from_z)


def holm_rejections(p: np.ndarray, alpha: float = 0.05) -> int:
    """How many of the p-values Holm's step-down procedure rejects at family-wise level ``alpha``:
    the k-th smallest (k = 0, 1, ...) is rejected while it is at most alpha / (m - k)."""
    ordered = np.sort(np.asarray(p, dtype=float))
    m = ordered.size
    for k, value in enumerate(ordered):
        if value > alpha / (m - k):
            return k
    return m


def verdict(table: pd.DataFrame, cpu: str = "cpu_s_per_discharge", by: str = "dt_safety") -> pd.DataFrame:
    """Per step (or per ``by``: the defaults study's ``setting``): observables compared, how many
    differ at 95 % each, how many would by chance (5 % of them, and the 95 % upper bound of that
    count), how many differ at family-wise 95 % (Holm over the step's observables), whether any
    run was unstable, CPU per discharge; and ``consistent``: stable, no more single differences
    than chance gives, none family-wise.

    Why both counts: with some 40 observables per L, an exact copy of the reference flags about
    two of them at 95 % each, so "no single flag" fails a fair sample about as often as not (the
    0.24 step of the discharges, clean on two samples, flags three of 120 on a third). The
    family-wise test keeps the chance of a false flag of the whole step at 5 %; the count keeps
    many small shifts from passing unseen."""
    out = []
    for s, g in table.groupby(by, sort=by == "dt_safety"):
        compared = g[g["observable"] != "stable"]
        unstable = bool((g["unstable"] != "").any())
        counts = difference_counts(compared)
        out.append(
            {
                by: s,
                **({"dt": float(g["dt"].iloc[0])} if "dt" in g else {}),
                **counts,
                "unstable": unstable,
                "consistent": bool(not unstable and counts["consistent"]),
                cpu: float(compared.groupby("L")[cpu].first().mean()) if len(compared) else np.nan,
            }
        )
    return pd.DataFrame(out)


def difference_counts(compared: pd.DataFrame) -> dict:
    """The counts behind a verdict, for rows of observables compared with their reference (``z``,
    ``ks_p``, ``indistinguishable``): how many, how many differ at 95 % each, chance's 95 % bound
    of that count, how many differ at family-wise 95 % (Holm); ``consistent`` when some were
    compared, no more differ than chance's bound and none family-wise."""
    from scipy.stats import binom

    n = len(compared)
    differ = int((~compared["indistinguishable"].astype(bool)).sum())
    chance = int(binom.ppf(0.95, n, 0.05)) if n else 0
    familywise = holm_rejections(p_values(compared)) if n else 0
    return {
        "observables": n,
        "differ": differ,
        "differ_by_chance_95": chance,
        "differ_familywise_95": familywise,
        "consistent": bool(n > 0 and differ <= chance and familywise == 0),
    }


def paired_z(test: np.ndarray, reference: np.ndarray, value: float, ref_value: float, resolution: float = 0.0) -> float:
    """Deviation in units of the spread of the paired bootstrap differences (same piles drawn).

    A difference within ``resolution`` is no difference: discharged twice, a pile that hardly
    flows settles to heights a round-off apart, and the paired spread of such a pair is as small,
    so without a floor a 1e-6 d shift would count as many standard errors."""
    diff = test - reference
    diff = diff[np.isfinite(diff)]
    if abs(value - ref_value) <= resolution or (not np.isfinite(value) and not np.isfinite(ref_value)):
        return 0.0
    if diff.size < 20 or not np.isfinite(value - ref_value):
        return np.nan
    se = float(np.std(diff, ddof=1))
    return (value - ref_value) / se if se > 0 else np.inf


def paired_statistics(d: pd.DataFrame, length: float, picks: np.ndarray, replicates: int, seed: int, model, window):
    """One step's height table (sorted by w), its sigma_h/L replicates, the replicates of <h>/L on
    ``picks``, and the peak fit with its bootstrap centres."""
    table, sigma_reps, c = statistics.critical_width_of(d, length, replicates, seed, model, window)
    _, _, h = statistics.height_matrix(d, length)
    return table, sigma_reps, np.nanmean(h[picks], axis=1), c
