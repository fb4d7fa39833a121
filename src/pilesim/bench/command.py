"""``python -m pilesim.bench``: the options, one JSON line on stdout."""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time

from ..core.compile import compile_target
from ..io import fixture_path, read_pile, write_bank
from ..params import Params

#: the standard scene's Verlet skin, fixed (with its dt = 1e-3) so that its rate compares across
#: commits and with LAMMPS; Params.skin, the workflow's, is tuned for the stages' coarser steps
from .harness import against, workload
from .scene import SCENE_SKIN, cpu_model, time_split, timed_run
from .studies import discharge_split, skin_costs


def parser() -> argparse.ArgumentParser:
    """The command line of ``python -m pilesim.bench``."""
    ap = argparse.ArgumentParser(prog="python -m pilesim.bench", description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=100_000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--dt", type=float, default=1e-3)
    ap.add_argument("--skin", type=float, default=None, help=f"Verlet skin (default: the scene's, {SCENE_SKIN})")
    ap.add_argument("--no-split", action="store_true", help="skip the instrumented time-split pass")
    ap.add_argument("--rebuild-fixture", action="store_true", help="deposit the L = 75 fixture pile again")
    ap.add_argument("--against", metavar="REV", help="compare with the engine at git revision REV, run in turn")
    ap.add_argument("--pairs", type=int, default=5, help="with --against: old/new pairs")
    ap.add_argument("--quick", action="store_true", help="a smoke run: 5 000 steps, one run, no split")
    ap.add_argument(
        "--discharge-split",
        action="store_true",
        help="where a discharge's time goes (flow, settling, checks) for --lengths x --widths",
    )
    ap.add_argument(
        "--large-n",
        type=float,
        nargs="*",
        metavar="L",
        help="the engine at large N: one pile per L (default 75 250 500) deposited and discharged near w_c, "
        "cost per grain-step and memory as ratios to the first L",
    )
    ap.add_argument("--lengths", type=float, nargs="+", default=[25, 50, 75, 100, 125])
    ap.add_argument("--widths", type=float, nargs="+", default=[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0])
    ap.add_argument("--piles", type=int, default=1, help="with --discharge-split or --workload: piles per L")
    ap.add_argument(
        "--workload",
        action="store_true",
        help="the API workload: deposit --piles piles at each of --lengths, discharge each at every --widths "
        "(default settings); with --against, old and new in turn",
    )
    ap.add_argument(
        "--skins",
        type=float,
        nargs="+",
        metavar="SKIN",
        help="the CPU per grain-step of each Verlet skin on depositions of --piles piles at each of --lengths "
        "and their discharges at every --widths, in turn (--runs rounds); the first skin is the reference",
    )
    return ap


def scene_benchmark(args: argparse.Namespace) -> dict:
    """The standard scene (the L = 75 fixture pile discharged at w = 5): particle-steps per second over
    ``args.runs`` runs of ``args.steps`` steps (compile time excluded), its final state's sha256 and,
    unless ``args.no_split``, where the time goes."""
    if args.rebuild_fixture:
        from ..deposition import DepositionProtocol, deposit

        first_protocol = DepositionProtocol(rain_dt_safety=None, relax_dt_safety=None)
        write_bank([deposit(75.0, seed=1, params=Params(skin=SCENE_SKIN), protocol=first_protocol)], fixture_path())
    pile = read_pile(fixture_path())
    params = Params(dt=args.dt, skin=SCENE_SKIN if args.skin is None else args.skin)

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
        "final_state_sha256": runs[0]["final_state_sha256"],
        "wall_s": wall,
        "wall_s_runs": walls,
        "compile_s": compile_s,
        "runs": args.runs,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu": cpu_model(),
        "cpus": os.cpu_count(),
        **compile_target(),
    }
    if not args.no_split:
        out["split"] = time_split(pile, params, args.steps, wall)
    return out


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    if args.large_n is not None:
        from .large_n import large_n

        json.dump(large_n(args.large_n or (75.0, 250.0, 500.0)), sys.stdout)
        sys.stdout.write("\n")
        return 0
    if args.skins:
        json.dump(skin_costs(args.lengths, args.skins, args.widths, args.piles, args.runs), sys.stdout)
        sys.stdout.write("\n")
        return 0
    if args.workload:
        json.dump(workload(args.lengths, args.piles, args.widths, args.against, args.pairs), sys.stdout)
        sys.stdout.write("\n")
        return 0
    if args.discharge_split:
        json.dump(discharge_split(args.lengths, args.widths, args.piles), sys.stdout)
        sys.stdout.write("\n")
        return 0
    if args.quick:
        args.steps, args.runs, args.no_split = 5000, 1, True
    if args.against:
        json.dump(against(args.against, args.pairs, args.steps, args.dt), sys.stdout)
        sys.stdout.write("\n")
        return 0
    json.dump(scene_benchmark(args), sys.stdout)
    sys.stdout.write("\n")
    return 0
