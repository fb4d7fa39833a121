"""The rain's stop rule chosen by what the figures show.

The rain stops once the heap count is stationary: the mean count of the last ``stationary_window``
layers is within ``stationary_tolerance`` of the mean of the window before. The window is a choice
the model leaves open; a shorter one stops the rain earlier and the pile is cheaper. For each window
one bank per L is rained, relaxed and discharged at every width, and every observable is compared
with the strictest (longest) window's: the bank's N, its distribution F(N) and its centre height
h/L (mean and spread), and every discharge observable of the time-step studies (<h>/L, sigma_h/L
and F(s) at each w, w_c). A pile and its counterpart share their random stream and the rain up to
the earlier stop, so the comparison is paired: the same pile ids are drawn in every bootstrap
replicate of both, and z is the difference over the spread of the paired replicate differences.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pandas as pd

from ..analysis import fits, statistics
from ..deposition import DepositionProtocol, deposit
from ..discharge import DischargeProtocol, centre_height
from ..params import Params
from .compare import difference_counts, discharge_bank, paired_statistics
from .time_step import paired_bank_and_discharge_rows


def rain_stop_observables(
    piles_per_length: dict[float, int],
    widths,
    windows,
    seed: int = 1,
    replicates: int = 200,
    params: Params | None = None,
    deposition: DepositionProtocol | None = None,
    protocol: DischargeProtocol | None = None,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
) -> pd.DataFrame:
    """One row per (stationary_window, L, observable, w) against the longest window's: value,
    reference, z (or the KS p-value), whether indistinguishable at 95 %, the layers rained and the
    CPU per pile and per discharge."""
    params = params or Params()
    deposition = deposition or DepositionProtocol()
    protocol = protocol or DischargeProtocol()
    windows = sorted({int(v) for v in windows}, reverse=True)
    reference = windows[0]
    rows = []
    for length, piles in piles_per_length.items():
        length = float(length)
        runs = {}
        for v in windows:
            proto = dataclasses.replace(deposition, stationary_window=v)
            t0 = time.process_time()
            bank = [deposit(length, seed, params, proto, pile_id=k) for k in range(piles)]
            cpu_pile = (time.process_time() - t0) / piles
            ns = np.array([p.n for p in bank], float)
            hs = np.array([centre_height(p.grains["x"], p.grains["y"], p.grains["d"]) / length for p in bank])
            d, cpu, error = discharge_bank(bank, widths, None, protocol)
            if error:
                raise RuntimeError(f"rain stop study L={length:g} window={v}: {error}")
            layers = float(np.mean([p.meta["layers"] for p in bank]))
            runs[v] = (ns, hs, d, cpu / max(len(d), 1), cpu_pile, layers)
        picks = statistics.length_picks(piles, replicates, seed, length)
        stats = {v: paired_statistics(r[2], length, picks, replicates, seed, model, window) for v, r in runs.items()}
        ref_n, ref_h, ref_d = runs[reference][:3]
        for v, (ns, hs, d, per_discharge, cpu_pile, layers) in runs.items():
            base = {
                "stationary_window": v,
                "L": length,
                "piles": piles,
                "layers": layers,
                "cpu_s_per_pile": cpu_pile,
                "cpu_s_per_discharge": per_discharge,
                "unstable": "",
            }
            rows += paired_bank_and_discharge_rows(
                base, ns, hs, ref_n, ref_h, picks, stats[v], stats[reference], d, ref_d, v == reference
            )
    return pd.DataFrame(rows)


def rain_stop_summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per window and L: the counts of a time step's verdict (observables compared, how many differ
    at 95 % each and by chance, how many family-wise, consistent), the layers rained, the CPU per
    pile; and per window over every L (L = "all")."""
    out = []
    for (v, length), g in table.groupby(["stationary_window", "L"]):
        out.append(_summary_row(v, length, g))
    for v, g in table.groupby("stationary_window"):
        out.append(_summary_row(v, "all", g))
    summary = pd.DataFrame(out).sort_values(["stationary_window", "L"], ascending=[False, True], key=_order)
    return summary.reset_index(drop=True)


def _order(column: pd.Series) -> pd.Series:
    return column.map(lambda x: np.inf if x == "all" else x) if column.name == "L" else column


def _summary_row(v, length, g: pd.DataFrame) -> dict:
    per_l = g.groupby("L").first()
    return {
        "stationary_window": int(v),
        "L": length,
        **difference_counts(g),
        "layers": float(per_l["layers"].mean()),
        "cpu_s_per_pile": float(per_l["cpu_s_per_pile"].mean()),
    }
