"""The three avalanche regimes of F(s), measured: one exponential, two scales, one large scale.

The rule (docs/model.md, "Avalanche regimes"):

1. At one L, the sizes of every discharge at every w are pooled and three models are fitted by
   maximum likelihood: a geometric law (the discrete exponential: small avalanches that end in a
   clog), a normal law (one characteristic large size: the heap above the hole collapses), and
   their mixture.  The Bayesian information criterion chooses.  A single law means this L shows
   one scale only; the mixture gives the *split size* s*, where the two weighted components are
   equally likely.
2. At each w the avalanches at or above s* are *large*.  No large one: "one exponential"; large
   and small ones: "two scales"; only large ones: "one large scale".
3. w1(L) is where the second scale appears (the midpoint between the last width below which every
   width is "one exponential" and the next), w2(L) where the small avalanches are gone for good
   (same rule with "one large scale").  Their intervals resample piles (every width of a drawn
   pile together), with s* held at its full-sample value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from .statistics import height_matrix, length_picks

ONE_EXPONENTIAL = "one exponential"
TWO_SCALES = "two scales"
ONE_LARGE = "one large scale"
MIN_SD = 0.5  # a normal narrower than half a grain is no wider than the integer sizes it describes


def geometric_logpmf(s, mean: float) -> np.ndarray:
    """log P(S = s) of the geometric law on 0, 1, 2, ... with the given mean."""
    s = np.asarray(s, float)
    if mean <= 0:
        return np.where(s == 0, 0.0, -np.inf)
    q = mean / (1.0 + mean)
    return np.log1p(-q) + s * np.log(q)


def normal_logpdf(s, mu: float, sd: float) -> np.ndarray:
    sd = max(sd, MIN_SD)
    z = (np.asarray(s, float) - mu) / sd
    return -0.5 * z * z - np.log(sd * np.sqrt(2.0 * np.pi))


@dataclass(frozen=True)
class SizeModel:
    """The chosen model of pooled sizes; ``split`` is s* (inf when there is one scale only)."""

    model: str  # "geometric", "normal" or "mixture"
    small_mean: float
    large_mean: float
    large_sd: float
    small_weight: float
    split: float
    bic: dict

    @property
    def scales(self) -> int:
        return 2 if self.model == "mixture" else 1


def _bic(loglik: float, k: int, n: int) -> float:
    return float(-2.0 * loglik + k * np.log(max(n, 1)))


def fit_mixture(s, iterations: int = 500) -> tuple[float, float, float, float, float]:
    """EM fit of pi Geometric(a) + (1 - pi) Normal(mu, sd); returns (pi, a, mu, sd, loglik)."""
    s = np.asarray(s, float)
    lo, hi = float(s.min()), float(s.max())
    cut = np.sqrt((lo + 1.0) * (hi + 1.0)) - 1.0  # start from a split at the geometric middle
    small = s < cut if hi > lo else np.ones(s.size, bool)
    if small.all() or not small.any():
        small = s <= np.median(s)
    pi = small.mean()
    a = float(s[small].mean()) if small.any() else 0.0
    mu = float(s[~small].mean()) if (~small).any() else hi
    sd = float(s[~small].std()) if (~small).sum() > 1 else 1.0
    loglik = -np.inf
    for _ in range(iterations):
        l1 = np.log(max(pi, 1e-300)) + geometric_logpmf(s, a)
        l2 = np.log(max(1.0 - pi, 1e-300)) + normal_logpdf(s, mu, sd)
        top = np.maximum(l1, l2)
        total = top + np.log(np.exp(l1 - top) + np.exp(l2 - top))
        new = float(total.sum())
        r = np.exp(l1 - total)  # responsibility of the small component
        pi = float(r.mean())
        a = float(np.sum(r * s) / max(r.sum(), 1e-300))
        w2 = 1.0 - r
        mu = float(np.sum(w2 * s) / max(w2.sum(), 1e-300))
        sd = float(np.sqrt(np.sum(w2 * (s - mu) ** 2) / max(w2.sum(), 1e-300)))
        if abs(new - loglik) < 1e-9 * max(1.0, abs(new)):
            loglik = new
            break
        loglik = new
    return pi, a, mu, max(sd, MIN_SD), loglik


def size_model(sizes) -> SizeModel:
    """Choose geometric, normal or their mixture for pooled sizes by BIC, and the split s*."""
    s = np.asarray(sizes, float)
    n = s.size
    if n == 0:
        raise ValueError("size_model needs at least one avalanche size")
    a = float(s.mean())
    sd = max(float(s.std()), MIN_SD)
    bic = {
        "geometric": _bic(float(geometric_logpmf(s, a).sum()), 1, n),
        "normal": _bic(float(normal_logpdf(s, a, sd).sum()), 2, n),
    }
    pi, a2, mu, sd2, loglik = fit_mixture(s) if np.unique(s).size > 2 else (1.0, a, a, sd, -np.inf)
    separated = mu > a2 + 2.0 * np.sqrt(a2 * (1.0 + a2)) and 0.0 < pi < 1.0
    bic["mixture"] = _bic(loglik, 4, n) if separated else np.inf
    model = min(bic, key=bic.get)
    if model == "mixture":
        grid = np.arange(np.floor(a2), np.ceil(mu) + 1.0)
        small = np.log(pi) + geometric_logpmf(grid, a2)
        large = np.log(1.0 - pi) + normal_logpdf(grid, mu, sd2)
        above = np.nonzero(large >= small)[0]
        split = float(grid[above[0]]) if above.size else float(np.ceil(mu))
        return SizeModel(model, a2, mu, sd2, pi, split, bic)
    if model == "geometric":
        return SizeModel(model, a, np.nan, np.nan, 1.0, np.inf, bic)
    return SizeModel(model, np.nan, a, sd, 0.0, -np.inf, bic)  # every avalanche is large


def regime_of(large_share: float) -> str:
    if large_share <= 0.0:
        return ONE_EXPONENTIAL
    if large_share >= 1.0:
        return ONE_LARGE
    return TWO_SCALES


def boundary(widths, labels, regimes) -> float:
    """Midpoint below the first width from which every label is in ``regimes`` (NaN: never;
    -inf: already at the smallest width)."""
    inside = np.array([lab in regimes for lab in labels])
    if not inside[-1]:
        return np.nan
    outside = np.nonzero(~inside)[0]
    if outside.size == 0:
        return -np.inf
    k = outside[-1] + 1
    return 0.5 * (widths[k - 1] + widths[k])


def _boundaries(widths, large_share_rows):
    labels = [regime_of(x) for x in large_share_rows]
    return boundary(widths, labels, (TWO_SCALES, ONE_LARGE)), boundary(widths, labels, (ONE_LARGE,))


def _interval(values, alpha):
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    if v.size < 20:
        return np.nan, np.nan
    lo, hi = np.quantile(v, [alpha, 1.0 - alpha])
    return float(lo), float(hi)


def regimes(
    discharges: pd.DataFrame, replicates: int = 1000, confidence: float = 0.95, seed: int = 0
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per (L, w): the regime, the share of large avalanches and the collapse probability
    P(h = 0) with bootstrap intervals; per L: the size model, s*, w1 and w2 with intervals."""
    alpha = 0.5 * (1.0 - confidence)
    per_width, per_length = [], []
    for length in sorted(discharges["L"].unique()):
        widths, _, s = height_matrix(discharges, length, "avalanche_size")
        _, _, h = height_matrix(discharges, length, "centre_height")
        model = size_model(s[np.isfinite(s)])
        seen = np.isfinite(s)
        large = np.where(seen, s >= model.split, np.nan)
        collapsed = np.where(np.isfinite(h), h == 0.0, np.nan)
        picks = length_picks(s.shape[0], replicates, seed, length)
        share_b = np.nanmean(large[picks], axis=1)  # [replicate, width]
        collapse_b = np.nanmean(collapsed[picks], axis=1)
        share = np.nanmean(large, axis=0)
        collapse = np.nanmean(collapsed, axis=0)
        for k, w in enumerate(widths):
            lo, hi = np.quantile(share_b[:, k], [alpha, 1 - alpha])
            clo, chi = np.quantile(collapse_b[:, k], [alpha, 1 - alpha])
            per_width.append(
                {
                    "L": float(length),
                    "w": float(w),
                    "realisations": int(seen[:, k].sum()),
                    "regime": regime_of(share[k]),
                    "large_share": float(share[k]),
                    "large_share_lo": float(lo),
                    "large_share_hi": float(hi),
                    "collapse_probability": float(collapse[k]),
                    "collapse_lo": float(clo),
                    "collapse_hi": float(chi),
                    "mean_size": float(np.nanmean(s[:, k])),
                }
            )
        w1, w2 = _boundaries(widths, share)
        reps = np.array([_boundaries(widths, row) for row in share_b])
        w1_lo, w1_hi = _interval(reps[:, 0], alpha)
        w2_lo, w2_hi = _interval(reps[:, 1], alpha)
        per_length.append(
            {
                "L": float(length),
                "piles": int(s.shape[0]),
                "model": model.model,
                "small_mean": model.small_mean,
                "large_mean": model.large_mean,
                "large_sd": model.large_sd,
                "split": model.split,
                "bic_geometric": model.bic["geometric"],
                "bic_normal": model.bic["normal"],
                "bic_mixture": model.bic["mixture"],
                "grid_step": float(np.min(np.diff(widths))) if widths.size > 1 else np.nan,
                "w1": w1,
                "w1_lo": w1_lo,
                "w1_hi": w1_hi,
                "w2": w2,
                "w2_lo": w2_lo,
                "w2_hi": w2_hi,
            }
        )
    return pd.DataFrame(per_width), pd.DataFrame(per_length)
