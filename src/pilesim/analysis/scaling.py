"""All sizes at once (docs/model.md, "The collapse probability", "All sizes at once"): one binomial
likelihood of every discharge, P_c(w, L) = F((w - w_c(L)) / delta(L)) with delta(L) = b (L/L0)^-theta,
and four forms of w_c(L):

- ``inverse_L``: w_inf - A L0/L, the paper's (a = A L0 in its units d^2);
- ``power_L``: w_inf - A (L0/L)^y, y = 1/nu free;
- ``log_L``: a + c ln(L/L0), no finite limit;
- ``power_growth``: a (L/L0)^kappa, no finite limit.

L0 = 75 (the middle size) keeps the parameters nearly uncorrelated.  Intervals resample piles
within each size (the studentised pile bootstrap of :mod:`.collapse`, on the streams of
:func:`pilesim.analysis.statistics.length_picks`) and profile the likelihood with its ratio scaled by
the parameter's model-based over pile-robust variance (a pile's discharges are not independent, so
the plain ratio would be too narrow).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from . import binomial
from .collapse import COLLAPSE_HEIGHT, crossing, multiplicities, outcomes, studentised_interval, weighted_counts
from .statistics import length_picks

L0 = 75.0
#: the sizes the predictions are made for (docs/beyond.md)
PREDICTION_LENGTHS = (175.0, 250.0, 500.0)
#: name -> (parameters of w_c, whether the form has a finite limit)
FORMS: dict[str, tuple[tuple[str, ...], bool]] = {
    "inverse_L": (("w_inf", "A"), True),
    "power_L": (("w_inf", "A", "y"), True),
    "log_L": (("a", "c"), False),
    "power_growth": (("a", "kappa"), False),
}
#: the transition width's parameters, after the form's
WIDTH_PARAMETERS = ("ln_b", "theta")


def critical_width(form: str, phi: np.ndarray, length) -> np.ndarray:
    """w_c(L) of ``form`` for parameter rows phi (B, p) at lengths (C,): (B, C)."""
    x = np.asarray(length, float)[None, :] / L0
    if form == "inverse_L":
        return phi[:, :1] - phi[:, 1:2] / x
    if form == "power_L":
        return phi[:, :1] - phi[:, 1:2] * x ** -phi[:, 2:3]
    if form == "log_L":
        return phi[:, :1] + phi[:, 1:2] * np.log(x)
    if form == "power_growth":
        return phi[:, :1] * x ** phi[:, 1:2]
    raise ValueError(f"unknown form {form!r}; one of {sorted(FORMS)}")


def transition_width(theta: np.ndarray, length) -> np.ndarray:
    """delta(L) = b (L/L0)^-theta from the last two parameters: (B, C)."""
    x = np.asarray(length, float)[None, :] / L0
    return np.exp(theta[:, -2:-1]) * x ** -theta[:, -1:]


@dataclass
class Cells:
    """Every (L, w) run: its L and w (C,), pile outcomes y (G, C) (NaN where pile g has no discharge:
    every other size's cells), each pile's L (G,), and the sizes used."""

    L: np.ndarray
    w: np.ndarray
    y: np.ndarray
    pile_L: np.ndarray
    lengths: tuple[float, ...]


def cells(discharges: pd.DataFrame, lengths, threshold: float = COLLAPSE_HEIGHT) -> Cells:
    blocks = [(float(length), *outcomes(discharges, length, threshold)) for length in lengths]
    total_c = sum(b[1].size for b in blocks)
    total_g = sum(b[3].shape[0] for b in blocks)
    y = np.full((total_g, total_c), np.nan)
    cell_l, cell_w, pile_l = [], [], []
    g0 = c0 = 0
    for length, w, _, yy in blocks:
        y[g0 : g0 + yy.shape[0], c0 : c0 + w.size] = yy
        cell_l += [length] * w.size
        cell_w += list(w)
        pile_l += [length] * yy.shape[0]
        g0, c0 = g0 + yy.shape[0], c0 + w.size
    return Cells(np.array(cell_l), np.array(cell_w), y, np.array(pile_l), tuple(float(x) for x in lengths))


def predictor(form: str, c: Cells):
    q = len(FORMS[form][0])

    def eta(theta):
        return (c.w[None, :] - critical_width(form, theta[:, :q], c.L)) / transition_width(theta, c.L)

    return eta


def bounds(form: str) -> tuple[np.ndarray, np.ndarray]:
    lo = {"w_inf": 0.0, "A": -50.0, "y": 0.05, "a": -50.0, "c": -50.0, "kappa": -3.0, "ln_b": -7.0, "theta": -3.0}
    hi = {"w_inf": 50.0, "A": 50.0, "y": 6.0, "a": 50.0, "c": 50.0, "kappa": 3.0, "ln_b": 3.0, "theta": 3.0}
    names = FORMS[form][0] + WIDTH_PARAMETERS
    return np.array([lo[n] for n in names]), np.array([hi[n] for n in names])


def starts(form: str, sizes: pd.DataFrame) -> np.ndarray:
    """A few starting points from the per-size w_half and delta (rows of :func:`.collapse.size_estimate`)."""
    x = sizes["L"].to_numpy(float) / L0
    wh, dl = sizes["w_half"].to_numpy(float), sizes["delta"].to_numpy(float)
    mid = float(np.interp(1.0, x, wh)) if x.size > 1 else float(wh[0])
    slope = -np.polyfit(np.log(x), np.log(dl), 1)[0] if x.size > 1 else 0.0
    width = [math.log(float(np.exp(np.mean(np.log(dl))))), float(np.clip(slope, -2.0, 2.0))]
    rows = []
    for gap in (0.25, 1.0, 3.0):
        if form == "inverse_L":
            rows.append([mid + gap, gap])
        elif form == "power_L":
            rows += [[mid + gap, gap, yy] for yy in (0.5, 1.0, 2.0)]
        elif form == "log_L":
            rows.append([mid, gap])
        else:
            rows.append([mid, gap / max(mid, 1.0)])
    return np.array([r + width for r in rows])


@dataclass
class JointFit:
    form: str
    theta: np.ndarray  # (1, p)
    nll: float
    converged: bool
    robust_cov: np.ndarray  # (p, p)
    model_cov: np.ndarray  # (p, p)

    @property
    def names(self) -> tuple[str, ...]:
        return FORMS[self.form][0] + WIDTH_PARAMETERS


def fit(form: str, c: Cells, sizes: pd.DataFrame, link: str) -> JointFit:
    k, n = weighted_counts(c.y)
    lo, hi = bounds(form)
    eta = predictor(form, c)
    best = binomial.best_of_starts(link, eta, starts(form, sizes), k[0], n[0], lo, hi)
    robust = binomial.cluster_covariance(link, eta, best.theta, c.y)[0]
    model = np.linalg.pinv(best.information[0])
    return JointFit(form, best.theta, float(best.nll[0]), bool(best.converged[0]), robust, model)


def derived_se(quantity, theta: np.ndarray, cov: np.ndarray) -> np.ndarray:
    """Delta-method standard errors of quantity(theta) (B, m) for covariances cov (B, p, p): (B, m)."""
    jac = binomial.jacobian(quantity, theta)  # (B, m, p)
    return np.sqrt(np.maximum(np.einsum("bmp,bpq,bmq->bm", jac, cov, jac), 0.0))


def critical_width_slope(form: str, phi: np.ndarray, length) -> np.ndarray:
    """d w_c / dL of a form at each of ``length`` (B, len(length)), by central difference (relative
    step 1e-5: far below any curvature of the forms, far above rounding)."""
    x = np.asarray(length, float)
    h = 1e-5 * x
    return (critical_width(form, phi, x + h) - critical_width(form, phi, x - h)) / (2.0 * h)


def quantities(form: str, slopes_at=()):
    """The reported quantities of a form as a function of theta (B, p) -> (B, m), and their names:
    w_inf (finite forms), theta, w_c at the prediction lengths, and d w_c/dL at each of
    ``slopes_at`` (the sizes run: "w_c grows with L" is read there)."""
    q = len(FORMS[form][0])
    names = (["w_inf"] if FORMS[form][1] else []) + ["theta"] + [f"w_c_{int(x)}" for x in PREDICTION_LENGTHS]
    names += [f"dw_c_dL_{x:g}" for x in slopes_at]

    def values(theta):
        cols = [theta[:, :1]] if FORMS[form][1] else []
        cols += [theta[:, -1:], critical_width(form, theta[:, :q], PREDICTION_LENGTHS)]
        if len(slopes_at):
            cols.append(critical_width_slope(form, theta[:, :q], slopes_at))
        return np.concatenate(cols, axis=1)

    return values, names


def bootstrap(form: str, c: Cells, f: JointFit, link: str, replicates: int, seed: int):
    """Replicates of theta (B, p) resampling piles within each size, their pile-robust covariances
    (B, p, p), and whether each converged inside its bounds."""
    weights = np.zeros((replicates, c.y.shape[0]))
    for length in c.lengths:
        rows = np.flatnonzero(c.pile_L == length)
        weights[:, rows] = multiplicities(length_picks(rows.size, replicates, seed, length), rows.size)
    kb, nb = weighted_counts(c.y, weights)
    lo, hi = bounds(form)
    eta = predictor(form, c)
    boot = binomial.fisher_fit(link, eta, np.repeat(f.theta, replicates, 0), kb, nb, lo, hi)
    inside = boot.converged & np.all((boot.theta > lo + 1e-9) & (boot.theta < hi - 1e-9), axis=1)
    cov = binomial.cluster_covariance(link, eta, boot.theta, c.y, weights)
    return boot.theta, cov, inside


def profile(form: str, c: Cells, f: JointFit, link: str, index: int, confidence: float, span: float = 6.0):
    """The pile-adjusted profile interval of parameter ``index``: the likelihood ratio scaled by the
    parameter's model-based over robust variance crosses chi2_1(confidence); NaN on a side it does
    not cross within ``span`` robust errors or the bounds."""
    k, n = weighted_counts(c.y)
    lo, hi = bounds(form)
    se = math.sqrt(max(f.robust_cov[index, index], 1e-12))
    grid = np.linspace(
        max(lo[index], f.theta[0, index] - span * se), min(hi[index], f.theta[0, index] + span * se), 241
    )
    full = predictor(form, c)
    keep = [j for j in range(f.theta.shape[1]) if j != index]

    def eta(rest):
        theta = np.empty((rest.shape[0], f.theta.shape[1]))
        theta[:, keep], theta[:, index] = rest, grid
        return full(theta)

    rest0 = np.repeat(f.theta[:, keep], grid.size, 0)
    kk, nn = np.broadcast_to(k, (grid.size, k.shape[1])), np.broadcast_to(n, (grid.size, n.shape[1]))
    prof = binomial.fisher_fit(link, eta, rest0, kk, nn, lo[keep], hi[keep]).nll
    scale = f.model_cov[index, index] / max(f.robust_cov[index, index], 1e-300)
    rise = (prof - min(f.nll, float(np.min(prof)))) * scale - 0.5 * stats.chi2.ppf(confidence, 1)
    return crossing(grid, rise, float(f.theta[0, index]))


def form_rows(
    form: str, c: Cells, f: JointFit, link: str, replicates: int, seed: int, confidence: float, profiles: bool = True
) -> list[dict]:
    """One row per reported quantity of a fitted form: estimate, robust se, studentised bootstrap
    interval, and (for w_inf and theta) the pile-adjusted profile interval."""
    values, names = quantities(form, c.lengths)
    est = values(f.theta)[0]
    se = derived_se(values, f.theta, f.robust_cov[None])[0]
    if replicates:
        reps_theta, reps_cov, inside = bootstrap(form, c, f, link, replicates, seed)
        reps = np.where(inside[:, None], values(reps_theta), np.nan)
        reps_se = derived_se(values, reps_theta, reps_cov)
    else:  # the fits and their robust errors only (the forms' comparison needs no interval)
        inside, reps, reps_se = np.zeros(1, bool), np.full((1, len(names)), np.nan), np.ones((1, len(names)))
    rows = []
    for j, name in enumerate(names):
        ok = inside & (reps_se[:, j] > 0)
        lo, hi = studentised_interval(
            float(est[j]), float(se[j]), np.where(ok, reps[:, j], np.nan), np.where(ok, reps_se[:, j], 1.0), confidence
        )
        row = {"form": form, "quantity": name, "estimate": float(est[j]), "robust_se": float(se[j]), "lo": lo, "hi": hi}
        row["bootstrap_se"] = float(np.nanstd(reps[:, j], ddof=1)) if inside.sum() > 1 else math.nan
        index = {"w_inf": 0, "theta": f.theta.shape[1] - 1}.get(name)
        row["profile_lo"], row["profile_hi"] = (
            profile(form, c, f, link, index, confidence) if profiles and index is not None else (math.nan, math.nan)
        )
        rows.append(row)
    return rows


def comparison(fitted: dict[str, JointFit]) -> dict:
    """The forms against each other: -ln L, AIC, and (i) against (ii) by the likelihood ratio (plain
    and pile-adjusted) and by the pile-robust Wald z of y = 1."""
    out = {"forms": {}}
    for form, f in fitted.items():
        out["forms"][form] = {
            "nll": f.nll,
            "parameters": int(f.theta.shape[1]),
            "aic": 2.0 * f.nll + 2.0 * f.theta.shape[1],
            "finite_limit": FORMS[form][1],
            "converged": f.converged,
        }
    aic = {form: v["aic"] for form, v in out["forms"].items()}
    out["best"] = min(aic, key=aic.get)
    finite = min((a for form, a in aic.items() if FORMS[form][1]), default=math.nan)
    unbounded = min((a for form, a in aic.items() if not FORMS[form][1]), default=math.nan)
    out["aic_finite_minus_unbounded"] = finite - unbounded
    if "inverse_L" in fitted and "power_L" in fitted:
        i, ii = fitted["inverse_L"], fitted["power_L"]
        lr = max(2.0 * (i.nll - ii.nll), 0.0)
        scale = ii.model_cov[2, 2] / max(ii.robust_cov[2, 2], 1e-300)
        z = (float(ii.theta[0, 2]) - 1.0) / math.sqrt(max(ii.robust_cov[2, 2], 1e-300))
        out["inverse_vs_power"] = {
            "lr": lr,
            "p": float(stats.chi2.sf(lr, 1)),
            "lr_pile_adjusted": lr * scale,
            "p_pile_adjusted": float(stats.chi2.sf(lr * scale, 1)),
            "y": float(ii.theta[0, 2]),
            "y_robust_se": math.sqrt(max(ii.robust_cov[2, 2], 0.0)),
            "wald_z": z,
            "p_wald": float(2.0 * stats.norm.sf(abs(z))),
        }
    return out


#: the AIC rule of docs/model.md ("What finite means here"): the gap best finite minus best unbounded
FINITE, UNBOUNDED, UNDECIDED = "finite", "without limit", "not decided by these sizes"


def finite_limit(aic_gap: float) -> str:
    """What the forms say of w_c(L -> inf): finite when the best form with a finite limit has an AIC
    at least 2 below the best without one, without limit for the reverse, otherwise undecided."""
    if not math.isfinite(aic_gap):
        return UNDECIDED
    return FINITE if aic_gap <= -2.0 else UNBOUNDED if aic_gap >= 2.0 else UNDECIDED


def joint_estimate(
    discharges: pd.DataFrame,
    sizes: pd.DataFrame,
    link: str,
    replicates: int,
    seed: int,
    confidence: float = 0.95,
    threshold: float = COLLAPSE_HEIGHT,
    forms=tuple(FORMS),
    profiles: bool = True,
) -> tuple[pd.DataFrame, dict]:
    """Every form fitted to the sizes ``sizes`` located (rows of :func:`.collapse.size_estimate`):
    the quantities' table and the comparison (with the sizes used and those left out)."""
    used = sizes[sizes["located"]].sort_values("L")
    summary = {"link": link, "lengths": [float(x) for x in used["L"]], "reference_length": L0}
    summary["left_out"] = {str(float(r.L)): r.why_not for r in sizes[~sizes["located"]].itertuples()}
    summary["discharges"] = int(discharges["L"].isin(summary["lengths"]).sum())
    if len(used) < 3:
        summary["why_not"] = f"{len(used)} size(s) located a transition; the joint fit needs 3"
        return pd.DataFrame(columns=["form", "quantity", "estimate"]), summary
    c = cells(discharges, used["L"], threshold)
    fitted = {form: fit(form, c, used, link) for form in forms}
    rows = [
        r for form, f in fitted.items() for r in form_rows(form, c, f, link, replicates, seed, confidence, profiles)
    ]
    summary.update(comparison(fitted))
    for form, f in fitted.items():
        summary["forms"][form]["parameters_fitted"] = dict(zip(f.names, map(float, f.theta[0])))
    return pd.DataFrame(rows), summary
