"""F(s)'s tail: an exponential law against a power law, by likelihood (docs/model.md, "The comparison
with the paper").

The paper (Sec. III, Fig. 2) reads F(s) in semi-log axes: below w = 2.9 it "follows a single
exponential law over the entire range of the simulational data".  Here the avalanche sizes s >= 1 of
one (L, w) are fitted by maximum likelihood with the discrete exponential law, P(s) = (1 - q) q^(s - 1),
and with the discrete power law (zeta), P(s) = s^(-alpha) / zeta(alpha), both on s = 1, 2, ...; each has
one parameter, so AIC's difference is twice the log-likelihood's.  The Akaike weight of the exponential
says how strongly the data prefer it.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.optimize import minimize_scalar
from scipy.special import zeta

#: fewest avalanches (s >= 1) at one (L, w) for a fit
MIN_AVALANCHES = 20
#: an AIC difference of at least this prefers one law (Burnham & Anderson's "substantial" support)
DELTA_AIC = 2.0


def exponential_loglik(s: np.ndarray) -> float:
    """Maximum log-likelihood of the discrete exponential law on s = 1, 2, ... (q = 1 - 1/mean)."""
    mean = float(np.mean(s))
    if mean <= 1.0:
        return 0.0  # every size is 1: the law with q = 0 gives it probability 1
    q = 1.0 - 1.0 / mean
    return float(s.size * math.log1p(-q) + np.sum(s - 1.0) * math.log(q))


def power_loglik(s: np.ndarray) -> tuple[float, float]:
    """(maximum log-likelihood, alpha) of the discrete power law on s = 1, 2, ...."""
    log_sum = float(np.sum(np.log(s)))

    def negative(alpha: float) -> float:
        return alpha * log_sum + s.size * math.log(zeta(alpha))

    best = minimize_scalar(negative, bounds=(1.0001, 20.0), method="bounded", options={"xatol": 1e-6})
    return -float(best.fun), float(best.x)


def tail_fit(sizes) -> dict:
    """The two laws on one sample: avalanches, log-likelihoods, AIC difference (power minus
    exponential: positive prefers the exponential), the exponential's Akaike weight, the preferred law."""
    s = np.asarray(sizes, float)
    s = s[s >= 1]
    if s.size < MIN_AVALANCHES:
        return {"avalanches": int(s.size), "preferred": "too few avalanches"}
    ll_exp = exponential_loglik(s)
    ll_pow, alpha = power_loglik(s)
    delta = 2.0 * (ll_exp - ll_pow)  # AIC_power - AIC_exponential, one parameter each
    weight = 1.0 / (1.0 + math.exp(-0.5 * delta)) if delta > -700 else 0.0
    preferred = "exponential" if delta >= DELTA_AIC else "power law" if delta <= -DELTA_AIC else "neither"
    return {
        "avalanches": int(s.size),
        "mean_s": float(s.mean()),
        "loglik_exponential": ll_exp,
        "loglik_power": ll_pow,
        "alpha": alpha,
        "delta_aic": delta,
        "exponential_weight": weight,
        "preferred": preferred,
    }


def tails(discharges: pd.DataFrame) -> pd.DataFrame:
    """One row per (L, w): the two laws fitted to its avalanche sizes s >= 1 (:func:`tail_fit`)."""
    rows = []
    for (length, w), g in discharges.groupby(["L", "w"]):
        rows.append({"L": float(length), "w": float(w), **tail_fit(g["avalanche_size"].to_numpy())})
    return pd.DataFrame(rows)
