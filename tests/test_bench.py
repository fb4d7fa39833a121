"""The benchmark commands print what they claim, as JSON (speed is measured there, never asserted)."""

import json
import subprocess
import sys


def test_the_api_workload_runs_the_public_api_and_reports_its_size():
    proc = subprocess.run(
        [sys.executable, "-m", "pilesim.bench", "--workload", "--lengths", "10", "--piles", "2", "--widths", "2", "3"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    out = json.loads(proc.stdout)
    assert out["benchmark"] == "api_workload"
    assert out["spec"] == {"lengths": [10.0], "piles": 2, "widths": [2.0, 3.0]}
    assert out["answers"] == 4 and out["wall_s"] > 0


def test_the_skin_costs_cover_every_stage_length_and_skin():
    from pilesim.bench import skin_costs

    out = skin_costs([10.0], [0.3, 0.5], [2.0], piles=1, rounds=1)
    rows = {(r["stage"], r["L"], r["skin"]): r for r in out["rows"]}
    assert set(rows) == {(stage, 10.0, skin) for stage in ("deposition", "discharge") for skin in (0.3, 0.5)}
    assert all(r["ns_per_grain_step"] > 0 for r in rows.values())
    # the reference is the first skin: its own ratio is exactly 1
    assert rows[("deposition", 10.0, 0.3)]["ratio_to_first_skin"] == 1.0
    assert rows[("discharge", 10.0, 0.3)]["ratio_to_first_skin"] == 1.0


def test_grains_per_step_weighs_each_interval_by_its_steps():
    from pilesim.bench import grains_per_step

    # 100 grains for 1000 steps, then 40 for 9000 steps: 46 a step, where the mean of the first and
    # last counts would say 70
    assert grains_per_step([0, 1000, 1000, 10000], [100, 100, 40, 40]) == 46.0
    # between two checks the count is taken to fall linearly
    assert grains_per_step([0, 10], [100, 80]) == 90.0
    assert grains_per_step([0], [7]) == 7.0


def test_the_time_split_of_a_clog_and_of_a_drain():
    from pilesim.bench import discharge_split

    out = discharge_split([15.0], [0.0, 7.0])
    closed, open_ = out["rows"]
    # a floor with no hole loses no grain: every step moves all of them, and no step is of the flow
    assert closed["avalanche_size"] == 0 and closed["side_losses"] == 0
    assert closed["grains_per_step"] == closed["grains"] and closed["flow_steps"] == 0
    # a wide hole drains: the steps moved fewer grains than the pile's, more than those left
    left = open_["grains"] - open_["avalanche_size"] - open_["side_losses"]
    assert open_["avalanche_size"] > 0 and left < open_["grains_per_step"] < open_["grains"]
    assert open_["flow_steps"] + open_["settling_steps"] == open_["steps"] and open_["flow_steps"] > 0


def test_the_large_n_benchmark_reports_each_size_against_the_first():
    """``--large-n`` on two small sizes: one row per L, the grains growing with L, every cost per
    grain-step and per grain finite and positive, the first row's ratios exactly 1 and the second's
    the quotient of the two rows."""
    proc = subprocess.run(
        [sys.executable, "-m", "pilesim.bench", "--large-n", "15", "25"], capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    first, second = out["rows"]
    assert (first["L"], second["L"]) == (15.0, 25.0) and second["grains"] > first["grains"] > 0
    for r in (first, second):
        for key in ("ns_per_grain_step", "forces_ns_per_grain", "rebuild_ns_per_grain", "peak_memory_bytes_per_grain"):
            assert 0 < r[key] < float("inf")
        assert 0 <= r["check_share"] < 1 and r["grains_per_step"] <= r["grains"]
    assert set(first["ratio_to_first"].values()) == {1.0}
    ratio = second["ratio_to_first"]["ns_per_grain_step"]
    assert ratio == second["ns_per_grain_step"] / first["ns_per_grain_step"]


def test_a_size_whose_default_rain_is_unstable_is_named_and_measured_from_a_lower_release(monkeypatch):
    """A StabilityError of the default rain at one L is reported in that size's row, and the size is
    measured on a pile rained from min(125, L) instead; a size whose second rain stops too is named
    with both errors and holds no costs (forced here with release heights at L = 25)."""
    from pilesim import deposition
    from pilesim.bench import large_n as bench
    from pilesim.errors import StabilityError

    real = deposition.deposit
    refused = {"default": {25.0}, "any": set()}

    def deposit(length, seed, params=None, protocol=None, *, pile_id=0):
        default = protocol is None or protocol.release_height is None
        if length in refused["any"] or (default and length in refused["default"]):
            raise StabilityError(f"scene 'deposit L={length:g}' unstable: grain 1 overlaps grain 2 by 0.31")
        return real(length, seed, params, protocol, pile_id=pile_id)

    monkeypatch.setattr(deposition, "deposit", deposit)
    first, second = bench.large_n((15.0, 25.0))["rows"]
    assert "default_rain_error" not in first and first["release_height"] == 15.0
    assert second["release_height"] == 25.0 and "overlaps grain 2 by 0.31" in second["default_rain_error"]
    assert second["grains"] > first["grains"] and 0 < second["deposit_peak_overlap"] < 0.29
    assert second["ratio_to_first"]["ns_per_grain_step"] == second["ns_per_grain_step"] / first["ns_per_grain_step"]
    refused["any"] = {25.0}
    first, second = bench.large_n((15.0, 25.0))["rows"]
    assert "L=25" in second["default_rain_error"] and "L=25" in second["fallback_rain_error"]
    assert "grains" not in second and "ratio_to_first" not in second
