"""The time step chosen by what the figures show.

For each ``dt_safety`` (the step as a fraction of the stability bound), a bank of piles per L and
its discharges at every width, and every observable a figure uses: N(L); <h>/L and sigma_h/L at
each w; F(s) at each w; w_c(L) with its bootstrap interval. Each is compared with the finest step
(the reference) in units of the combined error (z), F(s) by a two-sample Kolmogorov-Smirnov test.
Piles run at different steps are different piles (the dynamics is chaotic), so the two samples are
independent and the tests apply. A step at which a scene becomes unstable is recorded as such.
"""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np
import pandas as pd
from scipy.stats import ks_2samp

from ..analysis import fits, statistics
from ..deposition import DepositionProtocol, deposit
from ..discharge import DischargeProtocol
from ..errors import StabilityError
from ..params import Params
from .compare import (
    HEIGHT_RESOLUTION,
    Z95,
    deviation,
    discharge_bank,
    paired_statistics,
    paired_z,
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
            rows += _paired_discharge_rows(base, stats[s], stats[dt_safeties[0]], d, ref_d, s == dt_safeties[0])
    return pd.DataFrame(rows)


def _paired_discharge_rows(base: dict, stats, ref_stats, d: pd.DataFrame, ref_d: pd.DataFrame, is_reference: bool):
    """The discharge observables of one setting against the reference's, on the same piles
    (:func:`paired_statistics` of each): <h>/L, sigma_h/L and w_c by the paired bootstrap z,
    F(s) by a two-sample KS test with the share of identical s."""
    table, reps, mean_b, c = stats
    ref_table, ref_reps, ref_mean_b, ref_c = ref_stats
    resolution = HEIGHT_RESOLUTION / base["L"]
    ref_s = ref_d.set_index(["pile_id", "w"])["avalanche_size"]
    rows = []
    for k, (row, ref) in enumerate(zip(table.itertuples(), ref_table.itertuples())):
        for name, value, ref_value, rep, ref_rep in (
            ("mean_h_over_L", row.mean_h_over_L, ref.mean_h_over_L, mean_b[:, k], ref_mean_b[:, k]),
            ("sigma_h_over_L", row.sigma_h_over_L, ref.sigma_h_over_L, reps[:, k], ref_reps[:, k]),
        ):
            z = paired_z(rep, ref_rep, value, ref_value, resolution)
            rows.append(
                {
                    **base,
                    "observable": name,
                    "w": row.w,
                    "value": value,
                    "reference": ref_value,
                    "z": z,
                    "ks_p": np.nan,
                    "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
                }
            )
    sizes = d.set_index(["pile_id", "w"])["avalanche_size"]
    for w in sorted(d["w"].unique()):
        a = sizes.xs(w, level="w")
        b = ref_s.xs(w, level="w")
        p = 1.0 if is_reference else float(ks_2samp(a.to_numpy(), b.to_numpy()).pvalue)
        rows.append(
            {
                **base,
                "observable": "F(s)",
                "w": float(w),
                "value": float(a.mean()),
                "reference": float(b.mean()),
                "z": np.nan,
                "ks_p": p,
                "identical_s": float(np.mean(a.to_numpy() == b.loc[a.index].to_numpy())),
                "indistinguishable": p > 0.05,
            }
        )
    # the fits themselves, flagged or not: a flag says the sample does not locate the peak
    # well, which the paired bootstrap spread already carries
    value = c.fit.centre if c.fit.ok else np.nan
    ref_value = ref_c.fit.centre if ref_c.fit.ok else np.nan
    z = paired_z(c.centres, ref_c.centres, value, ref_value)
    rows.append(
        {
            **base,
            "observable": "w_c",
            "w": np.nan,
            "value": value,
            "reference": ref_value,
            "z": z,
            "ks_p": np.nan,
            "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
        }
    )
    return rows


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


#: with discharges compared too, the bank's own observables are named apart from <h>/L and sigma_h/L at each w
BANK_NAMES = {"mean_h_over_L": "bank_mean_h_over_L", "sigma_h_over_L": "bank_sigma_h_over_L"}


def _deposition_dt_observables(
    field: str, piles_per_length, dt_safeties, seed: int, replicates: int, params, protocol, widths, discharge_protocol
) -> pd.DataFrame:
    from ..discharge import centre_height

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
                rows += _paired_bank_rows(base, ns, hs, ref_n, ref_h, picks, s == steps[0])
            else:
                rows += paired_bank_and_discharge_rows(
                    base, ns, hs, ref_n, ref_h, picks, stats[s], stats[steps[0]], d, ref_d, s == steps[0]
                )
    return pd.DataFrame(rows)


def paired_bank_and_discharge_rows(
    base: dict, ns, hs, ref_n, ref_h, picks, stats, ref_stats, d, ref_d, is_reference: bool
) -> list[dict]:
    """A bank and its discharges against the reference bank and its discharges: the bank's rows
    (:func:`_paired_bank_rows`, its own h named apart by ``BANK_NAMES``), then the discharge rows
    (:func:`_paired_discharge_rows`)."""
    rows = _paired_bank_rows(base, ns, hs, ref_n, ref_h, picks, is_reference)
    for r in rows:
        r["observable"] = BANK_NAMES.get(r["observable"], r["observable"])
        r["w"] = np.nan
    return rows + _paired_discharge_rows(base, stats, ref_stats, d, ref_d, is_reference)


def _paired_bank_rows(base: dict, ns, hs, ref_n, ref_h, picks, is_reference: bool) -> list[dict]:
    """The observables of a bank against the reference bank's, the same pile ids drawn in both:
    N and the centre height h/L (mean, spread) by the paired bootstrap z, F(N) by a KS test."""
    resolution = HEIGHT_RESOLUTION / base["L"]
    rows = []
    for name, a, b, res in (
        ("N", ns, ref_n, 0.0),
        ("mean_h_over_L", hs, ref_h, resolution),
    ):
        z = paired_z(a[picks].mean(axis=1), b[picks].mean(axis=1), float(a.mean()), float(b.mean()), res)
        rows.append(
            {
                **base,
                "observable": name,
                "value": float(a.mean()),
                "reference": float(b.mean()),
                "z": z,
                "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
            }
        )
    a_sd, b_sd = hs[picks].std(axis=1, ddof=1), ref_h[picks].std(axis=1, ddof=1)
    z = paired_z(a_sd, b_sd, float(hs.std(ddof=1)), float(ref_h.std(ddof=1)), resolution)
    rows.append(
        {
            **base,
            "observable": "sigma_h_over_L",
            "value": float(hs.std(ddof=1)),
            "reference": float(ref_h.std(ddof=1)),
            "z": z,
            "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
        }
    )
    p = 1.0 if is_reference else float(ks_2samp(ns, ref_n).pvalue)
    rows.append(
        {
            **base,
            "observable": "F(N)",
            "value": float(np.median(ns)),
            "reference": float(np.median(ref_n)),
            "z": np.nan,
            "ks_p": p,
            "indistinguishable": p > 0.05,
        }
    )
    return rows
