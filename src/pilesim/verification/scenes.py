"""Scenes with analytic answers, shared by the tests and the verification tables.

The answers are written once here: restitution e(zeta) and contact time of the
linear spring-dashpot, the 2/3 rolling speed of a disk sent sliding, and the
conservation of energy of an elastic gas.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ..equilibrium import EquilibriumCriteria, relax
from ..params import Floor, Params
from ..simulation import Simulation

MASS_D1 = 1.0 / 1.05**2  # a d = 1 grain: masses are normalised by d_max = 1.05
ROLLING_SPEED_RATIO = 2.0 / 3.0  # a solid disk sent sliding with v0 and no spin rolls at 2/3 v0


def restitution(damping_ratio: float) -> float:
    """Normal restitution of the linear spring-dashpot, e = exp(-pi zeta / sqrt(1 - zeta^2)) (0 for zeta >= 1)."""
    z = damping_ratio
    return 0.0 if z >= 1.0 else math.exp(-math.pi * z / math.sqrt(1.0 - z * z))


def contact_time(m_eff: float, kn: float, damping_ratio: float = 0.0) -> float:
    """Duration of a linear spring-dashpot contact, pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(kn / m_eff)."""
    z = damping_ratio
    return math.inf if z >= 1.0 else math.pi * math.sqrt(m_eff / kn) / math.sqrt(1.0 - z * z)


def pair_contact_time(params: Params) -> float:
    """Undamped contact time of two d = 1 grains (the time scale every step is compared with)."""
    return contact_time(0.5 * MASS_D1, params.kn)


def collision(params: Params, v0: float = 1.0, max_time: float = 20.0) -> tuple[float, float, float, Simulation]:
    """Head-on pair of d = 1 disks approaching at relative speed v0:
    (restitution, contact duration, wall s, the scene after the contact)."""
    t0 = time.perf_counter()
    sim = Simulation(
        [[-0.5 - 1e-9, 0.0], [0.5 + 1e-9, 0.0]],
        [1.0, 1.0],
        velocities=[[0.5 * v0, 0.0], [-0.5 * v0, 0.0]],
        params=params,
        name="head-on collision",
    )
    steps_in = 0
    started = False
    for _ in range(int(max_time / sim.dt)):
        sim.step(1)
        if sim.contact_count:
            started, steps_in = True, steps_in + 1
        elif started:
            break
    v = sim.velocities
    return (v[1, 0] - v[0, 0]) / v0, steps_in * sim.dt, time.perf_counter() - t0, sim


def rolling(params: Params, v0: float = 0.2) -> tuple[float, float]:
    """A disk sent sliding on the floor: (v at the onset of rolling / v0, wall s)."""
    t0 = time.perf_counter()
    sim = Simulation([[0.0, 0.5477]], [1.0], params=params, floor=Floor(20.0), name="rolling")
    sim.run(5.0)
    sim.set_velocities([[v0, 0.0]], [0.0])
    # sliding ends after v0 / (3 mu g) = 0.074: give up (NaN) after 3 time units
    for _ in range(int(3.0 / sim.dt)):
        sim.step(1)
        if sim.velocities[0, 0] + 0.5 * sim.spins[0] <= 1e-3 * v0:
            return sim.velocities[0, 0] / v0, time.perf_counter() - t0
    return float("nan"), time.perf_counter() - t0


def elastic_gas():
    """36 disks on a loose lattice with random, converging velocities: many collisions, then dispersal."""
    rng = np.random.default_rng(3)
    pos = np.array([[i * 1.15, j * 1.15] for i in range(6) for j in range(6)], float) + rng.uniform(
        -0.05, 0.05, (36, 2)
    )
    d = rng.uniform(0.95, 1.05, 36)
    v = rng.normal(0, 1, (36, 2))
    v -= v.mean(0)
    v += -(pos - pos.mean(0)) * 0.3
    return pos, d, v


def gas_energy(sim, kn):
    """Kinetic plus normal-spring energy of a frictionless scene without floor."""
    x, d = sim.positions, sim.diameters
    r = np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(-1))
    overlap = np.clip(0.5 * (d[:, None] + d[None, :]) - r, 0, None)
    np.fill_diagonal(overlap, 0.0)
    return sim.kinetic_energy() + 0.25 * kn * (overlap**2).sum()


def gas_energy_drift(params: Params, duration: float = 3.0, sample_every: int = 1) -> tuple[float, float]:
    """Elastic frictionless gas: (max relative energy error, wall s of the dynamics alone)."""
    pos, d, v = elastic_gas()
    sim = Simulation(pos, d, v, params=params, name="elastic gas")
    e0 = gas_energy(sim, params.kn)
    worst, wall = 0.0, 0.0
    for _ in range(int(duration / sim.dt / sample_every)):
        t0 = time.perf_counter()
        sim.step(sample_every)
        wall += time.perf_counter() - t0
        worst = max(worst, abs(gas_energy(sim, params.kn) - e0) / e0)
    return worst, wall


def relaxed_heap(criteria: EquilibriumCriteria) -> tuple[float, float, float]:
    """A little heap relaxed under ``criteria``: (max residual force / weight, |floor load - weight| / weight, wall s).

    Static equilibrium has an exact answer -- zero net force, the floor carries
    the whole weight -- so the residuals are the error the thresholds allow."""
    positions, diameters = STABILITY_SCENES["heap"]
    t0 = time.perf_counter()
    sim = Simulation(positions, diameters, floor=Floor(6.0), name="little heap")
    relax(sim, criteria)
    wall = time.perf_counter() - t0
    weight = float(np.sum(sim.masses)) * sim.params.gravity
    force = float(np.max(np.abs(sim.forces))) / weight if sim.n else 0.0
    return force, abs(-sim.floor_force()[1] - weight) / weight, wall


def mechanical_energy(sim) -> float:
    """Kinetic + gravitational + normal and tangential spring energy of a scene on the floor."""
    p = sim.params
    x, d, m = sim.positions, sim.diameters, sim.masses
    c = sim.contacts()
    e = sim.kinetic_energy() + p.gravity * float(np.sum(m * x[:, 1]))
    i, j = c["pair_i"], c["pair_j"]
    overlap = 0.5 * (d[i] + d[j]) - np.sqrt(np.sum((x[i] - x[j]) ** 2, axis=1))
    e += 0.5 * p.kn * float(np.sum(overlap**2))
    if sim.floor is not None and c["floor_i"].size:
        fi = c["floor_i"]
        sx = sim.floor.site_x()[c["floor_site"]]
        r = np.sqrt((x[fi, 0] - sx) ** 2 + x[fi, 1] ** 2)
        e += 0.5 * p.kn * float(np.sum((0.5 * d[fi] + 0.5 * sim.floor.grain_diameter - r) ** 2))
    if p.kt > 0:
        e += 0.5 / p.kt * float(np.sum(c["pair_spring"] ** 2) + np.sum(c["floor_spring"] ** 2))
    return e


STABILITY_SCENES = {
    # one light grain dropped into a groove of the floor lattice
    "groove": ([[0.05, 0.53]], [0.95]),
    # a 3-2-1 pyramid of light grains: pairs and floor contacts at once
    "heap": ([[-0.96, 0.53], [0.0, 0.53], [0.96, 0.53], [-0.48, 1.36], [0.48, 1.36], [0.0, 2.19]], [0.95] * 6),
}
#: scenes whose grains stay in the box at every stable step (a heap may shed one over the sides)
CONFINED_SCENES = frozenset({"groove"})
