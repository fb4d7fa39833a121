"""``python -m pilesim.bench``: the standard scene, one JSON line on stdout.

Scene: an L = 75 pile of about 500 grains at rest (``data/bench_pile_L75.parquet``,
made by ``pilesim.deposit(75, seed=1)``; ``--rebuild-fixture`` makes it again),
a hole of width 5 opened at the centre, 100 000 steps at dt = 1e-3, one core.
Compile time is measured separately and excluded; the run is repeated and the
median reported.  A second, instrumented pass splits the time into neighbour
search, forces and integration by timing each kernel in a compiled loop on the
states met along the run.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from importlib import resources

from numba import njit

from .core.forces import compute_forces
from .core.neighbours import build_verlet_list
from .params import Floor, Params
from .pile import Pile, restore

FIXTURE = "bench_pile_L75.parquet"


def fixture_path() -> str:
    return str(resources.files("pilesim") / "data" / FIXTURE)


def standard_scene(pile: Pile, params: Params, hole_width: float = 5.0):
    return restore(pile, params, Floor(pile.length, hole_width), name="bench L=75 w=5")


def timed_run(pile: Pile, params: Params, steps: int, chunk: int = 1000) -> dict:
    sim = standard_scene(pile, params)
    particle_steps = 0
    done = 0
    t0 = time.perf_counter()
    while done < steps:
        k = min(chunk, steps - done)
        n_before = sim.n
        sim.step(k)
        particle_steps += k * 0.5 * (n_before + sim.n)  # grains leave during a chunk
        done += k
    wall = time.perf_counter() - t0
    return {"wall_s": wall, "particle_steps": particle_steps, "rebuilds": sim.rebuilds,
            "final_grains": sim.n, "left_through_hole": sim.left_through_hole}


@njit(cache=True)
def _repeat_forces(k, n, x, y, vx, vy, om, d, m, fx, fy, tq, nbr, spring, gamma, count, use_floor, present,
                   x_left, spacing, floor_radius, wstart, wspring, scratch, kn, kt, mu, gcoef, clip, friction,
                   gravity, max_overlap, info_i, info_f):
    for _ in range(k):
        compute_forces(n, x, y, vx, vy, om, d, m, fx, fy, tq, nbr, spring, gamma, count, use_floor, present,
                       x_left, spacing, floor_radius, wstart, wspring, scratch, kn, kt, mu, gcoef, clip, friction,
                       gravity, 0.0, max_overlap, info_i, info_f)


@njit(cache=True)
def _repeat_rebuild(k, n, x, y, d, m, skin, gcoef, head, nxt, nbr, spring, gamma, count, nbr2, spring2, gamma2,
                    count2, xr, yr):
    for _ in range(k):
        build_verlet_list(n, x, y, d, m, skin, gcoef, head, nxt, nbr, spring, gamma, count, nbr2, spring2, gamma2,
                          count2, xr, yr)


def _forces_args(sim):
    p = sim.params
    return (sim.n, sim._x, sim._y, sim._vx, sim._vy, sim._om, sim._d, sim._m, sim._fx, sim._fy, sim._tq,
            sim._nbr, sim._spring, sim._gamma, sim._count, *sim._floor_args, sim._window_start,
            sim._window_spring, sim._scratch, p.kn, p.kt, p.mu, sim._gamma_coef, p.clip_tensile, p.friction,
            p.gravity, p.max_overlap, sim._info_i, sim._info_f)


def _rebuild_args(sim):
    return (sim.n, sim._x, sim._y, sim._d, sim._m, sim.params.skin, sim._gamma_coef, sim._cell_head,
            sim._cell_next, sim._nbr, sim._spring, sim._gamma, sim._count, sim._nbr_new, sim._spring_new,
            sim._gamma_new, sim._count_new, sim._x_ref, sim._y_ref)


def time_split(pile: Pile, params: Params, steps: int, total_wall: float, chunk: int = 1000, reps: int = 200) -> dict:
    """Per-kernel times on the states of the run (forces evaluated without advancing springs)."""
    sim = standard_scene(pile, params)
    forces_s = 0.0
    rebuild_per_call = []
    done = 0
    _repeat_forces(1, *_forces_args(sim))
    _repeat_rebuild(1, *_rebuild_args(sim))
    while done < steps:
        k = min(chunk, steps - done)
        rebuilds_before = sim.rebuilds
        sim.step(k)
        done += k
        t0 = time.perf_counter()
        _repeat_forces(reps, *_forces_args(sim))
        forces_s += (time.perf_counter() - t0) / reps * k
        t0 = time.perf_counter()
        _repeat_rebuild(20, *_rebuild_args(sim))
        rebuild_per_call.append(((time.perf_counter() - t0) / 20, sim.rebuilds - rebuilds_before))
    neighbours_s = sum(t * c for t, c in rebuild_per_call)
    integration_s = max(total_wall - forces_s - neighbours_s, 0.0)
    return {"neighbours_s": neighbours_s, "forces_s": forces_s, "integration_s": integration_s,
            "neighbours_frac": neighbours_s / total_wall, "forces_frac": forces_s / total_wall,
            "integration_frac": integration_s / total_wall}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument("--skin", type=float, default=None, help="Verlet skin (default: Params default)")
    ap.add_argument("--no-split", action="store_true", help="skip the instrumented time-split pass")
    ap.add_argument("--rebuild-fixture", action="store_true", help="deposit the L = 75 fixture pile again")
    args = ap.parse_args(argv)
    if args.rebuild_fixture:
        from .deposition import deposit

        deposit(75.0, seed=1).to_parquet(fixture_path())
    pile = Pile.read_parquet(fixture_path())
    params = Params(dt=args.dt) if args.skin is None else Params(dt=args.dt, skin=args.skin)

    t0 = time.perf_counter()
    timed_run(pile, params, 10)  # compiles (or loads the cache); excluded from every figure below
    compile_s = time.perf_counter() - t0
    runs = [timed_run(pile, params, args.steps) for _ in range(args.runs)]
    walls = [r["wall_s"] for r in runs]
    rates = [r["particle_steps"] / r["wall_s"] for r in runs]
    wall = statistics.median(walls)
    out = {
        "benchmark": "standard_scene_L75_w5",
        "particle_steps_per_s": statistics.median(rates),
        "particle_steps_per_s_runs": rates,
        "steps": args.steps,
        "dt": args.dt,
        "skin": params.skin,
        "initial_grains": pile.n,
        "mean_grains": runs[0]["particle_steps"] / args.steps,
        "final_grains": runs[0]["final_grains"],
        "left_through_hole": runs[0]["left_through_hole"],
        "rebuilds": runs[0]["rebuilds"],
        "wall_s": wall,
        "wall_s_runs": walls,
        "compile_s": compile_s,
        "runs": args.runs,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
    }
    if not args.no_split:
        out["split"] = time_split(pile, params, args.steps, wall)
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
