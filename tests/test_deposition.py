"""Deposition: the rain, its stop rule, equilibrium, and reproducibility."""

import dataclasses

import numpy as np
import pytest

from pilesim import Params
from pilesim.deposition import (
    DepositionProtocol,
    deposit,
    draw_layer,
    heap_count,
    layer_grains,
    pile_rng,
    rain,
)
from pilesim.equilibrium import EquilibriumCriteria, equilibrium_figures, is_static
from pilesim.params import Floor
from pilesim.pile import restore
from pilesim.simulation import Simulation


@pytest.fixture(scope="module")
def pile25():
    return deposit(25.0, seed=11, pile_id=3)


def test_layer_is_half_the_floor_at_random_without_overlap():
    rng = pile_rng(1, 75.0, 0)
    x, d = draw_layer(rng, 75.0, 38, 0.95, 1.05)
    assert len(x) == 38 and np.all(np.abs(x) <= 37.5) and np.all((d >= 0.95) & (d <= 1.05))
    order = np.argsort(x)
    gaps = np.diff(x[order]) - 0.5 * (d[order][1:] + d[order][:-1])
    assert np.all(gaps >= 0)


@pytest.mark.parametrize(
    ("length", "grains"), [(24.0, 12), (25.0, 13), (50.0, 25), (75.0, 38), (100.0, 50), (125.0, 63)]
)
def test_a_layer_is_the_fewest_grains_that_cover_half_the_floor_at_odd_and_even_length(length, grains):
    # ceil(L/2) grains of mean diameter 1 cover at least L/2; one grain fewer covers less than half.
    # Python's round(L/2) gave 12 at L = 25 but 38 at L = 75 and 62 at L = 125 (half to even)
    assert layer_grains(length) == grains
    assert grains >= length / 2 > grains - 1


# the study's protocol: the calibration's choice of params, the default rain
STUDY = Params(clip_tensile=True, diameter_min=0.9134, diameter_max=1.0866)


@pytest.mark.parametrize("length", [25.0, 50.0, 125.0])
def test_every_layer_is_released_at_y_equal_to_the_floor_length(length):
    # the paper: "released from rest, from a height equal to the base length, layer by layer". The
    # whole rain, every layer recorded (the relaxation cut short: only the rain is under test here).
    # Up to 0.5.0 the release climbed about d/2 a layer (25 -> 49.1 at L = 25, 125 -> 176.9 at 125),
    # the spacing rule counting the previous layer, still in flight, as if it were the heap
    quick = DepositionProtocol(equilibrium=EquilibriumCriteria(max_time=0.01))
    with pytest.warns(RuntimeWarning, match="no static equilibrium"):
        pile = deposit(length, 2010, STUDY, quick, pile_id=0)
    layers = pile.meta["rain_layers"]
    assert pile.meta["rain_stop"] == "stationary" and len(layers["release_height"]) == pile.meta["layers"] >= 20
    assert layers["release_height"] == [length] * pile.meta["layers"]
    # one layer every 1/f from t = 0, each of the rule's grains
    interval = np.sqrt(2 * STUDY.diameter_max / STUDY.gravity)
    assert np.allclose(layers["time"], interval * np.arange(pile.meta["layers"]), rtol=0, atol=1e-12)
    assert (
        layers["grains"]
        == [layer_grains(length)] * pile.meta["layers"]
        == [pile.meta["grains_per_layer"]] * len(layers["grains"])
    )


def test_on_a_floor_a_few_grains_long_the_release_rises_with_the_heap_and_never_falls():
    # L = 3: the heap soon stands higher than L - d_max, and the spacing rule lifts the release to
    # d_max above its top; it never falls back below the layer before, which is still in flight (a
    # lower release would put the two layers closer than 1/f spaces them: an overlap of 0.48 at L = 2)
    pile = deposit(3.0, 4, protocol=DepositionProtocol(min_layers=30, max_layers=30))
    release = np.array(pile.meta["rain_layers"]["release_height"])
    assert release[0] == 3.0 and release.max() > 3.0 + 0.5
    assert np.all(np.diff(release) >= 0)


def test_a_rain_faster_than_one_layer_per_fall_clears_the_layer_in_flight():
    # at twice the rate a layer has fallen only d_max/4 when the next is due: released at y = L the
    # two would overlap by up to 3/4 of a diameter (a StabilityError at L = 10, seed 7, 0.6.0's
    # first rule); each release clears the centres of the layer before by d_max
    params = Params()
    interval = 0.5 * np.sqrt(2 * params.diameter_max / params.gravity)
    quick = DepositionProtocol(layer_interval=interval, equilibrium=EquilibriumCriteria(max_time=0.01))
    with pytest.warns(RuntimeWarning, match="no static equilibrium"):
        pile = deposit(10.0, 7, params, quick, pile_id=0)
    layers = pile.meta["rain_layers"]
    t, r = np.array(layers["time"]), np.array(layers["release_height"])
    below = r[:-1] - 0.5 * params.gravity * np.diff(t) ** 2  # the layer before's centres at each release
    assert np.all(r[1:] >= below + params.diameter_max - 1e-9)
    assert r.max() > 10.0 + 0.5  # at this rate the rule binds


def test_the_rain_ends_with_every_released_grain_landed():
    # the last layers strike the heap at the rain's own step, not the relaxation's
    params = Params()
    sim = Simulation(np.zeros((0, 2)), np.zeros(0), params=params, floor=Floor(20.0), capacity=40)
    out = rain(sim, pile_rng(3, 20.0, 0), 20.0, 10, params, DepositionProtocol(min_layers=4, max_layers=4))
    assert out["layers"] == 4 and sim.n > 0
    assert heap_count(sim) == sim.n  # no grain is left in free fall


def test_the_heap_is_every_grain_not_in_exact_free_fall():
    # free fall as the rain inserts it: no sideways speed, no spin, moving down. A grain at rest,
    # one nudged sideways, one spun and one moving up have all touched something (or been set so)
    sim = Simulation(
        [[0.0, 5.0], [2.0, 1.0], [4.0, 2.5], [6.0, 0.5], [8.0, 3.0], [-3.0, 9.0]],
        [1.0, 0.98, 1.02, 0.96, 1.04, 1.0],
        params=Params(),
        velocities=[[0.0, -1.0], [0.0, 0.0], [1e-9, -1.0], [0.0, -0.5], [0.0, 0.3], [0.0, -2.0]],
        spins=[0.0, 0.0, 0.0, 1e-9, 0.0, 0.0],
    )
    count, top = sim.landed_figures()
    assert count == heap_count(sim) == 4
    assert top == 3.0 + 0.5 * 1.04  # the grain moving up is the highest of the heap
    empty = Simulation(np.zeros((0, 2)), np.zeros(0), params=Params())
    assert empty.landed_figures() == (0, -np.inf)


def test_pile_is_static_by_all_four_criteria(pile25):
    assert pile25.meta["equilibrium"] is True
    f = pile25.meta["equilibrium_figures"]
    c = EquilibriumCriteria()
    assert f["max_force"] <= c.force_tolerance and f["kinetic_per_grain"] <= c.kinetic_tolerance
    assert f["weight_mismatch"] <= c.weight_tolerance and f["sliding"] == 0
    assert pile25.meta["rain_stop"] == "stationary"
    assert 20 < pile25.n < 150 and np.all(pile25.grains["y"] > 0)
    # the springs that hold it up are recorded, on pairs and on the floor
    assert (pile25.pair_contacts()["spring"] != 0).any() and (pile25.floor_contacts()["spring"] != 0).any()


def test_the_restored_pile_is_static_too(pile25):
    sim = restore(pile25)
    assert is_static(equilibrium_figures(sim), EquilibriumCriteria(force_tolerance=2e-5, kinetic_tolerance=1e-14))


def test_same_call_gives_a_bit_identical_pile(pile25):
    again = deposit(25.0, seed=11, pile_id=3)
    assert again.grains.equals(pile25.grains) and again.contacts.equals(pile25.contacts)


def test_streams_depend_on_seed_length_and_pile_only():
    a = pile_rng(5, 50.0, 2).random(4)
    assert np.array_equal(a, pile_rng(5, 50.0, 2).random(4))
    for other in (pile_rng(6, 50.0, 2), pile_rng(5, 75.0, 2), pile_rng(5, 50.0, 3)):
        assert not np.array_equal(a, other.random(4))


@pytest.mark.parametrize("length", [10.0, 25.0])
def test_skipping_the_free_fall_changes_nothing_where_trajectories_compare(length):
    # two layers: the grains land and settle; inserting them late at their exact
    # free-fall state only changes round-off (amplified to ~1e-7 by the contacts). Relaxed at the
    # rain's step: what is compared is the shortcut, not how a coarser relaxation amplifies round-off
    rain = DepositionProtocol(max_layers=2, relax_dt_safety=None, rain_dt_safety=None)
    a = deposit(length, 7, protocol=rain)
    b = deposit(length, 7, protocol=dataclasses.replace(rain, simulate_free_fall=True))
    assert a.n == b.n
    # grains may be inserted in another order: compare the piles as sets (sorted by x)
    ga = a.grains.sort_values("x").to_numpy()
    gb = b.grains.sort_values("x").to_numpy()
    assert np.max(np.abs(ga - gb)) < 1e-5


def test_hard_cap_is_flagged_and_warned():
    proto = DepositionProtocol(max_layers=3, equilibrium=EquilibriumCriteria(max_time=0.5))
    with pytest.warns(RuntimeWarning, match="no static equilibrium"):
        pile = deposit(10.0, 1, protocol=proto)
    assert pile.meta["equilibrium"] is False


def test_frictionless_piles_are_tiny_and_nothing_fails():
    pile = deposit(15.0, 2, params=Params(mu=0.0), protocol=DepositionProtocol(min_layers=5, max_layers=15))
    # without friction nothing holds a slope: a single layer at most
    assert pile.n <= 15 and np.all(pile.grains["y"] < 1.0)


def test_floor_too_short_to_hold_a_grain_gives_an_empty_pile():
    # L < d/10: one floor grain, and a disk cannot rest on a single one
    pile = deposit(0.05, 1, protocol=DepositionProtocol(min_layers=3, max_layers=5))
    assert pile.n == 0 and pile.meta["equilibrium"] is True


@pytest.mark.parametrize("length", [-1.0, 0.0, float("nan"), float("inf")])
def test_bad_length(length):
    with pytest.raises(ValueError, match="L must be"):
        deposit(length, 1)


@pytest.mark.parametrize("seed", [1.5, None, -1, True, "3"])
def test_a_seed_that_is_not_a_whole_number_is_refused_by_name(seed):
    # 1.5 used to give the pile of seed 1 silently
    with pytest.raises(ValueError, match="seed must be an integer >= 0"):
        deposit(5.0, seed)


def test_a_bad_pile_id_is_refused_by_name():
    with pytest.raises(ValueError, match="pile_id must be an integer >= 0"):
        deposit(5.0, 1, pile_id=-2)


def test_deposit_without_gravity_is_refused():
    from pilesim import Params

    with pytest.raises(ValueError, match="gravity > 0"):
        deposit(5.0, 1, Params(gravity=0.0))


def test_the_worst_rain_impact_of_the_paper_fits_inside_the_overlap_guard():
    # L = 125, pile 10: the second layer lands at 15.8 d/t on grains resting on the floor and a
    # grain is squeezed by 0.255 of a diameter (it stopped the run under the old 0.25 guard); a lone
    # head-on impact at that speed on a grain held fixed would reach v0 / (e omega0) = 0.18 only
    # (the scene as found: the rain at 0.08 of the stability bound, where it was found)
    rain = DepositionProtocol(max_layers=3, min_layers=3, rain_dt_safety=0.08)
    pile = deposit(125.0, 2010, protocol=rain, pile_id=10)
    # the run itself is the check (an overlap beyond the guard stops it with a StabilityError); the
    # impact is a real one, deeper than any resting contact, and inside the guard
    assert 0.1 < pile.meta["peak_overlap"] < Params().max_overlap
