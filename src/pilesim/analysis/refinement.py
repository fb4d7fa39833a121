"""Widths where they matter: the outlet widths added inside each L's peak window.

Every pile is discharged on a coarse grid; sigma_h(w) of that grid says where the peak is, and
the widths of a finer grid within ``half_width`` of the coarse maximum are added. The finer grid
is the coarse one subdivided (its step divides the coarse step), so the refined points never fall
a round-off beside a coarse one, and the same coarse data always add the same widths.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd

from .statistics import height_matrix


def width_grid(widths: dict[str, float]) -> list[float]:
    """min, min + step, ..., max (max included when on the grid), and any ``anchors``, in order."""
    lo, hi, step = float(widths["min"]), float(widths["max"]), float(widths["step"])
    if step <= 0 or hi < lo:
        raise ValueError("widths: need step > 0 and max >= min")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    grid = [round(lo + i * step, 6) for i in range(count)]
    extra = [round(float(x), 6) for x in widths.get("anchors") or () if not any(abs(x - g) < 1e-6 for g in grid)]
    return sorted(grid + extra)


def check_refinement(coarse_step: float, step: float, half_width: float) -> None:
    """A refinement the grids allow: 0 < step < coarse step, the coarse step a whole multiple of it,
    and a window at least one fine step wide."""
    if not (math.isfinite(step) and 0 < step < coarse_step):
        raise ValueError(f"widths.refine.step must be in (0, widths.step = {coarse_step:g}), got {step!r}")
    ratio = coarse_step / step
    if abs(ratio - round(ratio)) > 1e-6:
        raise ValueError(
            f"widths.refine.step = {step:g} must divide widths.step = {coarse_step:g} a whole number of times "
            "(the refined widths then share the coarse grid's points)"
        )
    if not (math.isfinite(half_width) and half_width >= step):
        raise ValueError(f"widths.refine.half_width must be >= widths.refine.step = {step:g}, got {half_width!r}")


def coarse_sigma(discharges: pd.DataFrame, length: float) -> tuple[np.ndarray, np.ndarray]:
    """(w, sigma_h/L over the piles) at one L: the statistic the refinement looks at."""
    widths, _, h = height_matrix(discharges, float(length))
    if h.shape[0] < 2:
        return widths, np.zeros(widths.size)
    return widths, np.nanstd(h, axis=0, ddof=1)


def refined_widths(
    widths: Sequence[float],
    sigma: Sequence[float],
    lo: float,
    hi: float,
    step: float,
    half_width: float,
) -> tuple[float | None, list[float]]:
    """(the coarse w of largest sigma, the widths added around it): lo + k step within ``half_width``
    of it and inside [lo, hi], less those already in ``widths``. No peak (sigma zero or NaN
    everywhere: every pile clogged, or every one drained): (None, [])."""
    w = np.asarray(widths, float)
    s = np.asarray(sigma, float)
    good = np.isfinite(s)
    if not good.any() or not np.any(s[good] > 0):
        return None, []
    top = float(w[good][int(np.argmax(s[good]))])
    first = math.ceil((max(lo, top - half_width) - lo) / step - 1e-9)
    last = math.floor((min(hi, top + half_width) - lo) / step + 1e-9)
    added = [round(lo + k * step, 6) for k in range(first, last + 1)]
    return top, [x for x in added if not np.any(np.abs(w - x) < 1e-6)]


def refine_grid(
    coarse: pd.DataFrame, length: float, widths: dict
) -> tuple[np.ndarray, np.ndarray, float | None, list[float]]:
    """The refinement of a grid ``widths`` ({min, max, step, refine}) at L from its coarse discharges:
    (coarse w, their sigma_h/L, the coarse maximum, the widths added). Without ``refine`` it adds
    none: the workflow's checkpoint runs either way, so that turning the refinement on or off, or
    changing it, reruns the checkpoint and what depends on it (a checkpoint that never ran is not
    rerun when a setting of a finished run changes)."""
    refine = widths.get("refine") or {"step": widths["step"], "half_width": 0.0}
    w, sigma = coarse_sigma(coarse, length)
    top, added = refined_widths(
        w, sigma, float(widths["min"]), float(widths["max"]), float(refine["step"]), float(refine["half_width"])
    )
    return w, sigma, top, added
