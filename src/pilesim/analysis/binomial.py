"""Binomial maximum likelihood for the collapse of a discharge (docs/model.md, "The collapse
probability"): P = F(eta), eta a smooth function of a few parameters and of each cell's covariates
(w, L), fitted for many replicates at once.

Every replicate of a pile bootstrap is the same cells with other counts (a pile drawn m times
counts m times), so a fit is vectorised over replicates: Fisher scoring with a numerical Jacobian
of eta and a step-halving line search, arrays (replicates, cells, parameters), no Python loop over
replicates.  The links are standardised so that F(0) = 1/2: eta = 0 is where P = 1/2 for each.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.special import expit, ndtr

LN_LN2 = float(np.log(np.log(2.0)))
#: the links of the rule in docs/model.md, each with F(0) = 1/2
LINKS = ("logit", "probit", "cloglog")
_TINY = 1e-12


def link_cdf(link: str, eta: np.ndarray) -> np.ndarray:
    """F(eta): logistic, normal, or the complementary log-log law shifted to F(0) = 1/2."""
    if link == "logit":
        return expit(eta)
    if link == "probit":
        return ndtr(eta)
    if link == "cloglog":
        return -np.expm1(-np.exp(np.minimum(eta + LN_LN2, 700.0)))
    raise ValueError(f"unknown link {link!r}; one of {LINKS}")


def link_pdf(link: str, eta: np.ndarray) -> np.ndarray:
    """dF/deta."""
    if link == "logit":
        p = expit(eta)
        return p * (1.0 - p)
    if link == "probit":
        return np.exp(-0.5 * eta * eta) / np.sqrt(2.0 * np.pi)
    if link == "cloglog":
        u = np.exp(np.minimum(eta + LN_LN2, 700.0))
        return u * np.exp(-u)
    raise ValueError(f"unknown link {link!r}; one of {LINKS}")


def link_quantile(link: str, p: float) -> float:
    """eta where F(eta) = p."""
    from scipy.special import logit, ndtri

    if link == "logit":
        return float(logit(p))
    if link == "probit":
        return float(ndtri(p))
    return float(np.log(-np.log1p(-p)) - LN_LN2)


def negloglik(link: str, eta: np.ndarray, k: np.ndarray, n: np.ndarray) -> np.ndarray:
    """-ln L summed over the last axis: k collapses of n discharges per cell (binomial coefficients
    left out: they do not depend on the parameters)."""
    p = np.clip(link_cdf(link, eta), _TINY, 1.0 - _TINY)
    return -np.sum(k * np.log(p) + (n - k) * np.log1p(-p), axis=-1)


#: eta(theta, cells): theta (B, p) -> (B, C)
Predictor = Callable[[np.ndarray], np.ndarray]


@dataclass
class Fit:
    """Fitted parameters (B, p), -ln L (B), converged (B), and the observed information (B, p, p)."""

    theta: np.ndarray
    nll: np.ndarray
    converged: np.ndarray
    information: np.ndarray


def jacobian(predictor: Predictor, theta: np.ndarray, step: float = 1e-6) -> np.ndarray:
    """d eta / d theta by central differences: (B, C, p)."""
    cols = []
    for j in range(theta.shape[1]):
        h = step * np.maximum(1.0, np.abs(theta[:, j]))
        up, down = theta.copy(), theta.copy()
        up[:, j] += h
        down[:, j] -= h
        cols.append((predictor(up) - predictor(down)) / (2.0 * h[:, None]))
    return np.stack(cols, axis=-1)


def _score_information(link, predictor, theta, k, n):
    eta = predictor(theta)
    jac = jacobian(predictor, theta)
    p = np.clip(link_cdf(link, eta), _TINY, 1.0 - _TINY)
    f = link_pdf(link, eta)
    resid = (k - n * p) * f / (p * (1.0 - p))
    weight = n * f * f / (p * (1.0 - p))
    score = np.einsum("bc,bcp->bp", resid, jac)
    info = np.einsum("bc,bcp,bcq->bpq", weight, jac, jac)
    return score, info


def fisher_fit(
    link: str,
    predictor: Predictor,
    theta0: np.ndarray,
    k: np.ndarray,
    n: np.ndarray,
    lower: np.ndarray | None = None,
    upper: np.ndarray | None = None,
    iterations: int = 100,
    tolerance: float = 1e-9,
) -> Fit:
    """Maximum likelihood for every replicate (row of k, n) from ``theta0`` (B, p): Fisher scoring,
    each step halved until -ln L does not rise, parameters kept inside [lower, upper]."""
    theta = np.array(theta0, float, copy=True)
    b, p = theta.shape
    lower = np.full(p, -np.inf) if lower is None else np.asarray(lower, float)
    upper = np.full(p, np.inf) if upper is None else np.asarray(upper, float)
    theta = np.clip(theta, lower, upper)
    nll = negloglik(link, predictor(theta), k, n)
    done = np.zeros(b, bool)
    ridge = 1e-9 * np.eye(p)
    for _ in range(iterations):
        score, info = _score_information(link, predictor, theta, k, n)
        scale = np.maximum(np.abs(np.diagonal(info, axis1=1, axis2=2)), 1e-300)
        step = np.linalg.solve(info + ridge * scale[:, :, None], score[..., None])[..., 0]
        step[done] = 0.0
        t = np.ones(b)
        moved = np.zeros(b, bool)
        before = theta.copy()
        for _ in range(30):
            trial = np.clip(theta + t[:, None] * step, lower, upper)
            trial_nll = negloglik(link, predictor(trial), k, n)
            better = np.isfinite(trial_nll) & (trial_nll <= nll + 1e-12) & ~moved
            theta[better], nll[better] = trial[better], trial_nll[better]
            moved |= better
            if moved.all():
                break
            t = np.where(moved, t, 0.5 * t)
        # the move actually made (a step clipped at a bound moves less than it asks)
        small = np.max(np.abs(theta - before) / np.maximum(1.0, np.abs(theta)), axis=1) < tolerance
        done |= small | ~moved
        if done.all():
            break
    _, info = _score_information(link, predictor, theta, k, n)
    return Fit(theta, nll, done & np.isfinite(nll), info)


def best_of_starts(link, predictor, starts: np.ndarray, k, n, lower=None, upper=None) -> Fit:
    """One data set (k, n of shape (C,)) fitted from several starts at once; the best fit, (1, p)."""
    kk = np.broadcast_to(k, (starts.shape[0], k.size))
    nn = np.broadcast_to(n, (starts.shape[0], n.size))
    fit = fisher_fit(link, predictor, starts, kk, nn, lower, upper)
    nll = np.where(np.isfinite(fit.nll), fit.nll, np.inf)
    i = int(np.argmin(nll))
    return Fit(fit.theta[i : i + 1], fit.nll[i : i + 1], fit.converged[i : i + 1], fit.information[i : i + 1])


def cluster_covariance(
    link: str, predictor: Predictor, theta: np.ndarray, y: np.ndarray, weights: np.ndarray | None = None
) -> np.ndarray:
    """The pile-robust (sandwich) covariance of each fit, theta (B, p) -> (B, p, p), from y (G, C):
    pile g's outcome (1 collapsed, 0 clogged) in cell c, NaN where it has no discharge, each pile
    counted ``weights`` (B, G) times (None: once).  Each pile's score is summed over its own
    discharges, so the correlation of a pile's discharges is allowed for; small-sample factor
    G / (G - 1) for G distinct piles."""
    eta = predictor(theta)  # (B, C)
    jac = jacobian(predictor, theta)  # (B, C, p)
    p = np.clip(link_cdf(link, eta), _TINY, 1.0 - _TINY)
    f = link_pdf(link, eta)
    present = ~np.isnan(y)
    yy = np.where(present, y, 0.0)
    weights = np.ones((theta.shape[0], y.shape[0])) if weights is None else np.asarray(weights, float)
    # resid (B, G, C): pile g's scaled residual in cell c under fit b
    resid = np.where(present[None], (yy[None] - p[:, None, :]) * (f / (p * (1.0 - p)))[:, None, :], 0.0)
    scores = np.einsum("bgc,bcp->bgp", resid, jac)
    n = weights @ present.astype(float)  # (B, C)
    info = np.einsum("bc,bcp,bcq->bpq", n * f * f / (p * (1.0 - p)), jac, jac)
    g = np.sum(weights > 0, axis=1).astype(float)
    meat = np.einsum("bg,bgp,bgq->bpq", weights, scores, scores) * (g / np.maximum(g - 1.0, 1.0))[:, None, None]
    bread = np.linalg.pinv(info)
    return bread @ meat @ bread
