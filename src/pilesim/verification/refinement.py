"""What the refinement of the widths buys: w_c(L), its bootstrap interval and the chi^2/dof of
its peak fit, against the CPU of the discharges, for uniform grids and refined ones.

One bank per L is discharged at the union of every grid compared; each grid's statistics use
its own widths only, so the grids are compared on the same piles and the same discharges. A
refined grid's added widths are chosen, as in the workflow, from sigma_h of its own coarse grid.
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from ..analysis import fits, statistics
from ..analysis.refinement import refine_grid, width_grid
from ..deposition import deposit
from ..discharge import DischargeProtocol, discharge
from ..params import Params


def grid_widths(grid: dict, discharges: pd.DataFrame, length: float) -> list[float]:
    """The widths of one grid ({min, max, step[, refine]}) at L; a refined grid's added widths
    from sigma_h of its coarse widths in ``discharges``."""
    coarse = width_grid(grid)
    refine = grid.get("refine")
    if not refine:
        return coarse
    _, _, _, added = refine_grid(discharges[discharges["w"].round(6).isin(coarse)], length, grid)
    return sorted(coarse + added)


def _discharge_at(bank, widths, protocol: DischargeProtocol, done: dict) -> None:
    """Discharge every pile of ``bank`` at each width not yet in ``done``; record rows and CPU."""
    for w in widths:
        if w not in done:
            t0 = time.process_time()
            rows = [discharge(p, float(w), None, protocol).row() for p in bank]
            done[w] = (rows, time.process_time() - t0)


def refinement_study(
    piles_per_length: dict[float, int],
    grids: dict[str, dict],
    seed: int = 1,
    replicates: int = 200,
    confidence: float = 0.95,
    params: Params | None = None,
    protocol: DischargeProtocol | None = None,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
) -> pd.DataFrame:
    """One row per (L, grid): widths, CPU s per pile of its discharges, w_c with its interval,
    chi^2/dof of the fit and its flag."""
    params = params or Params()
    protocol = protocol or DischargeProtocol()
    rows = []
    for length, piles in piles_per_length.items():
        length = float(length)
        bank = [deposit(length, seed, params, pile_id=k) for k in range(piles)]
        done: dict[float, tuple[list[dict], float]] = {}  # w -> (the bank's discharge rows, their CPU s)
        # the coarse grids first: a refined grid chooses its widths from them
        for grid in grids.values():
            _discharge_at(bank, width_grid(grid), protocol, done)
        for name, grid in grids.items():
            table = pd.DataFrame([r for w in sorted(done) for r in done[w][0]])
            widths = grid_widths(grid, table, length)
            _discharge_at(bank, widths, protocol, done)
            d = pd.DataFrame([r for w in widths for r in done[w][0]])
            heights, _, c = statistics.critical_width_of(
                d, length, replicates, seed, model, window, confidence=confidence
            )
            rows.append(
                {
                    "L": length,
                    "piles": piles,
                    "grid": name,
                    "widths": len(widths),
                    "cpu_s_per_pile": sum(done[w][1] for w in widths) / piles,
                    "w_c": c.fit.centre if c.fit.ok else np.nan,
                    "w_c_lo": c.lo,
                    "w_c_hi": c.hi,
                    "interval": c.hi - c.lo,
                    "w_c_se": c.se,
                    "chi2_per_dof": c.fit.chi2_per_dof,
                    "fitted_points": int(((heights["w"] >= c.fit.w_lo) & (heights["w"] <= c.fit.w_hi)).sum())
                    if c.fit.ok
                    else 0,
                    "flag": c.flag,
                }
            )
    return pd.DataFrame(rows)


def refinement_markdown(table: pd.DataFrame) -> str:
    """The study as a table: per L and grid, widths, CPU per pile (and relative to the finest
    uniform grid), w_c with its interval, chi^2/dof."""
    lines = [
        "# What a refined width grid buys",
        "",
        "The same piles and discharges for every grid; a refined grid's added widths are chosen from its own",
        "coarse sigma_h, as the workflow's checkpoint chooses them. CPU: of the discharges, per pile.",
        "",
        "| L | grid | widths | CPU s/pile | CPU / finest uniform | w_c [95 %] | interval | chi2/dof | flag |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for length, g in table.groupby("L"):
        uniform = g[~g["grid"].str.startswith("refined")]
        finest = float(uniform.loc[uniform["widths"].idxmax(), "cpu_s_per_pile"]) if len(uniform) else np.nan
        for r in g.itertuples():
            lines.append(
                f"| {length:g} | {r.grid} | {r.widths} | {r.cpu_s_per_pile:.2f} | {r.cpu_s_per_pile / finest:.2f} | "
                f"{r.w_c:.3f} [{r.w_c_lo:.3f}, {r.w_c_hi:.3f}] | {r.interval:.3f} | {r.chi2_per_dof:.2f} | {r.flag} |"
            )
    return "\n".join(lines) + "\n"
