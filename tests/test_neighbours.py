"""Cell list + Verlet list: same contacts as brute force, history survives rebuilds and growth."""

import numpy as np

from pilesim import Floor, Params, Simulation
from pilesim.equilibrium import EquilibriumCriteria, relax


def _dense(rng, n=120):
    pos = np.array([[i * 1.0, j * 0.9] for i in range(12) for j in range(10)], float)[:n]
    pos[:, 1] += 0.6
    return pos + rng.uniform(-0.02, 0.02, pos.shape), rng.uniform(0.95, 1.05, len(pos[:n]))


def test_verlet_list_finds_every_pair_within_the_cutoff(rng):
    pos, d = _dense(rng)
    p = Params(gravity=0.0)
    sim = Simulation(pos, d, params=p)
    n = sim.n
    listed = sim.neighbour_pairs()
    r = np.sqrt(((pos[:, None] - pos[None]) ** 2).sum(-1))
    cut = 0.5 * (d[:, None] + d[None]) + p.skin
    brute = {(i, j) for i in range(n) for j in range(i + 1, n) if r[i, j] < cut[i, j]}
    assert listed == brute


def test_growing_the_rows_changes_nothing(rng):
    pos, d = _dense(rng)
    a = Simulation(pos, d, floor=Floor(14.0), neighbour_capacity=1)  # rows overflow and grow
    b = Simulation(pos, d, floor=Floor(14.0), neighbour_capacity=32)
    a.run(3.0)
    b.run(3.0)
    assert a.kernel_state[1].nbr.shape[1] > 1
    assert np.array_equal(a.positions, b.positions) and np.array_equal(a.spins, b.spins)


def _little_heap():
    # a 3-2-1 pyramid on the floor: friction holds the bottom grains in place
    pos = [[-1.05, 0.6], [0.0, 0.6], [1.05, 0.6], [-0.525, 1.5], [0.525, 1.5], [0.0, 2.4]]
    sim = Simulation(pos, [1.0, 0.98, 1.02, 0.99, 1.01, 1.0], floor=Floor(8.0), name="little heap")
    reached, _ = relax(sim, EquilibriumCriteria())
    assert reached
    return sim


def test_static_heap_held_by_friction_stays_at_rest_across_rebuilds():
    sim = _little_heap()
    before = sim.positions
    springs = sim.contacts()
    assert np.any(springs["pair_spring"] != 0) and np.any(springs["floor_spring"] != 0)
    for _ in range(200):  # 200 forced rebuilds over 10 time units
        sim.rebuild_neighbours()
        sim.run(0.05)
    assert np.max(np.abs(sim.positions - before)) < 1e-6
    after = sim.contacts()
    for key in ("pair_i", "pair_j", "floor_i", "floor_site"):
        assert np.array_equal(after[key], springs[key])
    assert np.allclose(after["pair_spring"], springs["pair_spring"], rtol=1e-6, atol=1e-9)


def test_frictionless_heap_collapses():
    # the same pyramid without friction cannot stand: the history is what holds it
    pos = [[-1.05, 0.6], [0.0, 0.6], [1.05, 0.6], [-0.525, 1.5], [0.525, 1.5], [0.0, 2.4]]
    sim = Simulation(pos, [1.0, 0.98, 1.02, 0.99, 1.01, 1.0], params=Params(mu=0.0), floor=Floor(8.0))
    sim.run(10.0)
    assert np.max(sim.positions[:, 1]) < 2.0
