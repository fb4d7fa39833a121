"""Peak fits of sigma_h(w) -> w_c(L), and the finite-size extrapolation w_c(1/L -> 0)."""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np


def gaussian(w, amplitude, centre, width, base):
    return base + amplitude * np.exp(-0.5 * ((w - centre) / width) ** 2)


def lorentzian(w, amplitude, centre, width, base):
    return base + amplitude / (1.0 + ((w - centre) / width) ** 2)


def gaussian_jacobian(w, amplitude, centre, width, base):
    """d gaussian / d(amplitude, centre, width, base), one row per w."""
    z = (w - centre) / width
    e = np.exp(-0.5 * z**2)
    a = amplitude * e * z / width
    return np.stack([e, a, a * z, np.ones_like(e)], axis=1)


def lorentzian_jacobian(w, amplitude, centre, width, base):
    """d lorentzian / d(amplitude, centre, width, base), one row per w."""
    z = (w - centre) / width
    q = 1.0 / (1.0 + z**2)
    a = 2.0 * amplitude * q * q * z / width
    return np.stack([q, a, a * z, np.ones_like(q)], axis=1)


PEAKS = {"gaussian": gaussian, "lorentzian": lorentzian}
#: each model's derivatives, for the fit: finite differences cost four more evaluations per step,
#: and the slow fits of a small bank (a flat valley, thousands of steps) most of their time
PEAK_JACOBIANS = {"gaussian": gaussian_jacobian, "lorentzian": lorentzian_jacobian}
PEAK_MODEL = "gaussian"
PEAK_WINDOW = 1.5  # fit sigma_h(w) within this distance (in d) of its largest point
#: How much wider than its pile bootstrap the error of a w_c(L) is, per L, measured: independent banks of
#: the default study's sizes scatter that much more than their own bootstrap errors say (the verification
#: study critical_width_scatter, 16 banks each of 48, 32 and 24 piles at L = 25, 50 and 75, delta
#: weights: chi^2/dof of their w_c in their own errors 1.94, 1.65 and 4.55; README, "The error of w_c").
#: L = 25 and 50 pooled give 1.80 = 1.34^2, kept at 1.4; L = 75 2.13. Every w_c(L) interval of the
#: package is widened by the scale of the nearest L listed (:func:`error_scale_at`), about its estimate:
#: L = 100 and 125, not measured, take L = 75's
W_C_ERROR_SCALE = {25.0: 1.4, 50.0: 1.4, 75.0: 2.1}


def error_scale_at(scale, length: float) -> float:
    """The widening of w_c(L)'s error at ``length``: ``scale`` itself if it is a number, else the value of
    the nearest L among its keys (of two as near, the larger L's)."""
    if not isinstance(scale, dict):
        return float(scale)
    if not scale:
        raise ValueError("an error scale per L needs at least one L")
    by_length = {float(k): float(v) for k, v in scale.items()}
    return by_length[min(by_length, key=lambda k: (abs(k - float(length)), -k))]


#: What a peak fit weights sigma_h(w) by, the fit of the piles and every bootstrap replicate's alike
#: (:func:`pilesim.analysis.statistics.fit_weights`): "bootstrap", the pile bootstrap's error of
#: sigma_h (so the fitted w_c moves with the replicate count and stream); "delta", the delta-method
#: error of sigma_h from the piles' own moments, which does not
PEAK_WEIGHTS = "delta"


@dataclass
class PeakFit:
    model: str
    amplitude: float
    centre: float
    width: float
    base: float
    chi2_per_dof: float
    ok: bool
    w_lo: float = np.nan  # the range of the fitted points: where the curve may be drawn
    w_hi: float = np.nan

    def curve(self, w):
        return PEAKS[self.model](np.asarray(w, float), self.amplitude, self.centre, self.width, self.base)

    def curve_grid(self, points: int = 300) -> tuple[np.ndarray, np.ndarray]:
        """(w, fitted sigma) over the fitted range."""
        grid = np.linspace(self.w_lo, self.w_hi, points)
        return grid, self.curve(grid)


def fit_peak(w, sigma, sigma_err=None, model: str = PEAK_MODEL, window: float | None = PEAK_WINDOW) -> PeakFit:
    """Weighted least-squares fit of a peak (plus a constant) to sigma(w).

    Only the points within ``window`` of the largest one are fitted (None: all):
    on the clogging side sigma_h keeps the pile-to-pile scatter of the heap
    height, on the draining side it is exactly zero, and one constant cannot
    serve both.  Errors are floored at the median positive error, because a
    width where every pile drained has a bootstrap error of exactly zero,
    which would otherwise pin the fit.  The centre is kept inside the sampled
    range; ``ok`` is False when the fit fails or its centre sits on an end of
    the fitted range (no peak inside).
    """
    # SciPy here, not at the top: the configuration imports this module's names, and SciPy was a
    # third of the start-up of every deposition and discharge job, which never fit
    from scipy.optimize import curve_fit

    if model not in PEAKS:
        raise ValueError(f"unknown peak model {model!r}; choose one of {sorted(PEAKS)}")
    w = np.asarray(w, float)
    sigma = np.asarray(sigma, float)
    good = np.isfinite(sigma)
    err = None
    if sigma_err is not None:
        err = np.asarray(sigma_err, float)
        positive = err[good & (err > 0)]
        floor = float(np.median(positive)) if positive.size else 1e-12
        err = np.maximum(err, floor)[good]
    w, sigma = w[good], sigma[good]
    if window is not None and sigma.size and np.any(sigma > 0):
        near = np.abs(w - w[int(np.argmax(sigma))]) <= window + 1e-9
        w, sigma = w[near], sigma[near]
        err = err[near] if err is not None else None
    if w.size < 4 or not np.any(sigma > 0):
        return PeakFit(model, np.nan, np.nan, np.nan, np.nan, np.nan, False)
    k = int(np.argmax(sigma))
    span = float(w.max() - w.min())
    step = float(np.min(np.diff(np.unique(w)))) if w.size > 1 else 1.0
    # base >= 0 as well as amplitude >= 0: a fluctuation is never negative, nor is its fitted curve
    p0 = [sigma[k] - np.min(sigma), w[k], max(span / 8, step), max(float(np.min(sigma)), 0.0)]
    lower = [0.0, w.min(), 0.25 * step, 0.0]
    upper = [np.inf, w.max(), span, np.inf]
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            popt, _ = curve_fit(
                PEAKS[model],
                w,
                sigma,
                p0=p0,
                sigma=err,
                absolute_sigma=err is not None,
                bounds=(lower, upper),
                jac=PEAK_JACOBIANS[model],
                maxfev=20000,
            )
    except (RuntimeError, ValueError):
        return PeakFit(model, np.nan, np.nan, np.nan, np.nan, np.nan, False)
    resid = (sigma - PEAKS[model](w, *popt)) / (err if err is not None else 1.0)
    dof = max(w.size - 4, 1)
    inside = w.min() + 0.5 * step <= popt[1] <= w.max() - 0.5 * step
    return PeakFit(
        model, *map(float, popt), float(np.sum(resid**2) / dof), bool(inside), float(w.min()), float(w.max())
    )


def distinct_rows(rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(the distinct rows of ``rows`` in order of first appearance, each row's index among them).

    Rows are the same when their bytes are: a fit of the same bytes gives the same bytes, so fitting
    each distinct row once and scattering the results back changes no result, bit for bit.
    """
    rows = np.ascontiguousarray(rows, dtype=float)
    first: dict[bytes, int] = {}
    index = np.array([first.setdefault(row.tobytes(), len(first)) for row in rows], dtype=np.int64)
    # the distinct rows are numbered in order of first appearance, so each one's first index is sorted
    _, first_appearance = np.unique(index, return_index=True)
    return rows[first_appearance], index


def _fitted_centres(w, sigma_replicates: np.ndarray, sigma_err, model: str, window: float | None) -> np.ndarray:
    out = np.full(sigma_replicates.shape[0], np.nan)
    for b, row in enumerate(sigma_replicates):
        f = fit_peak(w, row, sigma_err, model, window)
        if f.ok:
            out[b] = f.centre
    return out


def bootstrap_centres(
    w, sigma_replicates: np.ndarray, sigma_err, model: str = PEAK_MODEL, window: float | None = PEAK_WINDOW
) -> np.ndarray:
    """w_c of each bootstrap replicate of sigma(w) (NaN where that fit failed).

    Each distinct replicate is fitted once: a small bank has few distinct resamples (4 piles give at
    most 35), and their fits in a flat valley take thousands of steps each.
    """
    unique, index = distinct_rows(sigma_replicates)
    return _fitted_centres(w, unique, sigma_err, model, window)[index]


def bootstrap_centres_in_parallel(
    tasks: dict, model: str = PEAK_MODEL, window: float | None = PEAK_WINDOW, workers: int = 1
) -> dict:
    """:func:`bootstrap_centres` of every ``key: (w, sigma_replicates, sigma_err)``, over ``workers`` processes.

    Each replicate's fit depends on that replicate alone, so the centres are the same, bit for
    bit, whatever the number of workers; the distinct replicates of every key are split into chunks
    that are all queued at once, so a large L does not leave the other workers idle.
    """
    if workers <= 1:
        return {key: bootstrap_centres(w, reps, err, model, window) for key, (w, reps, err) in tasks.items()}
    from concurrent.futures import ProcessPoolExecutor

    distinct = {key: distinct_rows(reps) for key, (_, reps, _) in tasks.items()}
    with ProcessPoolExecutor(max_workers=workers) as pool:
        futures = {
            key: [
                pool.submit(_fitted_centres, w, chunk, err, model, window)
                for chunk in np.array_split(distinct[key][0], max(1, min(4 * workers, distinct[key][0].shape[0])))
            ]
            for key, (w, _, err) in tasks.items()
        }
        return {key: np.concatenate([f.result() for f in parts])[distinct[key][1]] for key, parts in futures.items()}


@dataclass
class CriticalWidth:
    """w_c(L): the centre of the peak fitted to sigma_h(w), and the same fit on
    every pile-resampled bootstrap replicate of sigma_h(w)."""

    fit: PeakFit
    centres: np.ndarray  # one per replicate, NaN where that fit failed, widened by error_scale
    lo: float  # percentile interval (NaN with fewer than 20 successful replicates)
    hi: float
    se: float  # standard deviation of the successful replicates (NaN with fewer than 2)
    flag: str = ""  # why this fit is not a w_c (empty: it is one)
    #: the replicates' spread about the fitted centre is this many times the bootstrap's own
    error_scale: float = 1.0

    @property
    def bootstrap_se(self) -> float:
        """The pile bootstrap's own standard error, before ``error_scale``."""
        return self.se / self.error_scale

    @property
    def ok(self) -> bool:
        return bool(self.fit.ok and np.isfinite(self.lo) and not self.flag)

    @property
    def ok_fraction(self) -> float:
        return float(np.isfinite(self.centres).sum() / max(self.centres.size, 1))


def critical_width(
    w,
    sigma,
    sigma_err,
    sigma_replicates: np.ndarray,
    model: str = PEAK_MODEL,
    window: float | None = PEAK_WINDOW,
    confidence: float = 0.95,
    centres: np.ndarray | None = None,
    error_scale: float = 1.0,
) -> CriticalWidth:
    """The peak fit of sigma(w) with its bootstrap interval (``sigma_replicates``: [replicate, width]).

    ``centres``: the replicates' fitted centres, if already computed (:func:`bootstrap_centres`).
    ``error_scale``: each replicate's centre is moved that many times as far from the fitted one
    (1: the pile bootstrap as it is; :data:`W_C_ERROR_SCALE`: as wide as independent banks scatter),
    so that the interval, the standard error and every use of the replicates widen alike.
    """
    if not (math.isfinite(error_scale) and error_scale >= 1.0):
        raise ValueError(f"error_scale must be a finite number >= 1, got {error_scale!r}")
    w = np.asarray(w, float)
    f = fit_peak(w, sigma, sigma_err, model, window)
    if centres is None:
        centres = bootstrap_centres(w, sigma_replicates, sigma_err, model, window)
    applied = float(error_scale) if np.isfinite(f.centre) else 1.0
    if applied != 1.0:
        centres = f.centre + applied * (centres - f.centre)
    good = centres[np.isfinite(centres)]
    alpha = 0.5 * (1 - confidence)
    lo, hi = np.quantile(good, [alpha, 1 - alpha]) if good.size >= 20 else (np.nan, np.nan)
    se = float(np.std(good, ddof=1)) if good.size > 1 else np.nan
    flag = peak_flag(w, sigma, f, float(lo), float(hi), sigma_err)
    return CriticalWidth(f, centres, float(lo), float(hi), se, flag, applied)


#: the start of every flag of a fit the data cannot carry (docs/model.md, "Statistics and figures")
NOT_RESOLVED = "peak not resolved"


def peak_flag(w, sigma, fit: PeakFit, lo: float, hi: float, sigma_err=None) -> str:
    """Why a peak fit is not a w_c, or "" when it is one.

    A fitted centre more than one grid step (plus half its own bootstrap interval, the wander of a
    noisy maximum) from the sampled maximum of sigma(w) sits where sigma has no peak (e.g. on the
    flat clogging side, when the window reaches past a noisy maximum); a bootstrap interval wider
    than the fitted window means the data do not locate the peak.  And a fit the data cannot carry
    (:data:`NOT_RESOLVED`): its full width at half maximum below the grid spacing at its centre, higher than the largest
    measured sigma by more than two of its errors, or centred outside its own interval.
    """
    if not fit.ok:
        return "no peak inside the fitted range"
    if not np.isfinite(lo):
        return "fewer than 20 bootstrap replicates gave a peak"
    w = np.asarray(w, float)
    sigma = np.asarray(sigma, float)
    good = np.isfinite(sigma)
    w, sigma = w[good], sigma[good]
    # the coarsest spacing of the fitted points: on a refined grid the fit still leans on coarse
    # points at the ends of its window, and a noisy maximum on the fine points may sit a fine step away
    inside = np.unique(w[(w >= fit.w_lo - 1e-9) & (w <= fit.w_hi + 1e-9)])
    step = float(np.max(np.diff(inside))) if inside.size > 1 else 1.0
    top = float(w[int(np.argmax(sigma))])
    # the sampled maximum is itself a noisy estimate of the peak: on a fine grid it wanders by more
    # than a step, by about the half-width of the centre's own interval
    allowed = step + 0.5 * (hi - lo)
    if abs(fit.centre - top) > allowed + 1e-9:
        return (
            f"centre {fit.centre:.2f} is more than one step ({step:g}) and half its interval from the "
            f"sampled maximum at w = {top:g}"
        )
    if hi - lo > fit.w_hi - fit.w_lo + 1e-9:
        return f"interval [{lo:.2f}, {hi:.2f}] is wider than the fitted window [{fit.w_lo:g}, {fit.w_hi:g}]"
    return resolution_flag(w, sigma, fit, lo, hi, sigma_err, good)


def resolution_flag(w, sigma, fit: PeakFit, lo: float, hi: float, sigma_err=None, good=None) -> str:
    """:data:`NOT_RESOLVED` and why, or "": the three checks of :func:`peak_flag` on the points used."""
    grid = np.unique(w)
    near = np.abs(grid - fit.centre)
    order = np.argsort(near)
    spacing = float(abs(grid[order[1]] - grid[order[0]])) if grid.size > 1 else 1.0
    # the full width at half maximum: a peak narrower than one step lives between two widths
    fwhm = abs(fit.width) * (2.0 * math.sqrt(2.0 * math.log(2.0)) if fit.model == "gaussian" else 2.0)
    if fwhm < spacing - 1e-9:
        return f"{NOT_RESOLVED}: its full width at half maximum {fwhm:.3f} is below the grid spacing {spacing:g}"
    height = float(fit.curve(np.array([fit.centre]))[0])
    top = int(np.argmax(sigma))
    err = 0.0
    if sigma_err is not None:
        e = np.asarray(sigma_err, float)
        e = e[good] if good is not None and e.shape == good.shape else e
        err = float(e[top]) if e.shape == sigma.shape and np.isfinite(e[top]) else 0.0
    if height > sigma[top] + 2.0 * err + 1e-12:
        return (
            f"{NOT_RESOLVED}: its height {height:.3f} is above the largest measured sigma {sigma[top]:.3f} "
            f"by more than two errors ({err:.3f})"
        )
    if not lo - 1e-9 <= fit.centre <= hi + 1e-9:
        return f"{NOT_RESOLVED}: centre {fit.centre:.3f} outside its own interval [{lo:.3f}, {hi:.3f}]"
    return ""


@dataclass
class LinearFit:
    intercept: float
    slope: float
    intercept_err: float
    slope_err: float
    chi2_per_dof: float
    dof: int


def weighted_line(x, y, y_err) -> LinearFit:
    """y = intercept + slope x, weights 1/y_err^2; errors from the covariance
    (scaled by chi2/dof when dof > 0, so that scatter beyond the error bars widens them)."""
    x, y, e = (np.asarray(a, float) for a in (x, y, y_err))
    wgt = 1.0 / np.maximum(e, 1e-12) ** 2
    a = np.column_stack([np.ones_like(x), x])
    cov = np.linalg.inv(a.T @ (a * wgt[:, None]))
    coef = cov @ (a.T @ (wgt * y))
    resid = y - a @ coef
    dof = x.size - 2
    chi2 = float(np.sum(wgt * resid**2) / dof) if dof > 0 else float("nan")
    scale = max(chi2, 1.0) if dof > 0 else 1.0
    return LinearFit(
        float(coef[0]), float(coef[1]), float(np.sqrt(cov[0, 0] * scale)), float(np.sqrt(cov[1, 1] * scale)), chi2, dof
    )


def extrapolate_critical_width(lengths, wc, wc_err, wc_replicates: dict | None = None, confidence: float = 0.95):
    """w_c(inf) from w_c(L) = w_c(inf) + a / L.  With bootstrap replicates of
    each w_c(L), the interval is the percentile interval of the refitted
    intercepts; else the covariance interval (+-1.96 sigma at 95 %)."""
    lengths = np.asarray(lengths, float)
    fit = weighted_line(1.0 / lengths, wc, wc_err)
    alpha = 0.5 * (1 - confidence)
    lo = hi = np.nan
    if wc_replicates:
        reps = np.column_stack([wc_replicates[float(length)] for length in lengths])
        keep = np.all(np.isfinite(reps), axis=1)
        inter = [weighted_line(1.0 / lengths, r, wc_err).intercept for r in reps[keep]]
        if len(inter) >= 20:
            lo, hi = np.quantile(inter, [alpha, 1 - alpha])
    if not np.isfinite(lo):
        from scipy.stats import norm

        z = norm.ppf(1 - alpha)
        lo, hi = fit.intercept - z * fit.intercept_err, fit.intercept + z * fit.intercept_err
    return fit, float(lo), float(hi)
