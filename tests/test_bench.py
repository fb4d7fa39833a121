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
