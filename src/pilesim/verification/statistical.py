"""Statistical accuracy: what the paper's observables do when a numerical knob moves,
and what more piles buy (the bootstrap error of w_c against CPU)."""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from ..analysis import fits, statistics
from ..deposition import deposit
from ..discharge import DISCHARGE_EQUILIBRIUM, DischargeProtocol, discharge
from ..params import Params


def _settings(dt_safeties, threshold_scales):
    out = [("dt_safety", s, Params(dt_safety=s), DISCHARGE_EQUILIBRIUM) for s in dt_safeties]
    for scale in threshold_scales:
        out.append(("discharge_thresholds", scale, Params(), DISCHARGE_EQUILIBRIUM.scaled(scale)))
    return out


def _mean_ci(values, rng, replicates=500, confidence=0.95):
    values = np.asarray(values, float)
    if values.size < 2:
        return float(values.mean()) if values.size else np.nan, np.nan, np.nan
    boot = rng.choice(values, (replicates, values.size)).mean(1)
    a = 0.5 * (1 - confidence)
    return float(values.mean()), float(np.quantile(boot, a)), float(np.quantile(boot, 1 - a))


def statistical_accuracy(
    length: float, piles: int, widths, seed: int = 1, dt_safeties=(0.02, 0.04, 0.08, 0.12), threshold_scales=(0.1, 10.0)
) -> pd.DataFrame:
    """N(L) and <h>/L at ``widths`` for several dt and discharge thresholds, with 95 % CIs and CPU cost.

    The finest dt_safety is the reference the others are compared with."""
    rows = []
    rng = np.random.default_rng(seed)
    for knob, value, params, eq in _settings(dt_safeties, threshold_scales):
        t0 = time.process_time()
        bank = [deposit(length, seed, params, pile_id=k) for k in range(piles)]
        cpu_deposit = time.process_time() - t0
        n_mean, n_lo, n_hi = _mean_ci([p.n for p in bank], rng)
        rows.append(
            {
                "knob": knob,
                "value": value,
                "observable": "N",
                "w": np.nan,
                "mean": n_mean,
                "lo": n_lo,
                "hi": n_hi,
                "cpu_s": cpu_deposit,
                "dt": params.time_step(),
            }
        )
        for w in widths:
            t0 = time.process_time()
            hs = [
                discharge(p, w, params, DischargeProtocol(equilibrium=eq, detect_arch=False)).centre_height_over_length
                for p in bank
            ]
            m, lo, hi = _mean_ci(hs, rng)
            rows.append(
                {
                    "knob": knob,
                    "value": value,
                    "observable": "h_over_L",
                    "w": w,
                    "mean": m,
                    "lo": lo,
                    "hi": hi,
                    "cpu_s": time.process_time() - t0,
                    "dt": params.time_step(),
                }
            )
    return pd.DataFrame(rows)


def critical_width_vs_piles(
    discharges: pd.DataFrame,
    deposit_times: pd.DataFrame,
    discharge_times: pd.DataFrame,
    fractions=(0.25, 0.5, 1.0),
    replicates: int = 200,
    model: str = fits.PEAK_MODEL,
    window: float | None = fits.PEAK_WINDOW,
    seed: int = 0,
) -> pd.DataFrame:
    """Error of w_c(L) (its bootstrap's, widened as every w_c of the package) and of w_c(inf) with the
    first n piles of each L, against the CPU they cost (the wall times of the timing tables: per bank
    pile and per discharge)."""
    rows = []
    lengths = sorted(discharges["L"].unique())
    for frac in fractions:
        reps_by_length, wc, se, cpu = {}, [], [], 0.0
        for length in lengths:
            d = discharges[discharges["L"] == length]
            ids = np.sort(d["pile_id"].unique())
            keep = ids[: max(2, int(round(frac * ids.size)))]
            sub = d[d["pile_id"].isin(keep)]
            b = deposit_times[(deposit_times["L"] == length) & deposit_times["pile_id"].isin(keep)]
            t_sub = discharge_times[(discharge_times["L"] == length) & discharge_times["pile_id"].isin(keep)]
            cpu += float(b["wall_s"].sum() + t_sub["wall_s"].sum())
            _, _, c = statistics.critical_width_of(sub, length, replicates, seed, model, window)
            centre = c.fit.centre if c.fit.ok else np.nan
            rows.append(
                {
                    "fraction": frac,
                    "piles": keep.size,
                    "L": float(length),
                    "quantity": "w_c(L)",
                    "value": centre,
                    "se": c.se,
                    "cpu_s": np.nan,
                }
            )
            reps_by_length[float(length)] = c.centres
            wc.append(centre)
            se.append(c.se)
        ok = np.isfinite(wc) & np.isfinite(se)
        value = err_inf = np.nan
        if ok.sum() >= 2:
            use = [length for length, good in zip(lengths, ok) if good]
            fit, lo, hi = fits.extrapolate_critical_width(
                use, np.asarray(wc)[ok], np.asarray(se)[ok], {float(k): reps_by_length[float(k)] for k in use}
            )
            value, err_inf = fit.intercept, 0.5 * (hi - lo) / 1.96
        rows.append(
            {
                "fraction": frac,
                "piles": np.nan,
                "L": np.inf,
                "quantity": "w_c(inf)",
                "value": value,
                "se": err_inf,
                "cpu_s": cpu,
            }
        )
    return pd.DataFrame(rows)
