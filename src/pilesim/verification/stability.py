"""Stability: stiff contacts, and the measured stability bound against the derived one."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..deposition import DepositionProtocol, deposit
from ..equilibrium import EquilibriumCriteria
from ..errors import StabilityError
from ..params import Floor, Params
from ..simulation import Simulation
from .scenes import CONFINED_SCENES, STABILITY_SCENES, collision, mechanical_energy, restitution
from .settings import DEFAULTS


def measured_bound(
    params: Params, scene: str, lo_frac: float = 0.5, hi_frac: float = 3.0, iterations: int = 12
) -> float:
    """Largest dt (bisection) at which the scene's mechanical energy does not grow; the explicit-dt refusal is bypassed.

    Near the bound the growth per step is small, so the energy after 10 000
    steps is compared with that after 2 000 (it is conserved or decays when stable).
    In a confined scene (:data:`CONFINED_SCENES`: a grain in a groove) a trial step that
    loses a grain is unstable too: above the bound the grain can be flung out of the box,
    and the scene's energy would then read as decayed. (A heap may shed a grain over the
    sides at a stable step: there only the energy counts.)"""
    derived = params.stability_bound()
    positions, diameters = STABILITY_SCENES[scene]

    def run(dt: float) -> tuple[bool, int]:
        """(energy did not grow, grains left in the box)."""
        sim = Simulation(positions, diameters, params=params.replace(dt=derived * 0.5), floor=Floor(6.0))
        sim.set_time_step(dt, allow_unstable=True)  # built with a legal step, then run at the trial one
        try:
            sim.step(2000)
            early = mechanical_energy(sim)
            sim.step(8000)
        except StabilityError:
            return False, 0
        late = mechanical_energy(sim)
        # energies are measured from the floor (y = 0): positive and O(1)
        return bool(np.isfinite(late) and late <= early + 1e-3 * abs(early) + 1e-9), sim.n

    lo, hi = derived * lo_frac, derived * hi_frac
    if not run(lo)[0]:
        return float("nan")

    def stable(dt: float) -> bool:
        ok, left = run(dt)
        return ok and (left == len(diameters) or scene not in CONFINED_SCENES)

    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return lo


def stability(kns=DEFAULTS.stiff_kn, ratios=DEFAULTS.kt_over_kn) -> pd.DataFrame:
    rows = []
    for kn in kns:
        for ratio in ratios:
            p = Params(kn=kn, kt=ratio * kn)
            derived = p.stability_bound()
            zeta = 0.3
            pc = p.replace(damping_ratio=zeta, mu=0.0, gravity=0.0)
            e = collision(pc)[0]
            e_exact = restitution(zeta)
            pile_ok, pile_n, msg = True, 0, ""
            try:
                pile = deposit(
                    15.0,
                    1,
                    p,
                    DepositionProtocol(min_layers=5, max_layers=10, equilibrium=EquilibriumCriteria(max_time=300.0)),
                )
                pile_n = pile.n
                pile_ok = bool(np.all(np.isfinite(pile.grains.to_numpy())))
            except StabilityError as exc:
                pile_ok, msg = False, str(exc)[:120]
            refused = False
            try:
                Simulation([[0.0, 1.0]], [1.0], params=p.replace(dt=1.01 * derived))
            except StabilityError:
                refused = True
            rows.append(
                {
                    "kn": kn,
                    "kt_over_kn": ratio,
                    "dt_auto": p.time_step(),
                    "bound_derived": derived,
                    "bound_measured_groove": measured_bound(p, "groove"),
                    "bound_measured_heap": measured_bound(p, "heap"),
                    "collision_restitution_error": abs(e - e_exact) / e_exact,
                    "pile_grains": pile_n,
                    "pile_stable": pile_ok,
                    "above_bound_refused": refused,
                    "note": msg,
                }
            )
    return pd.DataFrame(rows)
