"""Velocity Verlet, removal of grains and the stability guard."""

import numpy as np
import pytest

from pilesim import Floor, Params, Simulation, StabilityError
from pilesim.verification.scenes import contact_time, elastic_gas, gas_energy


def test_free_fall_is_the_exact_parabola():
    # constant acceleration: velocity Verlet integrates it exactly (to round-off)
    sim = Simulation([[0.3, 50.0]], [1.0], velocities=[[0.5, 2.0]], spins=[0.7], params=Params(dt=1e-3))
    sim.step(3000)
    t = sim.time
    assert sim.positions[0, 0] == pytest.approx(0.3 + 0.5 * t, abs=1e-12)
    assert sim.positions[0, 1] == pytest.approx(50.0 + 2.0 * t - 0.5 * t * t, abs=1e-10)
    assert sim.velocities[0, 1] == pytest.approx(2.0 - t, abs=1e-12)
    assert sim.spins[0] == 0.7  # no torque in free flight


def test_elastic_frictionless_gas_conserves_energy_to_second_order():
    pos, d, v = elastic_gas()
    t_c = contact_time(0.5 * (0.95 / 1.05) ** 2, 1000.0)  # the lightest pair
    fractions = np.array([1 / 10, 1 / 20, 1 / 40, 1 / 80])
    errors = []
    for frac in fractions:
        p = Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, dt=t_c * frac)
        sim = Simulation(pos, d, v, params=p)
        e0 = gas_energy(sim, p.kn)
        worst = 0.0
        for _ in range(int(3.0 / p.dt)):
            sim.step(1)
            worst = max(worst, abs(gas_energy(sim, p.kn) - e0) / e0)
        errors.append(worst)
    slope = np.polyfit(np.log(fractions), np.log(errors), 1)[0]
    # the energy envelope of a symplectic second-order scheme scales as dt^2
    # (measured 2.18; the band allows for the kink of the force at first touch)
    assert 1.7 < slope < 2.6, (errors, slope)
    assert errors[-1] < 1e-4


def test_grains_that_fall_below_the_floor_are_counted_by_where_they_left():
    floor = Floor(10.0, hole_width=3.0)
    # one over the hole, two beyond each edge, one resting on the floor
    sim = Simulation([[0.0, 2.0], [-6.0, 2.0], [6.5, 1.0], [3.0, 0.6]], [1.0, 1.0, 1.0, 1.0], floor=floor)
    sim.run(5.0)
    assert sim.left_through_hole == 1
    assert sim.left_over_sides == 2
    assert sim.n == 1 and sim.ids.tolist() == [3]


def test_initial_overlap_beyond_the_limit_is_a_stability_error():
    with pytest.raises(StabilityError, match="overlaps"):
        Simulation([[0.0, 0.0], [0.5, 0.0]], [1.0, 1.0], params=Params(gravity=0.0), name="squeezed pair")


def test_coincident_centres_and_deep_overlaps_are_refused_even_after_a_smaller_peak():
    # the overlap limit is tested only when an overlap is a new maximum: a pile that already saw
    # large overlaps still refuses one beyond the limit, and coincident centres (no normal) too
    for second in ([0.0, 0.0], [0.6, 0.0]):
        with pytest.raises(StabilityError, match="overlaps"):
            Simulation([[0.0, 0.0], second], [1.0, 1.0], params=Params(gravity=0.0), name="coincident")
    sim = Simulation([[0.0, 0.0], [0.8, 0.0]], [1.0, 1.0], params=Params(gravity=0.0), name="squeeze")
    assert sim.peak_overlap == pytest.approx(0.2)
    with pytest.raises(StabilityError, match="'squeeze'.*overlaps"):
        sim.set_velocities([[10.0, 0.0], [-10.0, 0.0]])
        sim.run(1.0)


def test_the_error_names_the_first_grain_that_broke():
    # two grains become non-finite in the same step: the one with the lower index is named
    sim = Simulation(
        [[0.0, 0.0], [5.0, 0.0], [10.0, 0.0]],
        [1.0, 1.0, 1.0],
        spins=[0.0, 1e300, 1e300],
        params=Params(gravity=0.0),
        name="two at once",
    )
    with pytest.raises(StabilityError, match="grain 1 became non-finite"):
        sim.run(1.0)


def test_figures_of_merit_are_the_kinetic_energy_largest_force_and_mass_of_the_state():
    from pilesim.equilibrium import equilibrium_figures

    # two free grains in flight, no contact: the net force on each is its weight
    d = np.array([1.0, 0.96])
    v = np.array([[0.3, -0.4], [1.0, 2.0]])
    om = np.array([2.0, -5.0])
    sim = Simulation([[0.0, 5.0], [3.0, 5.0]], d, velocities=v, spins=om, name="pair in flight")
    m = Params().mass(d)
    kinetic = 0.5 * np.sum(m * np.sum(v * v, axis=1)) + 0.5 * np.sum(m * d * d / 8.0 * om * om)
    max_force, energy, mass = sim.state_figures()
    assert energy == pytest.approx(kinetic, rel=1e-14) and sim.kinetic_energy() == energy
    assert max_force == pytest.approx(m.max() * Params().gravity, rel=1e-14)
    assert mass == pytest.approx(m.sum(), rel=1e-14)
    figures = equilibrium_figures(sim)
    assert figures["kinetic_per_grain"] == pytest.approx(kinetic / 2, rel=1e-14)
    assert figures["weight_mismatch"] == pytest.approx(1.0)  # nothing rests on the floor: none of it is carried


def test_blow_up_stops_with_an_error_naming_scene_and_parameters():
    # a huge spin (speeds are refused on input, below) makes the state non-finite: the run stops
    sim = Simulation([[0.0, 0.0]], [1.0], spins=[1e300], params=Params(gravity=0.0), name="runaway")
    with pytest.raises(StabilityError) as err:
        sim.run(1.0)
    msg = str(err.value)
    assert "'runaway'" in msg and "kn=1000" in msg and "dt=" in msg and "grain 0" in msg


def test_a_grain_too_fast_to_resolve_is_refused_on_input():
    # at 1e6 d per unit time a grain would cross its neighbour between two force evaluations
    pair = [[-0.6, 0.0], [0.6, 0.0]]
    with pytest.raises(StabilityError, match="'bullet'.*speed 1e\\+06.*radius"):
        Simulation(pair, [1.0, 1.0], velocities=[[1e6, 0.0], [0.0, 0.0]], params=Params(gravity=0.0), name="bullet")
    sim = Simulation(pair, [1.0, 1.0], params=Params(gravity=0.0), name="bullet")
    with pytest.raises(StabilityError, match="'bullet'"):
        sim.set_velocities([[1e6, 0.0], [0.0, 0.0]])
    with pytest.raises(StabilityError, match="'bullet'"):
        sim.add_grains([[0.0, 5.0]], [1.0], velocities=[[0.0, -1e6]])
    # the fastest grain of the paper's protocol, falling from y = L = 125, is well inside the limit
    sim.add_grains([[0.0, 5.0]], [1.0], velocities=[[0.0, -((2 * 125.0) ** 0.5)]])


@pytest.mark.parametrize("zeta", [0.0, 0.5, 1.0])
def test_just_below_the_two_body_bound_is_stable(zeta):
    # the derived bound is that of the two-body modes (docs/model.md); at 0.97 of it a
    # pressed pair of the lightest grains and a light grain in a floor groove
    # (two floor contacts: the same stiffness as the pair mode) stay bounded.
    # Many-contact assemblies are stiffer, which dt_safety covers.
    p = Params(damping_ratio=zeta)
    p = p.replace(dt=0.97 * p.stability_bound())
    pair = Simulation(
        [[-0.45, 0.0], [0.45, 0.0]],
        [0.95, 0.95],
        velocities=[[0.3, 0.1], [-0.3, 0.0]],
        spins=[1.0, 0.0],
        params=p.replace(gravity=0.0),
    )
    e0 = pair.kinetic_energy() + 0.5 * p.kn * 0.05**2  # kinetic + the initial overlap's spring
    pair.run(20.0)
    # bounded (Verlet's shadow energy differs from the true one near the bound)
    assert np.all(np.isfinite(pair.velocities)) and pair.kinetic_energy() < 2 * e0
    groove = Simulation([[0.05, 0.6]], [0.95], params=p, floor=Floor(5.0))
    groove.run(20.0)
    # dropped from 0.6: it rests (damped) or keeps bouncing below ~its release height (undamped)
    assert np.all(np.isfinite(groove.positions)) and 0.4 < groove.positions[0, 1] < 1.0


def test_step_and_run_agree_and_are_deterministic():
    def scene():
        return Simulation([[0.0, 3.0], [0.4, 5.0]], [1.0, 0.96], floor=Floor(6.0))

    a, b, c = scene(), scene(), scene()
    a.run(4.0)
    for _ in range(4):
        b.run(1.0)
    # step() in uneven pieces, to the same count: the same state bit for bit
    done = 0
    for k in (1, 7, 250, 1000):
        c.step(k)
        done += k
    c.step(a.steps_done - done)
    assert a.steps_done == b.steps_done == c.steps_done > 1000
    for other in (b, c):
        assert np.array_equal(a.positions, other.positions) and np.array_equal(a.spins, other.spins)
        assert np.array_equal(a.velocities, other.velocities)
    assert a.positions[:, 1].max() < 2.0  # the grains fell onto the floor: the runs did something
