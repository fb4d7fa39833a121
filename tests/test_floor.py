"""The d/10 floor lattice: resting, force balance, sliding into rolling."""

import numpy as np
import pytest

from pilesim import Floor, Params, Simulation
from pilesim.equilibrium import EquilibriumCriteria, relax
from pilesim.verification.scenes import MASS_D1, ROLLING_SPEED_RATIO


def test_grain_resting_in_a_groove_carries_its_weight_to_the_floor():
    sim = Simulation([[0.02, 0.6]], [1.0], floor=Floor(10.0))
    # the rocking mode in the groove is damped only through the normal dashpots
    # (the tangential springs have none), so wait for rest before judging
    reached, _ = relax(sim, EquilibriumCriteria(force_tolerance=1e-9, kinetic_tolerance=1e-18, weight_tolerance=1e-9))
    assert reached
    fx, fy = sim.floor_force()
    assert fy == pytest.approx(-MASS_D1, rel=1e-8)
    assert abs(fx) < 1e-8 * MASS_D1
    # it sits in the groove between two floor grains (centres 0.1 apart), just
    # below sqrt(0.55^2 - 0.05^2) by the static compression of the springs
    x, y = sim.positions[0]
    assert abs(((x + 5.0) / 0.1) % 1.0 - 0.5) < 1e-3
    assert 0.54 < y < np.sqrt(0.55**2 - 0.05**2)
    assert len(sim.contacts()["floor_i"]) == 2


def test_sliding_disk_ends_up_rolling_at_two_thirds():
    # angular momentum about the contact point, m R (R omega / 2 - v), is conserved
    # while the disk slides, so v - omega d/4 stays v0 and rolling (v = -omega d/2)
    # starts at v = 2/3 v0.  The floor is a row of d/10 disks: its bumps tilt the
    # normal force by a few degrees, which spoils both by up to ~1 % at v0 = 0.2.
    v0 = 0.2
    sim = Simulation([[0.0, 0.5477]], [1.0], params=Params(dt=2.5e-4), floor=Floor(20.0))
    sim.run(5.0)
    sim.set_velocities([[v0, 0.0]], [0.0])
    invariant = []
    while True:
        sim.step(5)
        v, w = sim.velocities[0, 0], sim.spins[0]
        invariant.append(v - 0.25 * w)
        if v + 0.5 * w <= 1e-3 * v0:
            break
    assert np.allclose(invariant, v0, rtol=1e-2)
    assert v / v0 == pytest.approx(ROLLING_SPEED_RATIO, rel=2e-2)
    # and it keeps rolling without slipping
    sim.run(2.0)
    v, w = sim.velocities[0, 0], sim.spins[0]
    assert abs(v + 0.5 * w) < 2e-2 * v0 and v > 0.5 * v0


def test_grain_over_the_hole_falls_through_and_the_rest_stays():
    floor = Floor(8.0, hole_width=1.2)
    sim = Simulation([[0.0, 0.8], [2.0, 0.6]], [1.0, 1.0], floor=floor)
    sim.run(6.0)
    assert sim.left_through_hole == 1 and sim.n == 1


def test_no_floor_means_no_floor_work():
    sim = Simulation([[0.0, 0.2]], [1.0], floor=None)
    sim.run(1.0)
    assert sim.floor_force() == (0.0, 0.0) and sim.contact_count == 0
    assert sim.positions[0, 1] < 0  # nothing to stop it, and nothing removes it


def test_touched_range_is_exactly_the_sites_within_reach():
    # the walk out from the nearest site must find the same sites as testing every site,
    # including at half-way points, past both ends of the lattice and below y = 0 (in the hole)
    from pilesim.core.floor import touched_range

    x_left, spacing, n_floor, reach = -5.0, 0.1, 101, 0.55
    rng = np.random.default_rng(4)
    sites = x_left + np.arange(n_floor) * spacing
    points = [(x, y) for x, y in zip(rng.uniform(-6.0, 6.0, 4000), rng.uniform(-0.6, 0.6, 4000))]
    points += [(x_left + (k + 0.5) * spacing, 0.545) for k in range(-3, n_floor + 2)]  # half-way
    points += [(-5.57, 0.1), (5.57, 0.1), (-5.6, 0.0), (0.0, 0.55), (0.0, -0.549999)]
    touching = 0
    for x, y in points:
        within = np.flatnonzero((x - sites) ** 2 + y * y < reach * reach)
        kmin, kmax = touched_range(x, y, reach, sites, x_left, 1.0 / spacing)
        if within.size == 0:
            assert kmax < kmin, (x, y)
        else:
            assert (kmin, kmax) == (within[0], within[-1]), (x, y)
            assert within.size == kmax - kmin + 1  # one run of sites
            touching += 1
    assert touching > 1000  # the sample really exercises contacts


@pytest.mark.parametrize("w", [0.5, 1.0, 2.25, 2.5, 2.75, 4.0, 4.25, 4.75, 7.0])
@pytest.mark.parametrize("length", [25.0, 50.0, 75.0, 125.0])
def test_the_exact_hole_is_w_wide_and_moves_two_disks_by_at_most_half_a_disk(w, length):
    from pilesim import Floor

    f = Floor(length, w)
    x, lattice, present = f.site_x(), Floor(length).site_x(), f.present().astype(bool)
    assert f.gap == pytest.approx(w, abs=1e-12)
    moved = np.flatnonzero(x != lattice)
    assert moved.size <= 2 and np.abs(x - lattice).max() <= 0.05 + 1e-12
    assert present[moved].all()  # the moved disks are the hole's borders
    assert np.all(np.diff(x) > 0)  # still in order: the floor walk's one run of sites holds
    # symmetric about x = 0, and no site left inside the hole
    assert sorted(np.round(-x[present][x[present] < 0], 9))[:3] == sorted(np.round(x[present][x[present] > 0], 9))[:3]
    assert not (present & (np.abs(x) < 0.5 * w)).any()


@pytest.mark.parametrize("w, gap", [(4.0, 3.9), (4.25, 4.3), (4.5, 4.5), (4.75, 4.7), (1.0, 0.9), (0.0, 0.0)])
def test_the_lattice_hole_is_the_gap_between_the_remaining_disks_edges(w, gap):
    # sites every 0.1 from -12.5; those with |x| < w/2 removed: at w = 4.25 the innermost left are at
    # +-2.2, whose edges (radius 0.05) leave 4.3 free
    from pilesim import Floor

    assert Floor(25.0, w, hole_edges="lattice").gap == pytest.approx(gap, abs=1e-9)
    assert Floor(25.0, w).gap == pytest.approx(w, abs=1e-12)


@pytest.mark.parametrize("w", [1.0, 1.25, 1.5, 1.75])
def test_a_disk_just_wider_than_the_exact_hole_rests_on_it_and_one_just_narrower_falls_through(w):
    # the hole is the free gap: a disk of diameter w + 0.02 released touching the two border disks
    # stays (each contact needs about 3 weights, 0.003 of overlap, and 0.01 would let it through);
    # w - 0.02 touches nothing and falls. The lattice hole at a whole w is only w - 0.1 wide: there
    # the narrower disk is caught too
    from pilesim import Floor

    for diameter, edges, stays in ((w + 0.02, "exact", True), (w - 0.02, "exact", False), (w - 0.02, "lattice", True)):
        floor = Floor(10.0, w, hole_edges=edges)
        border = 0.5 * (floor.gap + floor.grain_diameter)
        rest = np.sqrt(max((0.5 * diameter + 0.05) ** 2 - border**2, 0.0))
        sim = Simulation([[0.0, rest + 1e-3]], [diameter], params=Params(diameter_max=w + 0.02), floor=floor)
        sim.run(8.0)
        if stays and (edges == "exact" or w == round(w)):
            assert sim.n == 1 and sim.left_through_hole == 0 and abs(sim.positions[0, 0]) < 1e-9, (diameter, edges)
        elif not stays:
            assert sim.n == 0 and sim.left_through_hole == 1, (diameter, edges)


def test_touched_range_finds_the_sites_within_reach_across_moved_border_disks():
    from pilesim import Floor
    from pilesim.core.floor import touched_range

    for w in (1.0, 2.25, 2.75):
        floor = Floor(10.0, w)
        sites, reach = floor.site_x(), 0.55
        rng = np.random.default_rng(5)
        edge = 0.5 * (w + 0.1)
        for x, y in zip(rng.uniform(-edge - 0.7, edge + 0.7, 4000), rng.uniform(-0.6, 0.6, 4000)):
            within = np.flatnonzero((x - sites) ** 2 + y * y < reach * reach)
            kmin, kmax = touched_range(x, y, reach, sites, floor.x_left, 10.0)
            if within.size == 0:
                assert kmax < kmin, (w, x, y)
            else:
                assert (kmin, kmax) == (within[0], within[-1]), (w, x, y)
