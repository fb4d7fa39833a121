"""Finite or vanishing critical width, on the same discharges.

Two quantities at each (L, w): the clogging probability J(w) (the share of discharges that stop
with grains over the centre, h > 0) and the mean avalanche size of the clogged discharges
<s>(w).  Each is fitted by maximum likelihood with a form that has a finite critical width and
one that has none:

- <s>(w): the clogged sizes at one w are geometric (exponential tails) with mean mu(w);
  finite: mu = A (w_c - w)^(-gamma) (a power-law divergence at w_c, Zuriguel et al. 2005);
  vanishing: mu = A exp(C w^2) (Janda et al.'s arch model: it grows fast but never diverges).
- J(w): each discharge clogs with probability J(w) (Bernoulli);
  finite: J = 1 - (w / w_c)^k for w < w_c and 0 beyond;
  vanishing: J = exp(-(w / w_0)^k), which never reaches 0.

The Akaike information criterion (AIC = 2 k - 2 ln L) compares the two per L; the Akaike weight
of the finite form, exp(-AIC_f / 2) / (exp(-AIC_f / 2) + exp(-AIC_v / 2)), says how strongly.
Parameter intervals resample piles.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
from scipy.optimize import minimize

from .statistics import length_picks

FINITE, VANISHING = "finite", "vanishing"
LOCATED_WITHIN = 2.0  # a fitted finite w_c more than this beyond the widest clogging width locates nothing


def verdict(preferred: str, weight: float, located: bool) -> str:
    """The answer in words: which form, how strongly (Akaike weight), and whether a w_c was found."""
    strength = max(weight, 1.0 - weight)
    how = "decisively" if strength > 0.99 else ("clearly" if strength > 0.9 else "weakly")
    if preferred == FINITE and not located:
        return f"finite form {how} preferred, but its w_c runs off beyond the widths (exponential-like growth)"
    return f"{preferred} form {how} preferred"


def _geometric_loglik(counts, sums, mu) -> float:
    """sum over widths of ln P(sizes | mean mu) of the geometric law on 0, 1, 2, ..., from each
    width's number of sizes and their sum (sufficient statistics)."""
    mu = np.maximum(mu, 1e-12)
    return float(np.sum(sums * np.log(mu / (1.0 + mu)) - counts * np.log1p(mu)))


def mean_size_model(model: str, params, w) -> np.ndarray:
    w = np.asarray(w, float)
    if model == FINITE:
        a, wc, gamma = params
        gap = wc - w
        return np.where(gap > 0, a * np.abs(gap) ** (-gamma), np.inf)
    a, c = params
    return a * np.exp(c * w * w)


def clog_probability_model(model: str, params, w) -> np.ndarray:
    w = np.asarray(w, float)
    if model == FINITE:
        wc, k = params
        return np.where(w < wc, 1.0 - (np.clip(w, 0, None) / wc) ** k, 0.0)
    w0, k = params
    return np.exp(-((np.clip(w, 0, None) / w0) ** k))


def _fit(negloglik, starts):
    best = None
    for x0 in starts:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            r = minimize(negloglik, x0, method="Nelder-Mead", options={"maxiter": 4000, "xatol": 1e-7, "fatol": 1e-9})
        if np.isfinite(r.fun) and (best is None or r.fun < best.fun):
            best = r
    return best


def fit_mean_size(w, counts, sums, model: str, starts=None):
    """MLE of <s>(w) from the clogged discharges: per width ``w``, their number and the sum of their
    sizes.  Returns (params, loglik, x): x is the optimum in the fit's own variables (a start for
    the bootstrap replicates)."""
    w, n, s = (np.asarray(a, float) for a in (w, counts, sums))
    seen = n > 0
    w, n, s = w[seen], n[seen], s[seen]
    top = float(w.max())
    mean = max(float(s.sum() / n.sum()), 1e-3)
    if model == FINITE:
        # free parameters: ln A, ln(w_c - max w), ln gamma (w_c stays beyond every clogged width)
        def unpack(p):
            return np.exp(p[0]), top + np.exp(p[1]), np.exp(p[2])

        starts = starts or [[np.log(mean), np.log(g), np.log(gm)] for g in (0.1, 0.5, 2.0) for gm in (0.5, 1.5, 3.0)]
    else:

        def unpack(p):
            return np.exp(p[0]), np.exp(p[1])

        starts = starts or [[np.log(mean) - c * top * top / 2, np.log(c)] for c in (0.05, 0.2, 0.8)]

    def nll(p):
        mu = mean_size_model(model, unpack(p), w)
        if not np.all(np.isfinite(mu)):
            return np.inf
        return -_geometric_loglik(n, s, mu)

    r = _fit(nll, starts)
    return tuple(float(v) for v in unpack(r.x)), float(-r.fun), list(r.x)


def fit_clog_probability(w, trials, clogs, model: str, starts=None):
    """MLE of J(w) from, per width ``w``, the number of discharges and of clogged ones.
    Returns (params, loglik, x) as :func:`fit_mean_size`."""
    w, n, c = (np.asarray(a, float) for a in (w, trials, clogs))
    top = float(w[c > 0].max()) if (c > 0).any() else float(w.min())

    if model == FINITE:

        def unpack(p):
            return top + np.exp(p[0]), np.exp(p[1])

        starts = starts or [[np.log(g), np.log(k)] for g in (0.05, 0.5, 2.0) for k in (1.0, 3.0, 8.0)]
    else:

        def unpack(p):
            return np.exp(p[0]), np.exp(p[1])

        mid = float(np.median(w))
        starts = starts or [[np.log(mid * f), np.log(k)] for f in (0.5, 1.0, 1.5) for k in (1.0, 3.0, 8.0)]

    def nll(p):
        j = np.clip(clog_probability_model(model, unpack(p), w), 1e-12, 1 - 1e-12)
        return -float(np.sum(c * np.log(j) + (n - c) * np.log1p(-j)))

    r = _fit(nll, starts)
    return tuple(float(v) for v in unpack(r.x)), float(-r.fun), list(r.x)


def aic(loglik: float, k: int) -> float:
    return 2.0 * k - 2.0 * loglik


def finite_weight(aic_finite: float, aic_vanishing: float) -> float:
    """Akaike weight of the finite form against the vanishing one."""
    d = 0.5 * (aic_vanishing - aic_finite)
    return float(1.0 / (1.0 + np.exp(-d))) if np.isfinite(d) else float(d > 0)


PARAMS = {
    ("mean_size", FINITE): ("A", "w_c", "gamma"),
    ("mean_size", VANISHING): ("A", "C"),
    ("clog_probability", FINITE): ("w_c", "k"),
    ("clog_probability", VANISHING): ("w_0", "k"),
}


def _fits(quantity, w, a, b, starts=None):
    """Both forms fitted; ``starts``: per model, one start (the full sample's optimum, for replicates)."""
    out = {}
    for model in (FINITE, VANISHING):
        fitter = fit_mean_size if quantity == "mean_size" else fit_clog_probability
        params, loglik, x = fitter(w, a, b, model, None if starts is None else [starts[model]])
        out[model] = (params, loglik, aic(loglik, len(PARAMS[(quantity, model)])), x)
    return out


def pile_tables(d: pd.DataFrame):
    """(widths, per-pile matrices [pile, width]: discharges, clogged ones, sum of clogged sizes)."""
    clogged = (d["centre_height"] > 0).astype(float)
    t = pd.DataFrame({"pile_id": d["pile_id"], "w": d["w"], "n": 1.0, "c": clogged, "s": clogged * d["avalanche_size"]})
    g = t.groupby(["pile_id", "w"])[["n", "c", "s"]].sum().unstack("w", fill_value=0.0)
    return g["n"].columns.to_numpy(float), g["n"].to_numpy(), g["c"].to_numpy(), g["s"].to_numpy()


def _usable(quantity, n, c):
    if quantity == "mean_size":
        return (c > 0).sum() >= 3 and c.sum() >= 5
    return 0 < c.sum() < n.sum()


def compare_forms(
    discharges: pd.DataFrame, replicates: int = 200, confidence: float = 0.95, seed: int = 0
) -> pd.DataFrame:
    """Per (L, quantity, model): parameters with bootstrap intervals, ln L, AIC, and the verdict."""
    alpha = 0.5 * (1.0 - confidence)
    rows = []
    for length in sorted(discharges["L"].unique()):
        widths, n, c, s = pile_tables(discharges[discharges["L"] == length])
        picks = length_picks(n.shape[0], replicates, seed, length)
        for quantity in ("mean_size", "clog_probability"):
            a, b = (c, s) if quantity == "mean_size" else (n, c)
            if not _usable(quantity, n.sum(0), c.sum(0)):
                continue
            fitted = _fits(quantity, widths, a.sum(0), b.sum(0))
            optimum = {model: f[3] for model, f in fitted.items()}
            boot = {FINITE: [], VANISHING: []}
            for pick in picks:
                if not _usable(quantity, n[pick].sum(0), c[pick].sum(0)):
                    continue
                for model, f in _fits(quantity, widths, a[pick].sum(0), b[pick].sum(0), optimum).items():
                    boot[model].append(f[0])
            weight = finite_weight(fitted[FINITE][2], fitted[VANISHING][2])
            preferred = FINITE if weight >= 0.5 else VANISHING
            # a finite form whose w_c runs off far beyond the widths with clogs is the w_c -> inf
            # limit of the power law (an exponential in w): it locates no critical width
            reach = float(widths[c.sum(0) > 0].max()) + LOCATED_WITHIN
            wc = fitted[FINITE][0][PARAMS[(quantity, FINITE)].index("w_c")]
            located = bool(wc <= reach)
            for model, (params, loglik, a_ic, _) in fitted.items():
                bt = np.array(boot[model]) if boot[model] else np.full((1, len(params)), np.nan)
                row = {
                    "L": float(length),
                    "quantity": quantity,
                    "model": model,
                    "discharges": int(n.sum()),
                    "clogged": int(c.sum()),
                    "loglik": loglik,
                    "aic": a_ic,
                    "finite_weight": weight,
                    "preferred": preferred,
                    "finite_w_c_located": located,
                    "verdict": verdict(preferred, weight, located),
                }
                for k, name in enumerate(PARAMS[(quantity, model)]):
                    row[name] = params[k]
                    row[f"{name}_lo"], row[f"{name}_hi"] = (
                        np.quantile(bt[:, k], [alpha, 1 - alpha]) if len(boot[model]) >= 20 else (np.nan, np.nan)
                    )
                rows.append(row)
    return pd.DataFrame(rows)
