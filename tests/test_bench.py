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
