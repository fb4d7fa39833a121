"""The deposition's own steps: the relaxation after one rain, and independent rains, at each trial step,
their banks discharged at every width against the finest."""

from __future__ import annotations

import dataclasses
import time

import numpy as np
import pandas as pd

from ...analysis import fits, statistics
from ...deposition import DepositionProtocol, deposit
from ...discharge import DischargeProtocol
from ...errors import StabilityError
from ...params import Params
from ..compare import (
    discharge_bank,
    paired_statistics,
)
from .paired import paired_bank_and_discharge_rows, paired_bank_rows


def relaxation_dt_observables(
    piles_per_length: dict[float, int],
    relax_dt_safeties,
    seed: int = 1,
    replicates: int = 200,
    params: Params | None = None,
    protocol: DepositionProtocol | None = None,
    widths=None,
    discharge_protocol: DischargeProtocol | None = None,
) -> pd.DataFrame:
    """The bank relaxation's own time step: the same rain (bit-identical up to its end), relaxed at
    every ``relax_dt_safety``, against the finest. Observables of a bank: N, and the centre height
    h/L of the pile (its mean and spread over piles: the clogged side of Figs 3-4 is made of it);
    with ``widths``, each bank is also discharged at every width (``discharge_protocol``) and every
    observable of the discharge study is compared as well (the bank's own h then named
    ``bank_mean_h_over_L``, ``bank_sigma_h_over_L``): a bank's N and h can agree while its packing
    clogs differently. Paired like :func:`discharge_dt_observables`; ``cpu_s_per_pile`` is the CPU
    of one deposition."""
    return _deposition_dt_observables(
        "relax_dt_safety",
        piles_per_length,
        relax_dt_safeties,
        seed,
        replicates,
        params,
        protocol,
        widths,
        discharge_protocol,
    )


def rain_dt_observables(
    piles_per_length: dict[float, int],
    rain_dt_safeties,
    seed: int = 1,
    replicates: int = 200,
    params: Params | None = None,
    protocol: DepositionProtocol | None = None,
    widths=None,
    discharge_protocol: DischargeProtocol | None = None,
) -> pd.DataFrame:
    """The rain's own time step (the relaxation at its own default): the observables of
    :func:`relaxation_dt_observables`. The rains at two steps are different piles (the impacts are
    chaotic), so the samples are independent; drawing the same pile indices in both only pairs
    the bootstrap replicates, whose differences then have the spread of two independent means."""
    return _deposition_dt_observables(
        "rain_dt_safety",
        piles_per_length,
        rain_dt_safeties,
        seed,
        replicates,
        params,
        protocol,
        widths,
        discharge_protocol,
    )


def _deposition_dt_observables(
    field: str, piles_per_length, dt_safeties, seed: int, replicates: int, params, protocol, widths, discharge_protocol
) -> pd.DataFrame:
    from ...discharge import centre_height

    params = params or Params()
    protocol = protocol or DepositionProtocol()
    discharge_protocol = discharge_protocol or DischargeProtocol()
    steps = sorted(dt_safeties)
    rows = []
    for length, piles in piles_per_length.items():
        length = float(length)
        per = {}
        for s in steps:
            proto = dataclasses.replace(protocol, **{field: s})
            t0 = time.process_time()
            bank = []
            error = ""
            try:
                bank = [deposit(length, seed, params, proto, pile_id=k) for k in range(piles)]
            except StabilityError as exc:
                error = str(exc)[:200]
            cpu = (time.process_time() - t0) / piles
            ns = np.array([p.n for p in bank], float)
            hs = np.array([centre_height(p.grains["x"], p.grains["y"], p.grains["d"]) / length for p in bank])
            d, cpu_dis = pd.DataFrame(), 0.0
            if widths is not None and not error:
                d, cpu_dis, error = discharge_bank(bank, widths, None, discharge_protocol)
            per[s] = (ns, hs, d, cpu, cpu_dis / max(len(d), 1), error)
        picks = statistics.length_picks(piles, replicates, seed, length)
        ref_n, ref_h, ref_d = per[steps[0]][:3]
        stats = {}
        if widths is not None:
            stats = {
                s: paired_statistics(r[2], length, picks, replicates, seed, fits.PEAK_MODEL, fits.PEAK_WINDOW)
                for s, r in per.items()
                if s == steps[0] or not (r[5] or len(r[2]) != len(ref_d))
            }
        for s in steps:
            ns, hs, d, cpu, per_discharge, error = per[s]
            base = {
                "dt_safety": s,
                "dt": params.replace(dt_safety=s).time_step(),
                "L": length,
                "piles": piles,
                "cpu_s_per_pile": cpu,
                "unstable": error,
            }
            if widths is not None:
                base["cpu_s_per_discharge"] = per_discharge
            if error or (widths is not None and len(d) != len(ref_d)):
                rows.append(
                    {
                        **base,
                        "observable": "stable",
                        "value": 0.0,
                        "reference": 1.0,
                        "z": np.nan,
                        "indistinguishable": False,
                    }
                )
                continue
            if widths is None:
                rows += paired_bank_rows(base, ns, hs, ref_n, ref_h, picks, s == steps[0])
            else:
                rows += paired_bank_and_discharge_rows(
                    base, ns, hs, ref_n, ref_h, picks, stats[s], stats[steps[0]], d, ref_d, s == steps[0]
                )
    return pd.DataFrame(rows)
