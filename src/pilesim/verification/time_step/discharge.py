"""The discharge's own step: one bank, each discharge at every trial step against the finest."""

from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from ...analysis import fits, statistics
from ...deposition import deposit
from ...discharge import DischargeProtocol
from ...params import Params
from ..compare import (
    discharge_bank,
    paired_statistics,
)
from .paired import paired_discharge_rows


def discharge_dt_observables(
    piles_per_length: dict[float, int],
    widths,
    dt_safeties,
    seed: int = 1,
    replicates: int = 200,
    protocol: DischargeProtocol | None = None,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
    bank_params: Params | None = None,
) -> pd.DataFrame:
    """The discharge's own time step: one bank per L (deposited with ``bank_params``), discharged at
    every ``dt_safety`` (``DischargeProtocol.dt_safety``), each observable compared with the finest step.

    The same piles are discharged at every step, so the comparison is paired and the stricter for it:
    <h>/L, sigma_h/L and w_c differ from the reference by z = difference / spread of the paired
    bootstrap differences (the same piles drawn in every replicate); F(s) by a two-sample KS test;
    ``identical_s`` is the share of (pile, w) with exactly the reference's s."""
    protocol = protocol or DischargeProtocol()
    bank_params = bank_params or Params()
    dt_safeties = sorted(dt_safeties)
    rows = []
    for length, piles in piles_per_length.items():
        length = float(length)
        bank = [deposit(length, seed, bank_params, pile_id=k) for k in range(piles)]
        runs = {}
        for s in dt_safeties:
            d, cpu, error = discharge_bank(bank, widths, None, dataclasses.replace(protocol, dt_safety=s))
            runs[s] = (d, cpu / max(len(d), 1), error)
        ref_d = runs[dt_safeties[0]][0]
        picks = statistics.length_picks(piles, replicates, seed, length)
        # each step's statistics once, the reference's included (the same piles drawn in every replicate)
        stats = {
            s: paired_statistics(d, length, picks, replicates, seed, model, window)
            for s, (d, _, error) in runs.items()
            if s == dt_safeties[0] or not (error or d.empty or len(d) != len(ref_d))
        }
        for s in dt_safeties:
            d, cpu, error = runs[s]
            base = {
                "dt_safety": s,
                "dt": bank_params.replace(dt_safety=s).time_step(),
                "L": length,
                "piles": piles,
                "cpu_s_per_discharge": cpu,
                "unstable": error,
            }
            if error or d.empty or len(d) != len(ref_d):
                rows.append(
                    {
                        **base,
                        "observable": "stable",
                        "w": np.nan,
                        "value": 0.0,
                        "reference": 1.0,
                        "z": np.nan,
                        "ks_p": np.nan,
                        "indistinguishable": False,
                    }
                )
                continue
            rows += paired_discharge_rows(base, stats[s], stats[dt_safeties[0]], d, ref_d, s == dt_safeties[0])
    return pd.DataFrame(rows)
