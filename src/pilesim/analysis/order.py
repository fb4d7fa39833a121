"""Crystalline order of a pile: the bond-orientational order parameter |psi_6| per grain.

psi_6(i) = (1/n_i) sum_j exp(6 i theta_ij) over the n_i neighbours j of grain i, theta_ij the
angle of the bond i -> j.  On a perfect triangular (hexagonal) packing every bond is a multiple
of 60 degrees and |psi_6| = 1; on a disordered packing the phases cancel and |psi_6| is small.
Neighbours are grains whose centres are closer than ``cutoff`` times the sum of the radii (1.2:
touching grains and the near-contacts of a slightly loose packing, not the second shell at
sqrt(3)).  A grain with fewer than two neighbours (a lone grain on the surface) has no defined
order (NaN).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

NEIGHBOUR_CUTOFF = 1.2


def psi6(x, y, d, cutoff: float = NEIGHBOUR_CUTOFF) -> np.ndarray:
    """|psi_6| of every grain (NaN where a grain has fewer than two neighbours)."""
    x, y, d = (np.asarray(a, float) for a in (x, y, d))
    n = x.size
    out = np.full(n, np.nan)
    if n < 2:
        return out
    pts = np.column_stack([x, y])
    tree = cKDTree(pts)
    pairs = tree.query_pairs(cutoff * float(d.max()), output_type="ndarray")
    if pairs.size == 0:
        return out
    i, j = pairs[:, 0], pairs[:, 1]
    dist = np.hypot(x[j] - x[i], y[j] - y[i])
    keep = dist < cutoff * 0.5 * (d[i] + d[j])
    i, j = i[keep], j[keep]
    theta = np.arctan2(y[j] - y[i], x[j] - x[i])
    bond = np.exp(6j * theta)  # the bond j -> i has theta + pi: the same exp(6 i theta)
    total = np.zeros(n, complex)
    np.add.at(total, i, bond)
    np.add.at(total, j, bond)
    count = np.bincount(i, minlength=n) + np.bincount(j, minlength=n)
    ok = count >= 2
    out[ok] = np.abs(total[ok] / count[ok])
    return out


def hexagonal_packing(rows: int, columns: int, spacing: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Centres of a triangular lattice (every grain touching six), rows x columns."""
    r, c = np.meshgrid(np.arange(rows), np.arange(columns), indexing="ij")
    x = spacing * (c + 0.5 * (r % 2))
    y = spacing * np.sqrt(3.0) / 2.0 * r
    return x.ravel().astype(float), y.ravel().astype(float)
