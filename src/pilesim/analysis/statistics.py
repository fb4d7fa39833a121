"""Avalanche-size distributions and the centre-height statistics, with
bootstrap confidence intervals.

Bootstrap replicates resample *piles*: the discharges of one pile at all
widths share its random history, so a replicate draws pile ids with
replacement and uses each drawn pile's row at every width.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

BOOTSTRAP_REPLICATES = 1000
CONFIDENCE = 0.95


def complementary_cdf(sizes) -> pd.DataFrame:
    """F(s) = P(S >= s) at each observed size s (semi-log plots of Fig. 2)."""
    s = np.sort(np.asarray(sizes, dtype=np.int64))
    if s.size == 0:
        return pd.DataFrame({"s": np.zeros(0, dtype=np.int64), "F": np.zeros(0)})
    values, first = np.unique(s, return_index=True)
    return pd.DataFrame({"s": values, "F": 1.0 - first / s.size})


def cdf_table(discharges: pd.DataFrame) -> pd.DataFrame:
    parts = []
    for (length, w), g in discharges.groupby(["L", "w"], sort=True):
        c = complementary_cdf(g["avalanche_size"])
        c.insert(0, "w", w)
        c.insert(0, "L", length)
        c["realisations"] = len(g)
        parts.append(c)
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(columns=["L", "w", "s", "F", "realisations"])


def sd_standard_error(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """The delta-method standard error of the sample standard deviation along ``axis`` (NaN ignored):
    Var(s^2) = (m4 - m2^2 (n - 3) / (n - 1)) / n from the sample's central moments, and se(s) =
    sqrt(Var(s^2)) / (2 s); 0 where s = 0 (every pile the same), NaN with fewer than two values.

    A function of the sample alone, unlike a bootstrap error: the same piles give the same error
    whatever the replicate count, and a bootstrap replicate gets its own (its kurtosis, its s)."""
    values = np.asarray(values, float)
    n = np.sum(~np.isnan(values), axis=axis)
    with np.errstate(invalid="ignore", divide="ignore"):
        dev = values - np.nanmean(values, axis=axis, keepdims=True)
        m2 = np.nanmean(dev**2, axis=axis)
        m4 = np.nanmean(dev**4, axis=axis)
        var_s2 = np.maximum((m4 - m2**2 * (n - 3) / (n - 1)) / n, 0.0)
        s = np.sqrt(m2 * n / (n - 1))
        se = np.where(s > 0, np.sqrt(var_s2) / (2.0 * s), 0.0)
    return np.where(n >= 2, se, np.nan)


def bootstrap_pile_ids(pile_ids: np.ndarray, replicates: int, seed: int) -> np.ndarray:
    """(replicates, n) resampled pile ids, from a fixed stream."""
    rng = np.random.default_rng(seed)
    return rng.choice(pile_ids, size=(replicates, pile_ids.size), replace=True)


def length_picks(piles: int, replicates: int, seed: int, length: float) -> np.ndarray:
    """(replicates, piles) resampled row indices of the piles at one L, from the stream of (seed, L)
    that every bootstrap of this package uses for that L."""
    return bootstrap_pile_ids(np.arange(piles), replicates, seed + int(round(float(length) * 1000)))


def height_matrix(
    discharges: pd.DataFrame, length: float, column: str = "centre_height_over_L"
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(widths, pile ids, matrix [pile, width] of ``column``, h/L by default) for one L; NaN where a
    (pile, w) is missing."""
    d = discharges[discharges["L"] == length]
    table = d.pivot_table(index="pile_id", columns="w", values=column, aggfunc="first")
    return table.columns.to_numpy(float), table.index.to_numpy(), table.to_numpy(float)


def replicate_table(table: pd.DataFrame, sigma_reps: dict[float, np.ndarray]) -> pd.DataFrame:
    """The bootstrap replicates of sigma_h/L as a long table (L, replicate, w, sigma_h_over_L)."""
    rows = [
        pd.DataFrame(
            {
                "L": length,
                "replicate": np.repeat(np.arange(r.shape[0]), r.shape[1]),
                "w": np.tile(table[table["L"] == length]["w"].to_numpy(), r.shape[0]),
                "sigma_h_over_L": r.ravel(),
            }
        )
        for length, r in sigma_reps.items()
    ]
    return pd.concat(rows, ignore_index=True)


def height_statistics(
    discharges: pd.DataFrame, replicates: int = BOOTSTRAP_REPLICATES, confidence: float = CONFIDENCE, seed: int = 0
) -> tuple[pd.DataFrame, dict[float, np.ndarray]]:
    """<h>/L and sigma_h/L per (L, w) with bootstrap intervals.

    Returns the table and, per L, the bootstrap replicates of sigma_h/L as an array [replicate,
    width] (the peak fits reuse them). ``sigma_se`` is the bootstrap's error of sigma_h/L,
    ``sigma_delta_se`` the delta method's from the piles' own moments (:func:`sd_standard_error`).
    """
    rows = []
    sigma_reps: dict[float, np.ndarray] = {}
    alpha = 0.5 * (1.0 - confidence)
    for length in sorted(discharges["L"].unique()):
        widths, piles, h = height_matrix(discharges, length)
        mean = np.nanmean(h, axis=0)
        sigma = np.nanstd(h, axis=0, ddof=1) if h.shape[0] > 1 else np.zeros(h.shape[1])
        picks = length_picks(h.shape[0], replicates, seed, length)
        hb = h[picks]  # [replicate, pile, width]
        mean_b = np.nanmean(hb, axis=1)
        sigma_b = np.nanstd(hb, axis=1, ddof=1) if h.shape[0] > 1 else np.zeros((replicates, h.shape[1]))
        sigma_reps[float(length)] = sigma_b
        delta_se = sd_standard_error(h, axis=0)
        for k, w in enumerate(widths):
            rows.append(
                {
                    "L": float(length),
                    "w": float(w),
                    "realisations": int(np.sum(~np.isnan(h[:, k]))),
                    "mean_h_over_L": mean[k],
                    "mean_lo": np.quantile(mean_b[:, k], alpha),
                    "mean_hi": np.quantile(mean_b[:, k], 1 - alpha),
                    "sigma_h_over_L": sigma[k],
                    "sigma_lo": np.quantile(sigma_b[:, k], alpha),
                    "sigma_hi": np.quantile(sigma_b[:, k], 1 - alpha),
                    "sigma_se": float(np.std(sigma_b[:, k], ddof=1)) if replicates > 1 else 0.0,
                    "sigma_delta_se": float(delta_se[k]),
                }
            )
    return pd.DataFrame(rows), sigma_reps


def critical_width_of(
    discharges: pd.DataFrame,
    length: float,
    replicates: int,
    seed: int,
    model: str,
    window,
    error_scale: float | dict | None = None,
    weights: str | None = None,
    confidence: float = 0.95,
):
    """w_c of one L's discharges as a bank's studies read it: the height table of that L sorted by w
    (:func:`height_statistics` at ``confidence``), its sigma_h/L replicates, and the peak fit of sigma_h/L
    with its bootstrap interval (:func:`pilesim.analysis.fits.critical_width`), weighted by
    ``weights`` (None: :data:`pilesim.analysis.fits.PEAK_WEIGHTS`) and widened by ``error_scale``
    (a number, or one per L read by :func:`pilesim.analysis.fits.error_scale_at`; None:
    :data:`pilesim.analysis.fits.W_C_ERROR_SCALE`, as every w_c of the package; 1: the pile
    bootstrap's own, which the scatter study measures)."""
    from . import fits

    error_scale = fits.error_scale_at(fits.W_C_ERROR_SCALE if error_scale is None else error_scale, length)
    table, reps = height_statistics(discharges, replicates, confidence, seed)
    table = table.sort_values("w")  # as the replicates' columns (the widths of height_matrix)
    sigma_reps = reps[float(length)]
    err = fit_weights(table, weights)
    c = fits.critical_width(
        table["w"], table["sigma_h_over_L"], err, sigma_reps, model, window, confidence, error_scale=error_scale
    )
    return table, sigma_reps, c


def critical_width_at_infinity(
    peaks: pd.DataFrame, replicates: pd.DataFrame, confidence: float = CONFIDENCE, lengths=None
) -> dict:
    """w_c(inf) from a study's peak table (one row per L, ``ok`` where w_c(L) was located) and its
    bootstrap replicates (``L``, ``replicate``, ``w_c``): the line in 1/L through the located w_c(L),
    with the percentile interval of the replicates' refits.  ``lengths`` restricts the fit to those
    L (None: every located one), so that studies run at different sizes can be compared on the
    sizes they share.  ``ok`` is False with fewer than two located sizes."""
    from . import fits

    ok = peaks[peaks["ok"]]
    if lengths is not None:
        ok = ok[ok["L"].isin([float(length) for length in lengths])]
    result = {"ok": False, "lengths_used": ok["L"].tolist(), "confidence": confidence}
    if len(ok) < 2:
        return result
    by_length = {float(L): replicates[replicates["L"] == L].sort_values("replicate")["w_c"].to_numpy() for L in ok["L"]}
    fit, lo, hi = fits.extrapolate_critical_width(ok["L"], ok["w_c"], ok["w_c_se"], by_length, confidence)
    result.update(
        {
            "ok": True,
            "w_c_inf": fit.intercept,
            "w_c_inf_lo": lo,
            "w_c_inf_hi": hi,
            "w_c_inf_se": fit.intercept_err,
            "slope": fit.slope,
            "slope_se": fit.slope_err,
            "chi2_per_dof": fit.chi2_per_dof,
            "dof": fit.dof,
        }
    )
    return result


def fit_weights(table: pd.DataFrame, weights: str | None = None) -> np.ndarray:
    """The errors of sigma_h/L that the peak fits of one L weight by (``table``: that L's rows of
    :func:`height_statistics`): ``"bootstrap"``, the bootstrap's (``sigma_se``); ``"delta"``, the
    delta method's (``sigma_delta_se``). None: :data:`pilesim.analysis.fits.PEAK_WEIGHTS`."""
    from . import fits

    weights = fits.PEAK_WEIGHTS if weights is None else weights
    if weights == "bootstrap":
        return table["sigma_se"].to_numpy(float)
    if weights == "delta":
        if "sigma_delta_se" not in table:
            raise ValueError(
                "the heights table has no sigma_delta_se column (written by an older pilesim): rerun it "
                "(snakemake --forcerun statistics_heights) or set statistics.peak_weights: bootstrap"
            )
        return table["sigma_delta_se"].to_numpy(float)
    raise ValueError(f"unknown peak weights {weights!r}; choose 'bootstrap' or 'delta'")
