"""The contact law against analytic two-body answers (docs/model.md, "Contact forces")."""

import math

import numpy as np
import pytest

from pilesim import Params, Simulation
from pilesim.verification.scenes import MASS_D1, collision, contact_time, restitution

M_EFF = 0.5 * MASS_D1
T_C = contact_time(M_EFF, 1000.0)
OMEGA = math.pi / T_C


def head_on(params):
    """(restitution, contact duration, scene) of the head-on pair at unit approach speed."""
    e, duration, _, sim = collision(params)
    return e, duration, sim


def _params(zeta, clip=False, steps_per_contact=400):
    return Params(damping_ratio=zeta, mu=0.0, kt=0.0, gravity=0.0, clip_tensile=clip, dt=T_C / steps_per_contact)


def test_elastic_head_on_restitution_and_contact_time():
    e, duration, sim = head_on(_params(0.0))
    # Velocity Verlet is symplectic: the restitution error is O((omega dt)^2) ~ 1e-7 here
    assert e == pytest.approx(1.0, abs=1e-5)
    # the contact is seen at step ends only: duration resolved to one step
    assert abs(duration - T_C) <= 1.5 * sim.dt


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.6])
def test_damped_restitution(zeta):
    e, duration, sim = head_on(_params(zeta))
    expected = restitution(zeta)
    # Damping is evaluated with half-step velocities (docs/model.md) and the unclipped
    # force -gamma v_n is still finite when the overlap closes, so the step that
    # straddles separation errs by up to (gamma/m_eff) dt = 2 zeta omega dt in e.
    tol = 2 * zeta * OMEGA * sim.dt + 1e-4
    assert abs(e - expected) / expected <= tol
    assert abs(duration - contact_time(M_EFF, 1000.0, zeta)) <= 1.5 * sim.dt


def test_damped_restitution_converges_with_dt():
    zeta = 0.3
    expected = restitution(zeta)
    coarse = abs(head_on(_params(zeta, steps_per_contact=20))[0] - expected)
    fine = abs(head_on(_params(zeta, steps_per_contact=800))[0] - expected)
    assert fine < coarse / 5


def test_critical_damping_with_clipping_gives_e_minus_two():
    # zeta = 1 with F_n >= 0: the disks separate when k delta = -gamma v_n, at
    # omega t = 2, with relative speed v0 exp(-2).
    e, _, sim = head_on(_params(1.0, clip=True))
    assert e == pytest.approx(math.exp(-2.0), rel=2 * OMEGA * sim.dt)


def test_critical_damping_without_clipping_never_reopens():
    # delta(t) = v0 t exp(-omega t) > 0 for all t: the overlap decays but never closes
    p = _params(1.0)
    sim = Simulation([[-0.5 - 1e-9, 0.0], [0.5 + 1e-9, 0.0]], [1.0, 1.0], velocities=[[0.5, 0], [-0.5, 0]], params=p)
    for _ in range(40):
        sim.run(T_C / 2)
        gap = sim.positions[1, 0] - sim.positions[0, 0]
        assert gap < 1.0 and sim.contact_count == 1
    assert abs(sim.velocities[1, 0] - sim.velocities[0, 0]) < 1e-6


def test_oblique_frictional_collision_conserves_momentum(rng):
    p = Params(gravity=0.0)
    v = np.array([[1.0, 0.2], [-0.7, 0.1]])
    sim = Simulation([[-0.6, 0.25], [0.6, -0.25]], [1.0, 0.97], velocities=v, spins=[3.0, -1.0], params=p)
    m = sim.masses
    p0 = (m[:, None] * v).sum(0)
    saw_sliding = saw_sticking = False
    for _ in range(4000):
        sim.step(1)
        if sim.contact_count:
            saw_sliding |= sim.sliding_count > 0
            saw_sticking |= sim.sliding_count == 0
        p1 = (m[:, None] * sim.velocities).sum(0)
        # equal and opposite forces: momentum is conserved to round-off
        assert np.allclose(p1, p0, rtol=0, atol=1e-13)
    assert saw_sliding  # the Coulomb limit was reached during the impact
    # friction converted spin: both disks left with changed spins
    assert not np.allclose(sim.spins, [3.0, -1.0])


def test_tangential_force_and_torques_have_the_model_signs():
    # j at rest on the right; i spinning counter-clockwise touches it: i's contact
    # point (its right side) moves up (+y), so friction pushes i down and j up,
    # and opposes i's spin.
    p = Params(gravity=0.0, damping_ratio=0.0)
    sim = Simulation([[-0.499, 0.0], [0.5, 0.0]], [1.0, 1.0], spins=[1.0, 0.0], params=p)
    sim.step(5)
    f = sim.forces
    assert f[0, 1] < 0 and f[1, 1] > 0  # f > 0 along t = (-n_y, n_x) = (0, -1) for n = (-1, 0)
    t = sim.torques
    assert t[0] < 0 and t[1] < 0  # torque -(d/2) f on both
    assert t[0] == pytest.approx(t[1], rel=1e-12)


def test_no_tangential_work_without_friction():
    for p in (Params(mu=0.0, gravity=0.0), Params(kt=0.0, gravity=0.0)):
        assert not p.friction
        sim = Simulation(
            [[-0.6, 0.25], [0.6, -0.25]], [1.0, 1.0], velocities=[[1, 0], [-1, 0]], spins=[2.0, 0.0], params=p
        )
        sim.run(1.0)
        assert np.all(sim.spins == [2.0, 0.0])  # no torque was ever applied
        assert np.all(sim.contacts()["pair_spring"] == 0.0)


@pytest.mark.parametrize("zeta", [0.0, 1.0])
def test_peak_overlap_of_a_head_on_impact_is_the_analytic_one(zeta):
    # delta(t) of the linear spring-dashpot at approach speed v0, omega0 = sqrt(kn / m_eff):
    # elastic: v0 sin(omega0 t) / omega0, peak v0 / omega0; critical: v0 t exp(-omega0 t), peak v0 / (e omega0)
    v0 = 3.0
    omega0 = math.sqrt(1000.0 / M_EFF)
    expected = v0 / omega0 if zeta == 0.0 else v0 / (math.e * omega0)
    p = _params(zeta)
    sim = Simulation(
        [[-0.5 - 1e-9, 0.0], [0.5 + 1e-9, 0.0]], [1.0, 1.0], velocities=[[0.5 * v0, 0], [-0.5 * v0, 0]], params=p
    )
    sim.run(3 * T_C)
    # sampled at step ends, the peak is missed by at most (omega0 dt)^2 / 2 of itself; the dashpot
    # sees half-step velocities, a first-order error of order zeta omega0 dt (as for the restitution)
    tol = (omega0 * sim.dt) ** 2 + zeta * omega0 * sim.dt
    assert sim.peak_overlap == pytest.approx(expected, rel=tol)
    sim.reset_peak_overlap()
    assert sim.peak_overlap == 0.0
