"""The LAMMPS peer benchmark runs the same scene in both codes (skipped where LAMMPS is absent:
it is a benchmark's peer, not a dependency; Debian: apt-get install lammps)."""

import json
import shutil
import subprocess
import sys

import pytest

from pilesim.bench import SCENE_SKIN
from pilesim.io import fixture_path, read_pile
from pilesim.params import Params
from pilesim.peer import lammps_input


def test_the_lammps_scene_is_the_pilesim_scene():
    pile = read_pile(fixture_path())
    data, script, n_floor = lammps_input(pile, 100, 1e-3, Params(skin=SCENE_SKIN))
    atoms = [line.split() for line in data.splitlines() if len(line.split()) == 7 and line.split()[0].isdigit()]
    mobile = [a for a in atoms if a[1] == "1"]
    assert len(mobile) == pile.n and len(atoms) == pile.n + n_floor
    # mass = density * pi r^2 in 2-D must give pilesim's m = d^2 / d_max^2
    d, rho = float(mobile[0][2]), float(mobile[0][3])
    assert rho * 3.141592653589793 * (d / 2) ** 2 == pytest.approx((d / 1.05) ** 2)
    assert (
        "gran/hooke/history 1000.0 750.0" in script
        and "timestep 0.001" in script
        and f"neighbor {SCENE_SKIN} bin" in script
    )
    assert n_floor == 751 - 49  # the floor's 751 sites less the 49 within the hole of width 5


@pytest.mark.skipif(shutil.which("lmp") is None, reason="LAMMPS not installed (apt-get install lammps)")
def test_both_codes_run_the_scene_and_lose_grains_through_the_hole():
    proc = subprocess.run(
        [sys.executable, "-m", "pilesim.peer", "--steps", "3000", "--runs", "1"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = json.loads(proc.stdout)
    ours, theirs = out["pilesim"]["runs"][0], out["lammps"]["runs"][0]
    assert ours["left"] > 0 and theirs["left"] > 0  # the same hole drains both
