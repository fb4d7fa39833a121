"""Is the bootstrap error of w_c(L) the error it claims? Independent banks against their own errors.

Every w_c(L) carries a bootstrap interval over its piles, and every comparison of the time-step
studies divides a difference of w_c by that error. One bank per seed (``piles`` at one L, each
discharged at every width, the defaults of the study, then at the widths its refinement adds)
gives independent estimates of the same w_c(L): if each bootstrap error is right, their scatter
matches it, chi^2/dof = sum((w_c - mean)^2 / se^2) / (banks - 1) is near 1 and the standard
deviation of the w_c over the banks is near the typical se. A ratio above one says by how much
a z built on the bootstrap error overstates a difference.

The banks' errors here are the bootstrap's own (``error_scale`` 1). Every other w_c of the package is
widened by the ratio this study measures: the statistics stage by ``statistics.w_c_error_scale``, the
other verification studies (time steps, stop rules, refinement, error against piles) by
:data:`pilesim.analysis.fits.W_C_ERROR_SCALE` through :func:`pilesim.analysis.statistics.critical_width_of`.
The summary also gives chi^2/dof in the widened errors.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ..analysis import fits, statistics
from ..analysis.refinement import refine_grid
from ..deposition import DepositionProtocol, deposit
from ..discharge import DischargeProtocol
from ..params import Params
from .compare import discharge_bank


def bank_discharges(
    length: float,
    piles: int,
    seed: int,
    widths,
    params: Params | None = None,
    deposition: DepositionProtocol | None = None,
    protocol: DischargeProtocol | None = None,
    refinement: dict | None = None,
) -> pd.DataFrame:
    """One bank of ``piles`` at L from ``seed``, every pile discharged at every width: the discharge
    rows (the expensive half of the study; its w_c is read from them by :func:`critical_width_of_bank`).

    With ``refinement`` (the configuration's ``widths``: {min, max, step, refine}) the bank is then
    discharged at the widths its own coarse sigma_h adds, by the checkpoint's own rule
    (:func:`pilesim.analysis.refinement.refine_grid`): each bank is judged on the grid the study's
    w_c comes from."""
    bank = [deposit(float(length), int(seed), params, deposition, pile_id=k) for k in range(int(piles))]
    protocol = protocol or DischargeProtocol()
    d, _, error = discharge_bank(bank, widths, None, protocol)
    if not error and refinement:
        _, _, _, added = refine_grid(d, float(length), refinement)
        more, _, error = discharge_bank(bank, added, None, protocol)
        d = pd.concat([d, more], ignore_index=True)
    if error:
        raise RuntimeError(f"critical width scatter L={length:g} seed={seed}: {error}")
    return d.assign(seed=int(seed))


def critical_width_of_bank(
    discharges: pd.DataFrame,
    replicates: int = 200,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
    weights: str | None = None,
) -> dict:
    """One bank's w_c with the bootstrap error and interval the statistics stage gives it (NaN w_c
    where the fit is no w_c), from its discharges (:func:`bank_discharges`: one L, one seed)."""
    length, seed = float(discharges["L"].iloc[0]), int(discharges["seed"].iloc[0])
    # the bootstrap's own error: this study measures how much wider the truth is
    _, _, c = statistics.critical_width_of(
        discharges, length, replicates, seed, model, window, error_scale=1.0, weights=weights
    )
    ok = c.ok
    return {
        "L": length,
        "seed": seed,
        "piles": int(discharges["pile_id"].nunique()),
        "w_c": c.fit.centre if ok else np.nan,
        "se": c.se if ok else np.nan,
        "lo": c.lo if ok else np.nan,
        "hi": c.hi if ok else np.nan,
        "flag": c.flag,
    }


def scatter_in_own_errors(banks: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, float]:
    """The w_c and bootstrap errors of those ``banks`` (rows of one L) that have a w_c, and chi^2 of
    their w_c about their mean in those errors (NaN with fewer than two)."""
    good = banks[np.isfinite(banks["w_c"]) & (banks["se"] > 0)]
    wc, se = good["w_c"].to_numpy(float), good["se"].to_numpy(float)
    return wc, se, float(np.sum(((wc - wc.mean()) / se) ** 2)) if wc.size > 1 else np.nan


def scatter_summary(banks: pd.DataFrame, error_scale: float | dict = 1.0) -> pd.DataFrame:
    """Per L: banks, banks with a w_c, the mean and standard deviation of their w_c, the median and
    rms of their bootstrap errors, chi^2/dof of the scatter in those errors with its p-value, the
    standard deviation over the median error (what ``statistics.w_c_error_scale`` should be), and
    chi^2/dof with its p once every error is widened by ``error_scale`` (a number, or one per L:
    :func:`pilesim.analysis.fits.error_scale_at`; near 1 if that scale is right)."""
    from scipy.stats import chi2

    out = []
    for length, g in banks.groupby("L"):
        wc, se, stat = scatter_in_own_errors(g)
        n = wc.size
        sd = float(np.std(wc, ddof=1)) if n > 1 else np.nan
        scale = fits.error_scale_at(error_scale, length)
        widened = stat / scale**2
        out.append(
            {
                "L": float(length),
                "banks": len(g),
                "banks_with_w_c": n,
                "mean_w_c": float(wc.mean()) if n else np.nan,
                "sd_w_c": sd,
                "median_se": float(np.median(se)) if n else np.nan,
                "rms_se": float(math.sqrt(np.mean(se**2))) if n else np.nan,
                "chi2_per_dof": stat / (n - 1) if n > 1 else np.nan,
                "p": float(chi2.sf(stat, n - 1)) if n > 1 else np.nan,
                "sd_over_median_se": sd / float(np.median(se)) if n > 1 else np.nan,
                "error_scale": scale,
                "chi2_per_dof_widened": widened / (n - 1) if n > 1 else np.nan,
                "p_widened": float(chi2.sf(widened, n - 1)) if n > 1 else np.nan,
            }
        )
    return pd.DataFrame(out)
