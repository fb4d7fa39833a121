"""Synthetic studies for the collapse estimators (docs/reproduction.md, "w_c from every
discharge"): discharges drawn from a known P_c(w, L) = Phi((w - w_c(L)) / delta(L)), with the
correlation a real bank has between the discharges of one pile.

Pile g at size L has its own transition width W_g = w_c(L) + rho delta(L) Z_g; its discharge at w
collapses when w > W_g + sqrt(1 - rho^2) delta(L) e_(g,w), Z and e standard normal.  Over piles
the collapse probability is exactly Phi((w - w_c(L)) / delta(L)); within a pile the outcomes at
different w are positively correlated (rho^2 of the latent variance is the pile's).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd

#: the default study's sizes, piles and widths (config/config.yaml: the 0.5 grid, and the two
#: widths of the 0.25 grid beside each coarse sigma_h maximum, here beside the true w_c)
DEFAULT_PILES = {25.0: 48, 50.0: 32, 75.0: 24, 100.0: 16, 125.0: 8}
COARSE = np.arange(1.0, 7.0 + 1e-9, 0.5)


def default_widths(w_c: float) -> np.ndarray:
    """The 0.5 grid from 1 to 7 and the two 0.25 widths beside the coarse width nearest ``w_c``."""
    nearest = COARSE[np.argmin(np.abs(COARSE - w_c))]
    return np.union1d(COARSE, [nearest - 0.25, nearest + 0.25])


def paper_like_truth() -> tuple[Callable, Callable]:
    """w_c(L) = 5 - 80/L (a finite limit, the paper's form) and delta(L) = 0.6 (L/75)^-0.3."""
    return (lambda length: 5.0 - 80.0 / length), (lambda length: 0.6 * (length / 75.0) ** -0.3)


def unbounded_truth() -> tuple[Callable, Callable]:
    """w_c(L) = 1.1 ln L - 1.0 (no finite limit: 2.54, 3.30, 3.75, 4.07, 4.31 at L = 25 ... 125)
    and the same delta(L)."""
    return (lambda length: 1.1 * np.log(length) - 1.0), paper_like_truth()[1]


def draw_study(
    rng: np.random.Generator,
    critical: Callable,
    delta: Callable,
    rho: float = 0.7,
    piles: dict[float, int] | None = None,
    widths: Callable | None = None,
) -> pd.DataFrame:
    """One synthetic study: a row per (L, pile, w) with the columns the estimators read (L,
    pile_id, w, centre_height: 0 for a collapse, 0.3 L for a clog)."""
    piles = piles or DEFAULT_PILES
    widths = widths or default_widths
    frames = []
    for length, count in piles.items():
        wc, dl = float(critical(length)), float(delta(length))
        w = widths(wc)
        own = wc + rho * dl * rng.standard_normal(count)
        latent = own[:, None] + np.sqrt(1.0 - rho * rho) * dl * rng.standard_normal((count, w.size))
        collapsed = w[None, :] > latent
        frames.append(
            pd.DataFrame(
                {
                    "L": float(length),
                    "pile_id": np.repeat(np.arange(count), w.size),
                    "w": np.tile(w, count),
                    "centre_height": np.where(collapsed, 0.0, 0.3 * length).ravel(),
                }
            )
        )
    return pd.concat(frames, ignore_index=True)
