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
    params: Params, scene: str, lo_frac: float = 0.5, hi_frac: float = 3.0, resolution: float = 0.005
) -> float:
    """The last stable dt before the first unstable one, scanning up from ``lo_frac`` of the derived
    bound in steps of ``resolution`` of it (NaN if ``lo_frac`` is unstable; ``hi_frac`` of it if no step
    up to there is); the explicit-dt refusal is bypassed.

    A trial step is stable when the scene's mechanical energy after 10 000 steps has not grown over
    that after 2 000 (near the bound the growth per step is small; a stable run conserves or loses
    energy). In a confined scene (:data:`CONFINED_SCENES`: a grain in a groove) a trial step that
    loses a grain is unstable too: above the bound the grain can be flung out of the box, and the
    scene's energy would then read as decayed. (A heap may shed a grain over the sides at a stable
    step: there only the energy counts.)

    A scan, not a bisection: just above the bound the unstable mode saturates once its contact opens,
    so stable and unstable trial steps interleave over several per cent (the groove: from 1.01 to 1.08
    of the bound), and a bisection would land anywhere in that band depending on its path. The first
    unstable step is well defined, and the scan costs some 100–500 short runs of a few grains.
    """
    derived = params.stability_bound()
    positions, diameters = STABILITY_SCENES[scene]

    def stable(dt: float) -> bool:
        sim = Simulation(positions, diameters, params=params.replace(dt=derived * 0.5), floor=Floor(6.0))
        sim.set_time_step(dt, allow_unstable=True)  # built with a legal step, then run at the trial one
        try:
            sim.step(2000)
            early = mechanical_energy(sim)
            sim.step(8000)
        except StabilityError:
            return False
        late = mechanical_energy(sim)
        # energies are measured from the floor (y = 0): positive and O(1)
        grew = not (np.isfinite(late) and late <= early + 1e-3 * abs(early) + 1e-9)
        lost = sim.n < len(diameters) and scene in CONFINED_SCENES
        return not (grew or lost)

    trials = int(round((hi_frac - lo_frac) / resolution))
    last = float("nan")
    for k in range(trials + 1):
        dt = derived * (lo_frac + k * resolution)
        if not stable(dt):
            return last
        last = dt
    return last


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
