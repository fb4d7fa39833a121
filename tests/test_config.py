"""Configuration helpers: one spelling per width, whole chunks, errors naming the key."""

import pytest

from pilesim.config import check_config, format_width, make_discharge, pile_chunks, width_grid


def test_width_has_one_spelling():
    assert format_width(3) == format_width(3.0) == format_width(3.00000001) == "3.0"
    assert format_width(2.2) == "2.2" and format_width(4.25) == "4.25"


def test_width_grid_is_exact_and_includes_max():
    grid = width_grid({"min": 1.0, "max": 7.0, "step": 0.2})
    assert len(grid) == 31 and grid[0] == 1.0 and grid[-1] == 7.0 and grid[11] == 3.2


def test_chunks_are_whole_and_stable():
    assert pile_chunks(6, 2) == [[0, 1], [2, 3], [4, 5]]
    assert pile_chunks(8, 2)[:3] == pile_chunks(6, 2)  # adding piles adds chunks, changes none


def _config(**changes):
    base = {"lengths": [10], "widths": {"min": 1.0, "max": 3.0, "step": 1.0}, "piles": {10: 4}, "chunk_size": 2,
            "seed": 1}
    base.update(changes)
    return base


@pytest.mark.parametrize(
    "changes,key",
    [({"piles": {10: 3}}, "piles"), ({"piles": {20: 4}}, "piles"), ({"params": {"kn": -1}}, "params"),
     ({"params": {"mu": "lots"}}, "params"), ({"deposition": {"min_layers": 0}}, "deposition"),
     ({"widths": {"min": 5, "max": 1, "step": 1}}, "widths"), ({"lengths": [-5]}, "lengths")],
)
def test_bad_values_name_their_key(changes, key):
    with pytest.raises(ValueError, match=f"'{key}'"):
        check_config(_config(**changes))


def test_discharge_equilibrium_overrides_merge_with_its_defaults():
    p = make_discharge({"equilibrium": {"max_time": 10.0}})
    assert p.equilibrium.max_time == 10.0 and p.equilibrium.force_tolerance == 1e-3
    # the protocol itself merges onto its own (discharge) criteria, not the bank's
    from pilesim import DepositionProtocol, DischargeProtocol

    assert DischargeProtocol.from_dict({"equilibrium": {"max_time": 10.0}}) == p
    assert DepositionProtocol.from_dict({"equilibrium": {"max_time": 10.0}}).equilibrium.force_tolerance == 1e-5


def test_scaled_criteria_scale_the_three_thresholds_only():
    from pilesim import EquilibriumCriteria

    c = EquilibriumCriteria().scaled(10.0)
    assert (c.force_tolerance, c.kinetic_tolerance, c.weight_tolerance) == pytest.approx((1e-4, 1e-13, 1e-4))
    assert c.max_time == EquilibriumCriteria().max_time and c.confirmations == EquilibriumCriteria().confirmations
