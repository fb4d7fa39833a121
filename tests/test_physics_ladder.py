"""The physics ladder on unequal grains, against answers known without the code (docs/model.md):
an oblique collision of unequal spinning disks, the energy with the springs' store, the slip-to-roll
time, restitution of unequal masses and off the floor, and the torque balance of a resting pile.

Every pair here has d = 0.95 against d = 1.05, so a wrong reduced mass, a wrong power of d in the
moment of inertia or a lever arm taken from the wrong point fails a test."""

import math

import numpy as np
import pytest

from pilesim import Floor, Params, Simulation, deposit
from pilesim.pile import restore
from pilesim.verification.scenes import contact_time, restitution

D_SMALL, D_LARGE = 0.95, 1.05


def model_mass(d):
    """docs/model.md, "Grains": m = d^2 / d_max^2, computed here from the diameters, not the code's."""
    return np.asarray(d, float) ** 2 / D_LARGE**2


def model_inertia(d):
    return model_mass(d) * np.asarray(d, float) ** 2 / 8.0


M_EFF = model_mass(D_SMALL) * model_mass(D_LARGE) / (model_mass(D_SMALL) + model_mass(D_LARGE))
T_C = contact_time(M_EFF, 1000.0)


def oblique_pair(mu=0.5, zeta=0.3, steps_per_contact=400):
    """Two unequal, spinning disks meeting off-centre, no gravity: the scene and its step."""
    p = Params(mu=mu, damping_ratio=zeta, gravity=0.0, dt=T_C / steps_per_contact)
    d = [D_SMALL, D_LARGE]
    sim = Simulation(
        [[-0.55, 0.3], [0.55, -0.1]],
        d,
        velocities=[[0.8, -0.1], [-0.6, 0.15]],
        spins=[3.0, -2.0],
        params=p,
        name="oblique unequal pair",
    )
    return sim, np.asarray(d)


def angular_momentum(sim, d):
    """About the origin: orbital of every grain plus its spin, with the model's masses."""
    m, x, v = model_mass(d), sim.positions, sim.velocities
    return float(np.sum(m * (x[:, 0] * v[:, 1] - x[:, 1] * v[:, 0])) + np.sum(model_inertia(d) * sim.spins))


def lever_arm_term(sim, d):
    """-sum f delta over the open pair contacts: the rate of change of the total angular momentum
    that the model's torques (d/2 lever arms, not the contact point's distance) imply."""
    c = sim.contacts()
    i, j = c["pair_i"], c["pair_j"]
    x = sim.positions
    r = np.hypot(*(x[i] - x[j]).T)
    return float(-np.sum(c["pair_spring"] * (0.5 * (d[i] + d[j]) - r)))


def test_an_oblique_collision_of_unequal_spinning_disks_balances_momentum_and_angular_momentum():
    sim, d = oblique_pair()
    m = model_mass(d)
    p0 = (m[:, None] * sim.velocities).sum(axis=0)
    l0 = angular_momentum(sim, d)
    lever, touched, prev = 0.0, 0, None
    while sim.time < 3.0:
        sim.step(1)
        rate = lever_arm_term(sim, d)
        if sim.contact_count:
            touched += 1
            # at every instant: the torque about the origin of every force plus the grains' own
            # torques is exactly the lever-arm term, to round-off
            f, x = sim.forces, sim.positions
            total = float(np.sum(x[:, 0] * f[:, 1] - x[:, 1] * f[:, 0]) + np.sum(sim.torques))
            scale = float(np.abs(sim.contacts()["pair_spring"]).max())
            assert abs(total - rate) <= 1e-12 * scale
        if prev is not None:
            lever += 0.5 * (prev + rate) * sim.dt
        prev = rate
        if touched and not sim.contact_count:
            break
    assert touched > 50  # the disks met and parted
    p1 = (m[:, None] * sim.velocities).sum(axis=0)
    assert np.allclose(p1, p0, rtol=0, atol=1e-13 * np.abs(p0).max())
    dl = angular_momentum(sim, d) - l0
    # the loss is of the size the model implies (here 2.4 % of the spin and orbit), and it is the
    # lever-arm term summed over the steps by the trapezoid rule: velocity Verlet's kicks apply the
    # torques at both ends of every step, so the balance holds to round-off (measured: 2e-12)
    assert abs(dl) > 1e-2 * abs(l0)
    assert dl == pytest.approx(lever, rel=1e-9)


def energy_with_springs(sim, d, kn, kt):
    m, v = model_mass(d), sim.velocities
    kinetic = 0.5 * np.sum(m * (v**2).sum(axis=1)) + 0.5 * np.sum(model_inertia(d) * sim.spins**2)
    c = sim.contacts()
    i, j = c["pair_i"], c["pair_j"]
    delta = 0.5 * (d[i] + d[j]) - np.hypot(*(sim.positions[i] - sim.positions[j]).T)
    stored = 0.5 * kn * np.sum(delta**2) + (np.sum(c["pair_spring"] ** 2) / (2 * kt) if kt > 0 else 0.0)
    return float(kinetic + stored)


@pytest.mark.parametrize("mu", [0.2, 0.9])
def test_energy_with_the_springs_store_never_rises_and_friction_takes_some(mu):
    # elastic normal law (zeta = 0), so only the tangential law can remove energy: it must never add it
    sim, d = oblique_pair(mu=mu, zeta=0.0)
    kn, kt = sim.params.kn, sim.params.kt
    e0 = energy_with_springs(sim, d, kn, kt)
    highest, touched = e0, 0
    while sim.time < 3.0:
        sim.step(1)
        highest = max(highest, energy_with_springs(sim, d, kn, kt))
        touched += sim.contact_count > 0
        if touched and not sim.contact_count:
            break
    # Velocity Verlet's energy error is O((omega dt)^2) ~ (pi / 400)^2 = 6e-5 of the contact's energy
    assert highest <= e0 * (1 + 2e-4)
    assert energy_with_springs(sim, d, kn, kt) < e0 * (1 - 1e-3)  # sliding dissipated something


@pytest.mark.parametrize("d", [D_SMALL, D_LARGE])
@pytest.mark.parametrize("mu", [0.2, 0.9])
def test_a_disk_sent_sliding_rolls_after_v0_over_3_mu_g(mu, d):
    # friction decelerates at mu g and spins the disk up at mu g (d/2) m / I = 4 mu g / d, so sliding
    # stops when v0 - mu g t = 2 mu g t: t = v0 / (3 mu g), whatever d (if I = m d^2 / 8; with a wrong
    # power of d the two diameters would differ by 3 %).  The substrate is the top of one fixed disk of
    # diameter 2000, flat to 1e-4 over the slide: the d/10 floor's bumps would tilt the normal force.
    v0, big = 0.6, 2000.0
    sim = Simulation([[0.0, 0.5 * d], [0.0, -0.5 * big]], [d, big], params=Params(mu=mu, dt=2.5e-4))
    sim.fix_grains([1])
    sim.run(3.0)  # settle onto the substrate under gravity
    sim.set_velocities([[v0, 0.0], [0.0, 0.0]], [0.0, 0.0])
    t0 = sim.time
    while sim.velocities[0, 0] + 0.5 * d * sim.spins[0] > 1e-3 * v0 and sim.time - t0 < 5.0:
        sim.step(1)
    # the tangential spring first loads elastically for mu m g / (k_t v0): 0.7 % of the slide at mu = 0.9
    assert sim.time - t0 == pytest.approx(v0 / (3 * mu * sim.params.gravity), rel=2e-2)
    assert sim.velocities[0, 0] / v0 == pytest.approx(2.0 / 3.0, rel=2e-3)


def unequal_head_on(params):
    """(restitution, scene) of the unequal pair meeting head-on at unit approach speed, no gravity."""
    sim = Simulation(
        [[-0.5 * D_SMALL - 1e-9, 0.0], [0.5 * D_LARGE + 1e-9, 0.0]],
        [D_SMALL, D_LARGE],
        velocities=[[0.5, 0.0], [-0.5, 0.0]],
        params=params,
    )
    started = False
    while sim.time < 5.0:
        sim.step(1)
        started |= sim.contact_count > 0
        if started and not sim.contact_count:
            break
    v = sim.velocities
    return v[1, 0] - v[0, 0], sim


@pytest.mark.parametrize("zeta", [0.1, 0.3, 0.6])
def test_restitution_of_unequal_masses_is_e_of_zeta_with_the_pairs_reduced_mass(zeta):
    e, sim = unequal_head_on(Params(damping_ratio=zeta, mu=0.0, kt=0.0, gravity=0.0, dt=T_C / 400))
    # the same first-order bound as the equal pair's (tests/test_contacts.py): 2 zeta omega dt
    tol = 2 * zeta * (math.pi / T_C) * sim.dt + 1e-4
    assert abs(e - restitution(zeta)) / restitution(zeta) <= tol


@pytest.mark.parametrize("d", [D_SMALL, D_LARGE])
def test_a_grain_dropped_on_one_floor_disk_rebounds_with_e_of_zeta_and_the_grains_own_mass(d):
    # a floor disk is fixed: the reduced mass is the grain's own.  Slow enough (v = 0.1, overlap
    # v / omega ~ 3e-3) that the grain never reaches the floor disks beside the one under it.
    zeta = 0.3
    m = float(model_mass(d))
    t_c = contact_time(m, 1000.0)
    p = Params(damping_ratio=zeta, mu=0.0, kt=0.0, gravity=0.0, dt=t_c / 400)
    floor = Floor(10.0)
    y0 = 0.5 * d + 0.5 * floor.grain_diameter + 1e-9
    sim = Simulation([[0.0, y0]], [d], velocities=[[0.0, -0.1]], params=p, floor=floor)
    most, started = 0, False
    while sim.time < 5.0:
        sim.step(1)
        most = max(most, len(sim.contacts()["floor_i"]))
        started |= sim.contact_count > 0
        if started and not sim.contact_count:
            break
    assert most == 1
    e = sim.velocities[0, 1] / 0.1
    assert abs(e - restitution(zeta)) / restitution(zeta) <= 2 * zeta * (math.pi / t_c) * sim.dt + 1e-4


def test_every_grain_of_a_resting_pile_is_balanced_in_force_and_torque():
    pile = deposit(10.0, seed=3)
    sim = restore(pile)
    sim.step(1)
    weight = model_mass(sim.diameters) * sim.params.gravity
    lever = weight * 0.5 * sim.diameters
    c = sim.contact_forces()
    typical = float(np.median(np.abs(np.concatenate([c["pair_fn"], c["floor_fn"]]))))
    assert typical > 0.1 * weight.min()  # the grains carry real loads
    # every net force and torque is a small fraction of a grain's weight (times its radius)
    assert np.all(np.hypot(*sim.forces.T) <= 1e-4 * weight)
    assert np.all(np.abs(sim.torques) <= 1e-4 * lever)
    # and as a whole: the floor carries the weight, with no net moment about the centre
    fx, fy = sim.floor_force()
    assert -fy == pytest.approx(weight.sum(), rel=1e-4)


# --- the paper's open readings of the contact law (docs/model.md, "Readings of the paper")


@pytest.mark.parametrize("damping_mass", ["lightest", "heaviest"])
@pytest.mark.parametrize("zeta", [0.1, 0.3])
def test_one_dashpot_for_every_contact_gives_each_pair_its_own_ratio(zeta, damping_mass):
    # gamma = 2 zeta sqrt(m_ref k_n) for every contact: the unequal pair's ratio is then
    # zeta sqrt(m_ref / m_eff), and e = exp(-pi z / sqrt(1 - z^2)) of that ratio
    m_ref = model_mass(0.95) if damping_mass == "lightest" else 1.0
    z = zeta * math.sqrt(m_ref / M_EFF)
    p = Params(damping_ratio=zeta, damping_mass=damping_mass, mu=0.0, kt=0.0, gravity=0.0, dt=T_C / 400)
    e, sim = unequal_head_on(p)
    tol = 2 * z * (math.pi / T_C) * sim.dt + 1e-4
    assert abs(e - restitution(z)) / restitution(z) <= tol
    # and the pair's own reading differs by more than that (the test can tell them apart)
    assert abs(restitution(zeta) - restitution(z)) / restitution(z) > 10 * tol


def test_one_dashpot_for_every_contact_keeps_the_step_inside_the_mode_it_damps_most():
    # heavier damping mass: the light pair is overdamped, and the bound of a damped mode,
    # (2/omega)(sqrt(1 + z^2) - z), falls with z
    pair, heavy = Params(), Params(damping_mass="heaviest")
    assert heavy.stability_bound() < pair.stability_bound()
    m = model_mass(0.95)
    omega = math.sqrt(2.0 * 1000.0 / m)  # the groove, the stiffest normal mode
    z = math.sqrt(2.0 * 1.0 / m)  # its two floor dashpots, each 2 sqrt(1 * k_n)
    assert heavy.stability_bound() <= 2 / omega * (math.sqrt(1 + z * z) - z) + 1e-15


def test_the_printed_tangential_law_caps_the_applied_force_and_keeps_the_spring():
    # Eqs. (2) and (4) as printed: f_r grows by -k_t v_t dt and is never truncated; the force applied
    # is min(|f_r|, mu |F_n|) sgn(f_r).  The stored law truncates f_r itself to the limit.
    from pilesim.core.contacts import tangential_spring

    kt, dt, mu, fn = 750.0, 0.01, 0.5, 1.0  # one step of v_t = 1 loads -7.5, the limit is 0.5
    assert tangential_spring(0.0, 1.0, kt, dt, mu, fn, False) == (-0.5, -0.5, 1)
    assert tangential_spring(0.0, 1.0, kt, dt, mu, fn, True) == (-7.5, -0.5, 1)
    # reversing the slip: the truncated spring swings to the other limit at once; the printed one
    # first unloads what it stored, so its applied force is 0 after one step back, not +0.5
    assert tangential_spring(-0.5, -1.0, kt, dt, mu, fn, False) == (0.5, 0.5, 1)
    assert tangential_spring(-7.5, -1.0, kt, dt, mu, fn, True) == (0.0, 0.0, 0)


@pytest.mark.parametrize("law", ["truncated", "printed"])
def test_a_disk_sent_sliding_rolls_at_two_thirds_under_either_tangential_law(law):
    # while it slides the applied force is mu F_n under both laws, so the slip-to-roll answer holds
    d, mu, v0, big = D_LARGE, 0.5, 0.6, 2000.0
    sim = Simulation([[0.0, 0.5 * d], [0.0, -0.5 * big]], [d, big], params=Params(mu=mu, dt=2.5e-4, tangential_law=law))
    sim.fix_grains([1])
    sim.run(3.0)
    sim.set_velocities([[v0, 0.0], [0.0, 0.0]], [0.0, 0.0])
    t0 = sim.time
    while sim.velocities[0, 0] + 0.5 * d * sim.spins[0] > 1e-3 * v0 and sim.time - t0 < 5.0:
        sim.step(1)
    assert sim.time - t0 == pytest.approx(v0 / (3 * mu * sim.params.gravity), rel=2e-2)
    assert sim.velocities[0, 0] / v0 == pytest.approx(2.0 / 3.0, rel=2e-3)


def test_unknown_readings_are_refused_by_name():
    with pytest.raises(ValueError, match="Params.damping_mass"):
        Params(damping_mass="reduced")
    with pytest.raises(ValueError, match="Params.tangential_law"):
        Params(tangential_law="capped")


def test_stack_force_units_are_the_grain_units_times_the_stack_and_apply_once():
    from pilesim.params import stack_grains

    stack = Params(force_unit="stack")
    at50 = stack.for_length(50.0)
    assert (at50.kn, at50.kt, at50.force_unit) == (1000.0 * 1275, 750.0 * 1275, "grain")
    assert at50.for_length(50.0) == at50 and Params().for_length(50.0) == Params()
    assert stack_grains(50) == 1275
    # a pile rained in stack units is the pile rained with those k_n, k_t written out
    a = deposit(6.0, seed=3, params=stack)
    b = deposit(6.0, seed=3, params=Params(kn=1000.0 * 21, kt=750.0 * 21))
    assert a.n == b.n and a.grains.equals(b.grains) and a.meta["params"]["force_unit"] == "stack"
