"""Work-precision: the error of each analytic scene against the wall time it cost, per numerical knob."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..equilibrium import EquilibriumCriteria
from ..errors import StabilityError
from ..params import Params
from .scenes import (
    MASS_D1,
    ROLLING_SPEED_RATIO,
    collision,
    contact_time,
    gas_energy_drift,
    pair_contact_time,
    relaxed_heap,
    restitution,
    rolling,
)


def _row(knob: str, value: float, dt_over_tc: float, observable: str, error: float, wall_s: float) -> dict:
    return {
        "knob": knob,
        "value": value,
        "dt_over_tc": dt_over_tc,
        "observable": observable,
        "error": error,
        "wall_s": wall_s,
    }


def _time_step_rows(frac: float, zeta: float) -> list[dict]:
    """At dt = ``frac`` t_c: a collision's restitution and contact time, rolling and a gas's energy."""
    base = Params(damping_ratio=zeta, mu=0.0, kt=0.0, gravity=0.0)
    t_c = pair_contact_time(base)
    dt = t_c * frac
    e_exact = restitution(zeta)
    e, tc, wall, _ = collision(base.replace(dt=dt))
    tc_exact = contact_time(0.5 * MASS_D1, base.kn, zeta)
    rows = [
        _row("dt", dt, frac, "restitution", abs(e - e_exact) / e_exact, wall),
        _row("dt", dt, frac, "contact_time", abs(tc - tc_exact) / tc_exact, wall),
    ]
    try:
        ratio, wall = rolling(Params(dt=dt))
        rows.append(_row("dt", dt, frac, "rolling_speed", abs(ratio - ROLLING_SPEED_RATIO) / ROLLING_SPEED_RATIO, wall))
    except StabilityError:
        rows.append(_row("dt", dt, frac, "rolling_speed", np.nan, np.nan))
    drift, wall = gas_energy_drift(Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, dt=dt))
    rows.append(_row("dt", dt, frac, "gas_energy", drift, wall))
    return rows


def work_precision(
    fractions=(1 / 5, 1 / 10, 1 / 20, 1 / 50, 1 / 100),
    skins=(0.1, 0.2, 0.3, 0.5, 0.8),
    threshold_scales=(100.0, 10.0, 1.0, 0.1, 0.01),
) -> pd.DataFrame:
    """Error against the analytic answer and the wall time it cost, one row per (knob, value, observable)."""
    collision(Params(mu=0.0, gravity=0.0))  # warm-up: compile time is no part of any figure
    rows = [row for frac in fractions for row in _time_step_rows(frac, zeta=0.3)]
    for skin in skins:
        p = Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, skin=skin)
        drift, wall = gas_energy_drift(p.replace(dt=pair_contact_time(p) / 20), duration=3.0, sample_every=20)
        rows.append(_row("skin", skin, 1 / 20, "gas_energy", drift, wall))
    for scale in threshold_scales:
        force, weight, wall = relaxed_heap(EquilibriumCriteria().scaled(scale))
        rows.append(_row("equilibrium_thresholds", scale, np.nan, "residual_force", force, wall))
        rows.append(_row("equilibrium_thresholds", scale, np.nan, "floor_load", weight, wall))
    return pd.DataFrame(rows)
