"""``python -m pilesim.peer``: the standard scene run by pilesim and by LAMMPS, in one process tree.

The same L = 75 bank pile (588 grains, the bench fixture) with the same hole of width 5 at the
centre of the same d/10 floor, the same contact law as far as LAMMPS's ``gran/hooke/history``
expresses it (k_n = 1000, k_t = 750, mu = 0.9, no tangential damping; LAMMPS's normal dashpot is
m_eff gamma_n v_n with one gamma_n, set to critical damping for a pair of d = 1 grains, where
pilesim damps every pair critically), gravity, the same Verlet skin (the scene's, 0.3), the same step
(dt = 1e-3) and number of steps, one core each. Grains that fall below y = -1.05 leave both.
LAMMPS needs the floor as frozen atoms (excluded from each other, never integrated); pilesim
finds floor contacts by lattice arithmetic. Rates count mobile grain-steps only, averaged over the
run; pilesim's compile time is excluded (a warm-up run), LAMMPS has none. Prints one JSON line.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from .bench import SCENE_SKIN, cpu_model, timed_run
from .io import fixture_path, read_pile
from .params import Floor, Params

HOLE = 5.0


def lammps_input(pile, steps: int, dt: float, params: Params) -> tuple[str, str, int]:
    """(data file, input script, floor atoms) for the standard scene."""
    g = pile.grains
    floor = Floor(pile.length, HOLE, hole_edges="lattice")  # the bench scene's floor
    sites = floor.site_x()[floor.present().astype(bool)]
    n, n_floor = pile.n, sites.size
    # 2-D: LAMMPS takes mass = density * pi r^2; pilesim's m = d^2 / d_max^2 gives one density
    density = 4.0 / (math.pi * params.diameter_max**2)
    top = float((g["y"] + 0.5 * g["d"]).max()) + 5.0
    lines = [
        "pilesim standard scene: L = 75 pile, hole 5",
        "",
        f"{n + n_floor} atoms",
        "2 atom types",
        "",
        f"{-0.5 * pile.length - 2:.6f} {0.5 * pile.length + 2:.6f} xlo xhi",
        f"{-params.removal_depth:.6f} {top:.6f} ylo yhi",
        "-0.5 0.5 zlo zhi",
        "",
        "Atoms # sphere",
        "",
    ]
    for k, (x, y, d) in enumerate(zip(g["x"], g["y"], g["d"]), start=1):
        lines.append(f"{k} 1 {d:.12g} {density:.12g} {x:.12g} {y:.12g} 0")
    for k, x in enumerate(sites, start=n + 1):
        lines.append(f"{k} 2 {floor.grain_diameter:.12g} {density:.12g} {x:.12g} 0 0")
    m_eff = 0.5 * params.mass(1.0)
    gamma_n = 2.0 * math.sqrt(params.kn / m_eff)  # LAMMPS: F_damp = m_eff gamma_n v_n
    script = f"""units lj
dimension 2
atom_style sphere
boundary f f p
comm_modify vel yes
read_data scene.data
group mobile type 1
group floor type 2
pair_style gran/hooke/history {params.kn} {params.kt} {gamma_n} 0.0 {params.mu} 0
pair_coeff * *
neighbor {params.skin} bin
neigh_modify delay 0 every 1 check yes exclude type 2 2
fix move mobile nve/sphere
fix down mobile gravity {params.gravity} vector 0 -1 0
fix flat all enforce2d
timestep {dt}
thermo_style custom step atoms
thermo 1000
thermo_modify lost ignore norm no
run {steps}
"""
    return "\n".join(lines) + "\n", script, n_floor


def run_lammps(pile, steps: int, dt: float, params: Params, lmp: str) -> dict:
    data, script, n_floor = lammps_input(pile, steps, dt, params)
    with tempfile.TemporaryDirectory(prefix="pilesim-lammps-") as tmp:
        Path(tmp, "scene.data").write_text(data)
        Path(tmp, "in.scene").write_text(script)
        env = {**os.environ, "OMP_NUM_THREADS": "1"}
        proc = subprocess.run(
            [lmp, "-in", "in.scene", "-log", "log.lammps", "-screen", "none"],
            cwd=tmp,
            env=env,
            capture_output=True,
            text=True,
        )
        log = Path(tmp, "log.lammps").read_text() if Path(tmp, "log.lammps").exists() else ""
    if proc.returncode != 0:
        raise RuntimeError(f"LAMMPS failed ({proc.returncode}):\n{log[-3000:]}{proc.stderr[-2000:]}")
    loop = re.search(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    rows = re.findall(r"^\s+(\d+)\s+(\d+)\s*$", log, flags=re.M)
    atoms = np.array([int(a) for _, a in rows], dtype=float) - n_floor
    mean_mobile = float(np.mean(0.5 * (atoms[1:] + atoms[:-1])))
    wall = float(loop.group(1))
    return {
        "wall_s": wall,
        "particle_steps_per_s": mean_mobile * steps / wall,
        "mean_grains": mean_mobile,
        "final_grains": int(atoms[-1]),
        "left": int(atoms[0] - atoms[-1]),
        "procs": int(loop.group(2)),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.peer", description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument(
        "--lmp", default=shutil.which("lmp") or "lmp", help="the LAMMPS binary (Debian: apt-get install lammps)"
    )
    args = ap.parse_args(argv)
    if shutil.which(args.lmp) is None:
        raise SystemExit(f"no LAMMPS binary {args.lmp!r}: apt-get install lammps (Debian), or pass --lmp")
    pile = read_pile(fixture_path())
    params = Params(dt=args.dt, skin=SCENE_SKIN)
    timed_run(pile, params, 10)  # compile (or load the cache): excluded
    ours, theirs = [], []
    for _ in range(args.runs):  # in turn, so that a drift of the machine's speed hits both
        r = timed_run(pile, params, args.steps)
        ours.append(
            {
                "particle_steps_per_s": r["particle_steps"] / r["wall_s"],
                "wall_s": r["wall_s"],
                "left": r["left_through_hole"],
                "final_grains": r["final_grains"],
            }
        )
        theirs.append(run_lammps(pile, args.steps, args.dt, Params(skin=SCENE_SKIN), args.lmp))
    ratios = [a["particle_steps_per_s"] / b["particle_steps_per_s"] for a, b in zip(ours, theirs)]
    out = {
        "benchmark": "standard_scene_L75_w5: pilesim against LAMMPS gran/hooke/history, one core each",
        "steps": args.steps,
        "dt": args.dt,
        "grains": pile.n,
        "pilesim": {"particle_steps_per_s": statistics.median(r["particle_steps_per_s"] for r in ours), "runs": ours},
        "lammps": {
            "particle_steps_per_s": statistics.median(r["particle_steps_per_s"] for r in theirs),
            "runs": theirs,
        },
        "ratio_pilesim_over_lammps_median": statistics.median(ratios),
        "ratio_runs": ratios,
        # on a shared host a run is only ever slowed down, so each code's fastest run is the
        # estimate least hurt by others' load; quote it beside the median
        "ratio_of_fastest_runs": max(r["particle_steps_per_s"] for r in ours)
        / max(r["particle_steps_per_s"] for r in theirs),
        "cpu": cpu_model(),
        "cpus": os.cpu_count(),
    }
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
