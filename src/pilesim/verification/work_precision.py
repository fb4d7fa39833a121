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


def work_precision(
    fractions=(1 / 5, 1 / 10, 1 / 20, 1 / 50, 1 / 100),
    skins=(0.1, 0.2, 0.3, 0.5, 0.8),
    threshold_scales=(100.0, 10.0, 1.0, 0.1, 0.01),
) -> pd.DataFrame:
    """Error against the analytic answer and the wall time it cost, one row per (knob, value, observable)."""
    rows = []
    collision(Params(mu=0.0, gravity=0.0))  # warm-up: compile time is no part of any figure
    zeta = 0.3
    e_exact = restitution(zeta)
    for frac in fractions:
        base = Params(damping_ratio=zeta, mu=0.0, kt=0.0, gravity=0.0)
        t_c = pair_contact_time(base)
        p = base.replace(dt=t_c * frac)
        e, tc, wall, _ = collision(p)
        tc_exact = contact_time(0.5 * MASS_D1, p.kn, zeta)
        rows.append(
            {
                "knob": "dt",
                "value": t_c * frac,
                "dt_over_tc": frac,
                "observable": "restitution",
                "error": abs(e - e_exact) / e_exact,
                "wall_s": wall,
            }
        )
        rows.append(
            {
                "knob": "dt",
                "value": t_c * frac,
                "dt_over_tc": frac,
                "observable": "contact_time",
                "error": abs(tc - tc_exact) / tc_exact,
                "wall_s": wall,
            }
        )
        try:
            ratio, wall = rolling(Params(dt=t_c * frac))
            rows.append(
                {
                    "knob": "dt",
                    "value": t_c * frac,
                    "dt_over_tc": frac,
                    "observable": "rolling_speed",
                    "error": abs(ratio - ROLLING_SPEED_RATIO) / ROLLING_SPEED_RATIO,
                    "wall_s": wall,
                }
            )
        except StabilityError:
            rows.append(
                {
                    "knob": "dt",
                    "value": t_c * frac,
                    "dt_over_tc": frac,
                    "observable": "rolling_speed",
                    "error": np.nan,
                    "wall_s": np.nan,
                }
            )
        drift, wall = gas_energy_drift(Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, dt=t_c * frac))
        rows.append(
            {
                "knob": "dt",
                "value": t_c * frac,
                "dt_over_tc": frac,
                "observable": "gas_energy",
                "error": drift,
                "wall_s": wall,
            }
        )
    for skin in skins:
        p = Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, skin=skin)
        drift, wall = gas_energy_drift(p.replace(dt=pair_contact_time(p) / 20), duration=3.0, sample_every=20)
        rows.append(
            {
                "knob": "skin",
                "value": skin,
                "dt_over_tc": 1 / 20,
                "observable": "gas_energy",
                "error": drift,
                "wall_s": wall,
            }
        )
    base = EquilibriumCriteria()
    for scale in threshold_scales:
        force, weight, wall = relaxed_heap(base.scaled(scale))
        for obs, err in (("residual_force", force), ("floor_load", weight)):
            rows.append(
                {
                    "knob": "equilibrium_thresholds",
                    "value": scale,
                    "dt_over_tc": np.nan,
                    "observable": obs,
                    "error": err,
                    "wall_s": wall,
                }
            )
    return pd.DataFrame(rows)
