"""Discharge: the observables and the extreme cases (a closed hole, a hole as wide as the floor, ...)."""

import numpy as np
import pytest

from pilesim import Params
from pilesim.deposition import DepositionProtocol, deposit
from pilesim.discharge import DischargeProtocol, centre_height, discharge


@pytest.fixture(scope="module")
def pile():
    return deposit(25.0, seed=21)


def test_discharge_never_modifies_the_bank_pile(pile):
    grains, contacts = pile.grains.copy(), pile.contacts.copy()
    discharge(pile, 3.0)
    assert pile.grains.equals(grains) and pile.contacts.equals(contacts)


def test_no_hole_no_avalanche_and_the_height_is_unchanged(pile):
    r = discharge(pile, 0.0, protocol=DischargeProtocol(detect_arch=True))
    g = pile.grains
    assert r.avalanche_size == 0 and r.side_losses == 0 and r.stopped_by == "equilibrium"
    assert r.centre_height == pytest.approx(centre_height(g["x"], g["y"], g["d"]), abs=1e-6)
    assert r.arch is None


def test_hole_wider_than_the_floor_empties_the_pile(pile):
    r = discharge(pile, 30.0)
    assert r.avalanche_size + r.side_losses == pile.n and r.centre_height == 0.0 and len(r.grains) == 0


def test_hole_narrower_than_the_smallest_grain_lets_nothing_through(pile):
    # w = 0.9: the floor disks left at +-0.5 leave a gap of 0.9, less than d_min = 0.95
    r = discharge(pile, 0.9)
    assert r.avalanche_size == 0


def test_a_wide_hole_discharges_and_the_counts_add_up(pile):
    r = discharge(pile, 6.0)
    assert r.avalanche_size > 0 and r.stopped_by == "equilibrium"
    assert r.avalanche_size + r.side_losses + len(r.grains) == pile.n
    row = r.row()
    assert row["centre_height_over_L"] == pytest.approx(r.centre_height / 25.0)


@pytest.mark.parametrize("w", [2.25, 4.0])
def test_every_row_records_the_hole_as_built_which_is_w(pile, w):
    # the exact hole: the free gap between the remaining floor disks' edges is w (the lattice hole of
    # 0.3.0 was 2.3 and 3.9 wide at these widths), so the fits, made against w, are made against it
    assert discharge(pile, w).row()["hole_gap"] == pytest.approx(w, abs=1e-12)
    lattice = DischargeProtocol(hole_edges="lattice")
    assert discharge(pile, w, protocol=lattice).row()["hole_gap"] == pytest.approx({2.25: 2.3, 4.0: 3.9}[w])
    with pytest.raises(ValueError, match="hole_edges"):
        DischargeProtocol(hole_edges="wide")


def test_blocked_outlet_has_an_arch_anchored_on_both_sides(pile):
    arches = 0
    for w in (1.5, 2.0, 2.5, 3.0):
        r = discharge(pile, w, protocol=DischargeProtocol(detect_arch=True))
        if r.arch is None:
            continue
        arches += 1
        g = r.grains.set_index("grain").loc[r.arch]
        assert g["x"].iloc[0] < -w / 2 + 0.6 and g["x"].iloc[-1] > w / 2 - 0.6  # feet at the hole's edges
        assert np.any(np.abs(g["x"]) < w / 2)  # it passes over the hole
        assert r.centre_height > 0  # and the heap stands above it
    assert arches >= 1


def test_empty_pile_is_handled():
    empty = deposit(0.05, 1, protocol=DepositionProtocol(min_layers=3, max_layers=5))
    r = discharge(empty, 0.03)
    assert (r.avalanche_size, r.side_losses, r.centre_height, r.arch) == (0, 0, 0.0, None)


def test_frictionless_discharge_runs():
    p = deposit(15.0, 2, params=Params(mu=0.0), protocol=DepositionProtocol(min_layers=5, max_layers=15))
    r = discharge(p, 2.0)
    assert r.stopped_by == "equilibrium"


@pytest.mark.parametrize("w", [-1.0, float("nan"), float("inf"), "3"])
def test_bad_width(pile, w):
    with pytest.raises(ValueError, match="outlet width"):
        discharge(pile, w)


@pytest.mark.parametrize("not_a_pile", [None, 3, "results/L75/piles/chunk0.parquet"])
def test_discharge_of_something_that_is_not_a_pile_names_the_argument(not_a_pile):
    with pytest.raises(TypeError, match="pile must be a pilesim.Pile"):
        discharge(not_a_pile, 3.0)


def test_a_discharge_that_stops_when_its_answer_is_known_agrees_with_the_strict_one(pile):
    # the hole's neighbourhood at rest fixes s and h; the strict rule waits for the whole heap
    strict = DischargeProtocol()
    early = DischargeProtocol(stop="answer")
    for w in (2.0, 4.0, 6.0):
        a, b = discharge(pile, w, protocol=strict), discharge(pile, w, protocol=early)
        assert b.avalanche_size == a.avalanche_size and abs(b.centre_height - a.centre_height) <= 1e-3
        assert b.steps <= a.steps and b.stopped_by == "equilibrium"


def test_the_stop_rule_study_measures_the_candidate_inside_the_strict_run():
    from pilesim.verification.stop_rule import bound_by_length, stop_rule_study, summary

    t = stop_rule_study([12.0], [0.0, 3.0], piles=1, seed=3, margins=(3.0,), creep=(1e-3,))
    assert len(t) == 4 and (t["steps_early"] <= t["steps_strict"]).all()
    assert (t["grain_steps_early"] <= t["grain_steps_strict"]).all()
    no_hole = t[(t["w"] == 0.0) & (t["rule"] == "near_centre")].iloc[0]
    assert no_hole["s_early"] == no_hole["s_strict"] == 0 and no_hole["saving"] >= 0
    # a bank pile is at rest to 1e-6 d: with no hole its answer is known before the first step
    assert no_hole["steps_known"] == 0 and no_hole["known_saving"] == 1.0
    assert (t["steps_known"] <= t["steps_strict"]).all() and (t["grain_steps_known"] <= t["grain_steps_strict"]).all()
    s = summary(t)
    assert list(s.columns) == [
        "rule",
        "threshold",
        "discharges",
        "same_s",
        "same_s_and_h",
        "h_within_1e-3",
        "worst_h_gap",
        "step_saving",
        "grain_step_saving",
        "known_step_saving",
        "known_grain_step_saving",
    ]
    b = bound_by_length(t)
    assert list(b["L"]) == [12.0, "all"] and list(b["discharges"]) == [2, 2]
    # a bank pile at rest creeps by nothing: with no hole the creep rule stops at its first chance,
    # the second check after the start (the first has no earlier positions to compare with)
    creep = t[(t["w"] == 0.0) & (t["rule"] == "creep")].iloc[0]
    assert creep["s_early"] == 0 and creep["h_gap"] <= 1e-6 and 0 < creep["steps_early"] <= creep["steps_strict"]


def test_the_answer_is_known_from_the_first_check_after_which_s_and_h_never_move():
    from pilesim.verification.stop_rule import answer_known

    # (steps, grains, s, h): s reaches 2 at step 200 with h within 1e-3 of the final 3.0 from then on
    trace = [(0, 10, 0, 5.0), (100, 10, 1, 4.0), (200, 9, 2, 3.0005), (300, 9, 2, 3.0)]
    assert answer_known(trace, 2, 3.0, 400, 9) == (200, 2000.0, 3800.0)
    # an h that leaves the answer and comes back is not known until it is back for good
    trace = [(0, 5, 2, 3.0), (100, 5, 2, 3.5), (200, 5, 2, 3.0)]
    assert answer_known(trace, 2, 3.0, 300, 5)[0] == 200
    # an answer that changes at the very end (the last grain out during the final stretch)
    assert answer_known([(0, 5, 0, 3.0), (100, 5, 0, 3.0)], 1, 3.0, 150, 4) == (150, 750.0, 750.0)


def test_the_grain_steps_of_a_run_charge_each_stretch_the_grains_at_its_start():
    from pilesim.discharge import grain_steps_at

    # (steps, grains): 100 steps of 10 grains, 50 of 7, 250 of 7; the start owes nothing
    assert list(grain_steps_at([(0, 10), (100, 7), (150, 7), (400, 3)])) == [0.0, 1000.0, 1350.0, 3100.0]
    assert list(grain_steps_at([(0, 4)])) == [0.0]


def test_an_unknown_stop_rule_is_refused():
    with pytest.raises(ValueError, match="stop must be 'static' or 'answer'"):
        DischargeProtocol(stop="soon")


def test_the_discharge_time_step_is_its_own_and_the_pile_keeps_its_own(pile):
    from pilesim.discharge import discharge_params

    bank = Params.from_dict(pile.meta["params"])
    assert discharge_params(pile, None, DischargeProtocol(dt_safety=None)) == bank
    own = discharge_params(pile, None, DischargeProtocol(dt_safety=0.16))
    assert own.dt_safety == 0.16 and own.time_step() == pytest.approx(2 * bank.time_step())
    # an explicit step wins over any safety factor, as everywhere
    explicit = discharge_params(pile, Params(dt=1e-3), DischargeProtocol(dt_safety=0.16))
    assert explicit.time_step() == 1e-3
    coarse = discharge(pile, 3.0, protocol=DischargeProtocol(dt_safety=0.16))
    fine = discharge(pile, 3.0, protocol=DischargeProtocol(dt_safety=0.08))
    # twice the step: each step covers twice the physical time (the two runs are two trajectories
    # of a chaotic flow, so their durations, and with them their step counts, differ: at L = 25,
    # w = 3 one lets 9 grains out, the other 20)
    assert coarse.duration / coarse.steps == pytest.approx(2 * fine.duration / fine.steps, rel=1e-9)


@pytest.mark.parametrize("bad", [0.0, 1.0, -0.1, float("nan"), True])
def test_a_discharge_time_step_outside_the_bound_is_refused(bad):
    with pytest.raises(ValueError, match="dt_safety must be None or in"):
        DischargeProtocol(dt_safety=bad)
