"""What the refinement of the widths buys: w_c(L), its bootstrap interval and the chi^2/dof of
its peak fit, against the CPU of the discharges, for uniform grids and refined ones.

One bank per L is discharged at the union of every grid compared; each grid's statistics use
its own widths only, so the grids are compared on the same piles and the same discharges. A
refined grid's added widths are chosen, as in the workflow, from sigma_h of its own coarse grid.

``python -m pilesim.verification.refinement`` repeats the study on independent banks (one per seed)
and sets every grid's w_c against a reference grid's on the same discharges: whether a grid moves
w_c (the mean shift over banks, with its standard error) or only scatters it.
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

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


def bank_shifts(table: pd.DataFrame, reference: str = "uniform_0.2") -> pd.DataFrame:
    """Per L and grid, over the banks (``seed``) of ``table``: w_c minus the reference grid's on the
    same bank (mean, its standard error, sd, range), w_c's own sd over banks, the median interval
    and chi^2/dof, and the CPU per pile relative to the reference (median over banks)."""
    rows = []
    for length, g in table.groupby("L"):
        ref = g[g["grid"] == reference].set_index("seed")
        for grid, x in g.groupby("grid", sort=False):
            x = x.set_index("seed")
            shift = (x["w_c"] - ref["w_c"]).dropna()
            banks = len(shift)
            rows.append(
                {
                    "L": length,
                    "piles": int(x["piles"].iloc[0]),
                    "grid": grid,
                    "banks": banks,
                    "widths": int(x["widths"].median()),
                    "cpu_over_reference": float((x["cpu_s_per_pile"] / ref["cpu_s_per_pile"]).median()),
                    "shift_mean": float(shift.mean()) if banks else np.nan,
                    "shift_se": float(shift.std(ddof=1) / np.sqrt(banks)) if banks > 1 else np.nan,
                    "shift_sd": float(shift.std(ddof=1)) if banks > 1 else np.nan,
                    "shift_min": float(shift.min()) if banks else np.nan,
                    "shift_max": float(shift.max()) if banks else np.nan,
                    "w_c_sd_over_banks": float(x["w_c"].std(ddof=1)) if len(x) > 1 else np.nan,
                    "interval_median": float(x["interval"].median()),
                    "chi2_per_dof_median": float(x["chi2_per_dof"].median()),
                }
            )
    return pd.DataFrame(rows)


def bank_shifts_markdown(shifts: pd.DataFrame, reference: str) -> str:
    lines = [
        f"| L (piles), banks | grid | widths | CPU / {reference} | w_c − {reference}'s: mean ± se (sd; range) "
        "| w_c sd over banks | interval, median | χ²/dof, median |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in shifts.itertuples():
        shift = (
            "—"
            if r.grid == reference
            else f"{r.shift_mean:+.3f} ± {r.shift_se:.3f} ({r.shift_sd:.3f}; {r.shift_min:+.2f} … {r.shift_max:+.2f})"
        )
        lines.append(
            f"| {r.L:g} ({r.piles}), {r.banks} | {r.grid} | {r.widths} | {r.cpu_over_reference:.2f} | {shift} | "
            f"{r.w_c_sd_over_banks:.3f} | {r.interval_median:.2f} | {r.chi2_per_dof_median:.1f} |"
        )
    return "\n".join(lines) + "\n"


def _one_bank(job: tuple[float, int, int, dict, int]) -> pd.DataFrame:
    length, piles, seed, grids, replicates = job
    table = refinement_study({length: piles}, grids, seed, replicates)
    table["seed"] = seed
    return table


def main(argv: list[str] | None = None) -> int:
    from .settings import VerificationSettings

    ap = argparse.ArgumentParser(prog="python -m pilesim.verification.refinement", description=__doc__.splitlines()[0])
    ap.add_argument("--lengths", type=float, nargs="+", default=[50.0, 75.0])
    ap.add_argument("--piles", type=int, nargs="+", default=[32, 16], help="piles of each bank, one per L")
    ap.add_argument("--seeds", type=int, nargs="+", default=[11, 12, 13, 14, 15, 16], help="one bank per seed and L")
    ap.add_argument("--reference", default="uniform_0.2", help="the grid every other is set against")
    ap.add_argument("--replicates", type=int, default=200, help="bootstrap replicates of each w_c interval")
    ap.add_argument("--jobs", type=int, default=1, help="banks run at once, one process each")
    ap.add_argument("--out", help="write the per-bank table (CSV) here")
    args = ap.parse_args(argv)
    if len(args.piles) != len(args.lengths):
        ap.error("--piles needs one number per --lengths")
    grids = VerificationSettings().refine_grids
    if args.reference not in grids:
        ap.error(f"--reference {args.reference!r} is none of the grids: {', '.join(grids)}")
    # compile (or load) the kernels once, before the banks fan out, so no two processes write the cache
    discharge(deposit(3.0, 0, Params()), 1.0)
    jobs = [
        (float(L), int(n), int(s), grids, args.replicates) for L, n in zip(args.lengths, args.piles) for s in args.seeds
    ]
    with ProcessPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        table = pd.concat(list(pool.map(_one_bank, jobs)), ignore_index=True)
    if args.out:
        table.to_csv(args.out, index=False)
    print(bank_shifts_markdown(bank_shifts(table, args.reference), args.reference), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
