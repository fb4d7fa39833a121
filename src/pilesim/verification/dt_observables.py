"""The time step chosen by what the figures show.

For each ``dt_safety`` (the step as a fraction of the stability bound), a bank of piles per L and
its discharges at every width, and every observable a figure uses: N(L); <h>/L and sigma_h/L at
each w; F(s) at each w; w_c(L) with its bootstrap interval. Each is compared with the finest step
(the reference) in units of the combined error (z), F(s) by a two-sample Kolmogorov-Smirnov test.
Piles run at different steps are different piles (the dynamics is chaotic), so the two samples are
independent and the tests apply. A step at which a scene becomes unstable is recorded as such.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pandas as pd
from scipy.stats import ks_2samp

from ..analysis import fits, statistics
from ..deposition import deposit
from ..discharge import DischargeProtocol, discharge
from ..errors import StabilityError
from ..params import Params

Z95 = 1.959964


def _run(dt_safety: float, length: float, piles: int, widths, seed: int, protocol: DischargeProtocol):
    """(discharge rows, N per pile, CPU s of the deposits, CPU s of the discharges, error or '')."""
    params = Params(dt_safety=dt_safety)
    rows, ns = [], []
    t0 = time.process_time()
    try:
        bank = [deposit(float(length), seed, params, pile_id=k) for k in range(piles)]
    except StabilityError as exc:
        return pd.DataFrame(), [], time.process_time() - t0, 0.0, str(exc)[:200]
    cpu_deposit = time.process_time() - t0
    ns = [p.n for p in bank]
    t0 = time.process_time()
    try:
        for p in bank:
            for w in widths:
                rows.append(discharge(p, float(w), params, protocol).row())
    except StabilityError as exc:
        return pd.DataFrame(rows), ns, cpu_deposit, time.process_time() - t0, str(exc)[:200]
    return pd.DataFrame(rows), ns, cpu_deposit, time.process_time() - t0, ""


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
    table, reps = statistics.height_statistics(d, replicates, 0.95, seed)
    length = float(d["L"].iloc[0])
    _, _, h = statistics.height_matrix(d, length)
    picks = statistics.bootstrap_pile_ids(np.arange(h.shape[0]), replicates, seed + 1)
    mean_se = np.nanstd(np.nanmean(h[picks], axis=1), axis=0, ddof=1)
    for k, row in enumerate(table.sort_values("w").itertuples()):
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
    t = table.sort_values("w")
    c = fits.critical_width(t["w"], t["sigma_h_over_L"], t["sigma_se"], reps[length], model, window)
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
            per_discharge = cpu_dis / max(len(d), 1)
            obs = _observables(d, ns, replicates, seed, model, window) if ns else []
            if s == dt_safeties[0]:
                reference[float(length)] = {(o["observable"], o["w"] if np.isfinite(o["w"]) else None): o for o in obs}
            ref = reference.get(float(length), {})
            for o in obs:
                r = ref.get((o["observable"], o["w"] if np.isfinite(o["w"]) else None))
                z = p = np.nan
                if r is not None and o["sample"] is not None:
                    p = float(ks_2samp(o["sample"], r["sample"]).pvalue) if s != dt_safeties[0] else 1.0
                    same = p > 0.05
                elif r is not None:
                    err = (
                        math.hypot(o["error"], r["error"])
                        if np.isfinite(o["error"]) and np.isfinite(r["error"])
                        else np.nan
                    )
                    if s == dt_safeties[0]:
                        z = 0.0
                    elif not np.isfinite(o["value"]) and not np.isfinite(r["value"]):
                        z = 0.0  # neither has it (no peak fitted at this size): no difference to detect
                    elif err > 0:
                        z = (o["value"] - r["value"]) / err
                    elif o["value"] == r["value"]:
                        z = 0.0  # both exact (e.g. every pile drained: h = 0 at this w)
                    same = bool(np.isfinite(z) and abs(z) < Z95)
                else:
                    same = False
                rows.append(
                    {
                        "dt_safety": s,
                        "dt": Params(dt_safety=s).time_step(),
                        "L": float(length),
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
                        "cpu_s_per_discharge": per_discharge,
                        "cpu_s_deposit_per_pile": cpu_dep / max(len(ns), 1),
                        "unstable": error,
                    }
                )
            if error:
                rows.append(
                    {
                        "dt_safety": s,
                        "dt": Params(dt_safety=s).time_step(),
                        "L": float(length),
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
                        "unstable": error,
                    }
                )
    return pd.DataFrame(rows)


def verdict(table: pd.DataFrame) -> pd.DataFrame:
    """Per dt_safety: observables compared, how many differ at 95 %, how many would by chance
    (5 % of them, and the 95 % upper bound of that count), whether any run was unstable, CPU per discharge."""
    from scipy.stats import binom

    out = []
    for s, g in table.groupby("dt_safety"):
        compared = g[g["observable"] != "stable"]
        n = len(compared)
        differ = int((~compared["indistinguishable"]).sum())
        out.append(
            {
                "dt_safety": s,
                "dt": float(g["dt"].iloc[0]),
                "observables": n,
                "differ": differ,
                "differ_by_chance_95": int(binom.ppf(0.95, n, 0.05)) if n else 0,
                "unstable": bool((g["unstable"] != "").any()),
                "cpu_s_per_discharge": float(compared.groupby("L")["cpu_s_per_discharge"].first().mean())
                if n
                else np.nan,
            }
        )
    return pd.DataFrame(out)
