import math

import numpy as np
import pytest

from pilesim import Params, Simulation

KN = 1000.0
MASS_D1 = 1.0 / 1.05**2  # a d = 1 grain, masses normalised by d_max = 1.05


def pair_contact_time(m_eff: float, kn: float = KN) -> float:
    """Undamped half period of the linear spring: pi sqrt(m_eff / kn)."""
    return math.pi * math.sqrt(m_eff / kn)


def head_on(params: Params, v0: float = 1.0):
    """Two d = 1 disks approaching at relative speed v0; returns (restitution, contact duration, sim)."""
    sim = Simulation([[-0.5 - 1e-9, 0.0], [0.5 + 1e-9, 0.0]], [1.0, 1.0],
                     velocities=[[0.5 * v0, 0.0], [-0.5 * v0, 0.0]], params=params, name="head-on")
    in_contact = 0
    started = False
    for _ in range(200_000):
        sim.step(1)
        if sim.contact_count:
            started = True
            in_contact += 1
        elif started:
            break
    v = sim.velocities
    return (v[1, 0] - v[0, 0]) / v0, in_contact * sim.dt, sim


@pytest.fixture
def rng():
    return np.random.default_rng(12345)
