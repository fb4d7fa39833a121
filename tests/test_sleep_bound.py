"""The bound on what sleeping grains could save: a still grain counts, a moving one does not, and
measuring it leaves the pile as the bank has it."""

import numpy as np
import pytest

from pilesim import Floor, Params, Simulation
from pilesim.deposition import deposit
from pilesim.verification.sleep_bound import _sampled, _Sampler, sleep_bound


def _sample_every(sim, sampler, samples):
    for _ in range(samples):
        sim.step(sampler.sample_steps)
        sampler.sample(sim, sampler.sample_steps)


def test_a_grain_at_rest_in_a_groove_is_still_and_a_falling_one_is_not():
    # one grain settled in a groove of the floor, one falling freely from high above: after the
    # rest samples, every interval of the first counts as asleep and none of the second
    sim = Simulation([[0.05, 0.5475], [3.0, 40.0]], [1.0, 1.0], floor=Floor(10.0))
    sim.run(20.0)  # the first grain settles; the second is still in the air (it falls 40 in 8.9)
    sim = Simulation([[0.05, sim.positions[0, 1]], [3.0, 60.0]], [1.0, 1.0], floor=Floor(10.0))
    sim.run(5.0)
    sampler = _Sampler(speeds=(1e-3,), forces=(1e-3,), rest_samples=2, sample_steps=50)
    _sample_every(sim, sampler, 10)
    assert sim.positions[1, 1] > 1.0  # still falling
    # 10 samples of 2 grains: the first sample has no previous force, so its streak starts at the
    # second; the rest grain counts from the fourth sample on (streak > 2): 7 intervals of 50 steps
    assert sampler.totals == {0: 2 * 10 * 50.0}
    assert sampler.asleep[(0, 0)] == pytest.approx(7 * 50.0)


def test_a_grain_whose_load_changes_is_not_still():
    # a grain at rest on the floor with a second one dropped onto it: the load changes, no sleep
    sim = Simulation([[0.05, 0.5475], [0.05, 1.6]], [1.0, 1.0], floor=Floor(10.0))
    sampler = _Sampler(speeds=(1e-1,), forces=(1e-3,), rest_samples=0, sample_steps=20)
    _sample_every(sim, sampler, 10)  # 200 steps: the upper grain hits the lower one
    assert sampler.asleep.get((0, 0), 0.0) < 0.5 * sampler.totals[0]


def test_measuring_the_bound_leaves_the_pile_as_the_bank_has_it():
    p = Params(clip_tensile=True, diameter_min=0.9134, diameter_max=1.0866)
    plain = deposit(10.0, 3, p)
    sampler = _Sampler((1e-3,), (1e-2,), 2, 200)
    with _sampled(sampler):
        sampled = deposit(10.0, 3, p)
    assert sampled.n == plain.n
    assert np.array_equal(sampled.grains["x"].to_numpy(), plain.grains["x"].to_numpy())
    assert len(sampler.stage_dt) == 2  # the rain, then the relaxation at its own step


def test_the_bound_is_the_grain_steps_over_those_left_awake():
    t = sleep_bound(Params(), lengths=(10.0,), piles=(1,), speeds=(1e-2, 1e-4), forces=(1e-1,))
    assert set(t["stage"]) == {"rain", "relaxation"} and len(t) == 4
    for _, g in t.groupby("speed"):
        total, asleep = g["grain_steps"].sum(), g["still_grain_steps"].sum()
        assert g["deposition_bound"].iloc[0] == pytest.approx(total / (total - asleep))
        assert (g["still_grain_steps"] <= g["grain_steps"]).all()
    # a looser speed threshold never finds fewer still grain-steps
    loose, strict = (t[t["speed"] == s]["still_grain_steps"].sum() for s in (1e-2, 1e-4))
    assert loose >= strict


@pytest.mark.parametrize("piles", [(0,), (1, 1)])
def test_a_length_without_a_pile_is_refused_before_any_deposition(piles):
    with pytest.raises(ValueError, match="one pile count of at least 1 per L"):
        sleep_bound(lengths=(3.0,), piles=piles)
