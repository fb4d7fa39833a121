"""Static equilibrium (docs/model.md): all four criteria at once.

1. mechanical stability: every grain's net force (gravity included) below
   ``force_tolerance`` (in m_max g);
2. no sliding: no contact truncated at its Coulomb limit in the last step;
3. vertical force balance: the floor carries the whole weight to within
   ``weight_tolerance`` (relative);
4. rest: kinetic energy per grain below ``kinetic_tolerance`` (m_max g d).

The state must pass at ``confirmations`` consecutive checks, ``check_interval``
apart: the tangential springs have no dashpot, so the decay is not monotonic
and a single instant can pass transiently.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class EquilibriumCriteria:
    """Thresholds of static equilibrium and how often / how long to look for it.

    The defaults are those of a recorded (bank) pile: strict enough that the
    pile restored from its file stays at rest to 1e-6 d over 10 time units
    (tested).  Discharges use looser ones (:class:`pilesim.discharge.DischargeProtocol`)."""

    force_tolerance: float = 1e-5
    kinetic_tolerance: float = 1e-14
    weight_tolerance: float = 1e-5
    max_sliding: int = 0
    check_interval: float = 1.0
    confirmations: int = 2
    max_time: float = 3000.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value < 0:
                raise ValueError(f"EquilibriumCriteria.{f.name} must be a finite number >= 0, got {value!r}")
        if self.check_interval <= 0 or self.max_time <= 0 or self.confirmations < 1:
            raise ValueError("EquilibriumCriteria.check_interval, max_time and confirmations must be > 0")

    def scaled(self, factor: float) -> EquilibriumCriteria:
        """The same criteria with the force, kinetic and weight thresholds multiplied by ``factor``."""
        return dataclasses.replace(
            self,
            force_tolerance=self.force_tolerance * factor,
            kinetic_tolerance=self.kinetic_tolerance * factor,
            weight_tolerance=self.weight_tolerance * factor,
        )


def protocol_from_dict(cls, values: dict):
    """A protocol dataclass from plain values, its nested ``equilibrium`` criteria included.

    Equilibrium values override the protocol's *own* default criteria (the
    discharge protocol's are looser than the bank's), not the class defaults."""
    values = dict(values)
    if isinstance(values.get("equilibrium"), dict):
        own = {f.name: f for f in dataclasses.fields(cls)}["equilibrium"].default_factory()
        values["equilibrium"] = dataclasses.replace(own, **values["equilibrium"])
    return cls(**values)


def equilibrium_figures(sim) -> dict[str, float]:
    """The four figures of merit of the current state of a Simulation."""
    n = sim.n
    if n == 0:
        return {"max_force": 0.0, "kinetic_per_grain": 0.0, "weight_mismatch": 0.0, "sliding": 0}
    max_force, kinetic, mass = sim.state_figures()
    weight = mass * sim.params.gravity
    carried = -sim.floor_force()[1]
    mismatch = abs(carried - weight) / weight if weight > 0 else 0.0
    return {
        "max_force": max_force,
        "kinetic_per_grain": kinetic / n,
        "weight_mismatch": float(mismatch),
        "sliding": int(sim.sliding_count),
    }


def is_static(figures: dict[str, float], criteria: EquilibriumCriteria) -> bool:
    return (
        figures["max_force"] <= criteria.force_tolerance
        and figures["kinetic_per_grain"] <= criteria.kinetic_tolerance
        and figures["weight_mismatch"] <= criteria.weight_tolerance
        and figures["sliding"] <= criteria.max_sliding
    )


def relax(sim, criteria: EquilibriumCriteria, on_check=None, test=None) -> tuple[bool, dict[str, float]]:
    """Run until static equilibrium or ``criteria.max_time``; returns (reached, figures).

    ``on_check(sim)``, if given, is called at every check (every
    ``criteria.check_interval``): the hook a recorder of frames uses; the run
    itself is the same with or without it.  ``test(sim)`` replaces the four
    criteria of the whole heap as what must hold at ``confirmations`` checks in
    a row (a discharge that stops when its answer is known)."""
    passed = 0

    def settled(s) -> bool:
        nonlocal passed
        if on_check is not None:
            on_check(s)
        ok = test(s) if test is not None else is_static(equilibrium_figures(s), criteria)
        passed = passed + 1 if ok else 0
        return passed >= criteria.confirmations

    if sim.n == 0:
        return True, equilibrium_figures(sim)
    reached = sim.run_until(settled, criteria.check_interval, criteria.max_time)
    return reached, equilibrium_figures(sim)


def at_rest_near_centre(sim, half_width: float, criteria: EquilibriumCriteria) -> bool:
    """Whether the grains within ``half_width`` of the line x = 0 are at rest: each one's net force
    below ``force_tolerance`` and its kinetic energy below ``kinetic_tolerance`` (per grain, not on
    average). The rest of the heap may still creep. No grain may be below the floor (in the hole)."""
    n = sim.n
    if n == 0:
        return True
    pos = sim.positions
    near = np.abs(pos[:, 0]) < half_width
    if np.any(pos[:, 1] < 0.0):
        return False
    if not near.any():
        return True
    f = sim.forces[near]
    v = sim.velocities[near]
    m, d, om = sim.masses[near], sim.diameters[near], sim.spins[near]
    kinetic = 0.5 * m * np.sum(v * v, axis=1) + 0.5 * (m * d * d / 8.0) * om * om
    return bool(
        np.sqrt(np.max(np.sum(f * f, axis=1))) <= criteria.force_tolerance
        and np.max(kinetic) <= criteria.kinetic_tolerance
    )


def creep_since(sim, previous: tuple[np.ndarray, np.ndarray] | None) -> float:
    """The largest distance any grain has moved since ``previous`` = (ids, positions) of an earlier
    check (``snapshot``): inf if there is none, if a grain has left since, or if a grain is below the
    floor (in the hole, on its way out). A heap whose every grain creeps by less than a tolerance
    between two checks is still in the sense of its answer, not of the strict criteria."""
    if previous is None:
        return math.inf
    ids, pos = previous
    if sim.n != ids.shape[0] or not np.array_equal(sim.ids, ids):
        return math.inf
    now = sim.positions
    if now.shape[0] == 0:
        return 0.0
    if np.any(now[:, 1] < 0.0):
        return math.inf
    return float(np.sqrt(np.max(np.sum((now - pos) ** 2, axis=1))))


def snapshot(sim) -> tuple[np.ndarray, np.ndarray]:
    """What ``creep_since`` compares with: the grains' ids and positions now."""
    return sim.ids, sim.positions
