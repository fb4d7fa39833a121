"""Every stage at one step: the time-step study of every observable a figure uses, and the chosen
defaults (each stage at its own step) against every stage at the finest step."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pandas as pd
from scipy.stats import ks_2samp

from ...analysis import fits, statistics
from ...deposition import DepositionProtocol, deposit
from ...discharge import DischargeProtocol
from ...errors import StabilityError
from ...params import Params
from ..compare import (
    Z95,
    deviation,
    discharge_bank,
)


def _run(dt_safety: float, length: float, piles: int, widths, seed: int, protocol: DischargeProtocol):
    """Every stage at ``dt_safety``: the relaxation and the discharges follow the Params, not their own defaults."""
    params = Params(dt_safety=dt_safety)
    rain = DepositionProtocol(relax_dt_safety=None, rain_dt_safety=None)
    return _bank_run(length, piles, widths, seed, params, rain, dataclasses.replace(protocol, dt_safety=None), params)


def _bank_run(length, piles, widths, seed, params, deposition, protocol, discharge_params):
    """A bank of ``piles`` at L and its discharges at every width (``discharge_params`` None: each
    pile's own): (discharge rows, N per pile, CPU s of the deposits, CPU s of the discharges, error or '')."""
    t0 = time.process_time()
    try:
        bank = [deposit(float(length), seed, params, deposition, pile_id=k) for k in range(piles)]
    except StabilityError as exc:
        return pd.DataFrame(), [], time.process_time() - t0, 0.0, str(exc)[:200]
    cpu_deposit = time.process_time() - t0
    rows, cpu_discharge, error = discharge_bank(bank, widths, discharge_params, protocol)
    return rows, [p.n for p in bank], cpu_deposit, cpu_discharge, error


def _observables(d: pd.DataFrame, ns, replicates: int, seed: int, model: str, window) -> list[dict]:
    """Every observable of one (dt, L) with its error; F(s) keeps its sample for the KS test."""
    out = [
        {
            "observable": "N",
            "w": np.nan,
            "value": float(np.mean(ns)),
            "error": float(np.std(ns, ddof=1) / math.sqrt(len(ns))) if len(ns) > 1 else np.nan,
            "sample": None,
        }
    ]
    if d.empty:
        return out
    length = float(d["L"].iloc[0])
    table, _, c = statistics.critical_width_of(d, length, replicates, seed, model, window)
    _, _, h = statistics.height_matrix(d, length)
    picks = statistics.bootstrap_pile_ids(np.arange(h.shape[0]), replicates, seed + 1)
    mean_se = np.nanstd(np.nanmean(h[picks], axis=1), axis=0, ddof=1)
    for k, row in enumerate(table.itertuples()):
        out.append(
            {"observable": "mean_h_over_L", "w": row.w, "value": row.mean_h_over_L, "error": mean_se[k], "sample": None}
        )
        out.append(
            {
                "observable": "sigma_h_over_L",
                "w": row.w,
                "value": row.sigma_h_over_L,
                "error": row.sigma_se,
                "sample": None,
            }
        )
    for w, g in d.groupby("w"):
        sizes = g["avalanche_size"].to_numpy()
        out.append(
            {"observable": "F(s)", "w": float(w), "value": float(sizes.mean()), "error": np.nan, "sample": sizes}
        )
    out.append(
        {"observable": "w_c", "w": np.nan, "value": c.fit.centre if c.ok else np.nan, "error": c.se, "sample": None}
    )
    return out


def dt_observables(
    piles_per_length: dict[float, int],
    widths,
    dt_safeties,
    seed: int = 1,
    replicates: int = 200,
    protocol: DischargeProtocol | None = None,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
) -> pd.DataFrame:
    """One row per (dt_safety, L, observable, w): value, error, the reference's, the deviation
    (z, or the KS p-value for F(s)), whether it is indistinguishable at 95 %, CPU per discharge."""
    protocol = protocol or DischargeProtocol()
    dt_safeties = sorted(dt_safeties)
    rows = []
    reference: dict = {}
    for s in dt_safeties:
        for length, piles in piles_per_length.items():
            d, ns, cpu_dep, cpu_dis, error = _run(s, length, piles, widths, seed, protocol)
            obs = _observables(d, ns, replicates, seed, model, window) if ns else []
            if s == dt_safeties[0]:
                reference[float(length)] = _keyed(obs)
            base = {"dt_safety": s, "dt": Params(dt_safety=s).time_step(), "L": float(length), "unstable": error}
            rows += _compared(obs, reference.get(float(length), {}), s == dt_safeties[0], base, ns, d, cpu_dep, cpu_dis)
            if error:
                rows.append(_unstable_row(base, ns, cpu_dis / max(len(d), 1)))
    return pd.DataFrame(rows)


def defaults_dt_observables(
    piles_per_length: dict[float, int],
    widths,
    reference_safety: float = 0.04,
    seed: int = 1,
    replicates: int = 200,
    params: Params | None = None,
    deposition: DepositionProtocol | None = None,
    protocol: DischargeProtocol | None = None,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
) -> pd.DataFrame:
    """The chosen defaults, every stage at its own step, against every stage at ``reference_safety``
    (the all-stage study's reference, the same piles): the observables of :func:`dt_observables`,
    with ``setting`` naming the run ("reference" or "defaults") and the steps of its stages."""
    params = params or Params()
    deposition = deposition or DepositionProtocol()
    protocol = protocol or DischargeProtocol()
    steps = {
        "rain": deposition.rain_dt_safety or params.dt_safety,
        "relaxation": deposition.relax_dt_safety or params.dt_safety,
        "discharge": protocol.dt_safety or params.dt_safety,
    }
    rows = []
    for length, piles in piles_per_length.items():
        length = float(length)
        runs = {
            "reference": (
                _run(reference_safety, length, piles, widths, seed, protocol),
                {k: reference_safety for k in steps},
            ),
            "defaults": (_bank_run(length, piles, widths, seed, params, deposition, protocol, None), steps),
        }
        reference: dict = {}
        for setting, ((dd, ns, dep_s, dis_s, err), stage_steps) in runs.items():
            obs = _observables(dd, ns, replicates, seed, model, window) if ns else []
            if setting == "reference":
                reference = _keyed(obs)
            base = {
                "setting": setting,
                "rain_dt_safety": stage_steps["rain"],
                "relax_dt_safety": stage_steps["relaxation"],
                "discharge_dt_safety": stage_steps["discharge"],
                "L": length,
                "unstable": err,
            }
            rows += _compared(obs, reference, setting == "reference", base, ns, dd, dep_s, dis_s)
            if err:
                rows.append(_unstable_row(base, ns, dis_s / max(len(dd), 1)))
    return pd.DataFrame(rows)


def _keyed(obs: list[dict]) -> dict:
    return {(o["observable"], o["w"] if np.isfinite(o["w"]) else None): o for o in obs}


def _compared(obs, ref: dict, is_reference: bool, base: dict, ns, d, cpu_dep: float, cpu_dis: float) -> list[dict]:
    """The rows of one run's observables against the reference's (independent samples): z from the
    two errors, F(s) by a two-sample KS test."""
    rows = []
    for o in obs:
        r = ref.get((o["observable"], o["w"] if np.isfinite(o["w"]) else None))
        z = p = np.nan
        if r is not None and o["sample"] is not None:
            p = float(ks_2samp(o["sample"], r["sample"]).pvalue) if not is_reference else 1.0
            same = p > 0.05
        elif r is not None:
            z = 0.0 if is_reference else deviation(o["value"], o["error"], r["value"], r["error"])
            same = bool(np.isfinite(z) and abs(z) < Z95)
        else:
            same = False
        rows.append(
            {
                **base,
                "observable": o["observable"],
                "w": o["w"],
                "value": o["value"],
                "error": o["error"],
                "reference": r["value"] if r else np.nan,
                "reference_error": r["error"] if r else np.nan,
                "z": z,
                "ks_p": p,
                "indistinguishable": bool(same),
                "piles": len(ns),
                "cpu_s_per_discharge": cpu_dis / max(len(d), 1),
                "cpu_s_deposit_per_pile": cpu_dep / max(len(ns), 1),
            }
        )
    return rows


def _unstable_row(base: dict, ns, per_discharge: float) -> dict:
    return {
        **base,
        "observable": "stable",
        "w": np.nan,
        "value": 0.0,
        "error": np.nan,
        "reference": 1.0,
        "reference_error": np.nan,
        "z": np.nan,
        "ks_p": np.nan,
        "indistinguishable": False,
        "piles": len(ns),
        "cpu_s_per_discharge": per_discharge,
        "cpu_s_deposit_per_pile": np.nan,
    }
