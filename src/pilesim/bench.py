"""``python -m pilesim.bench``: the standard scene, one JSON line on stdout.

Scene: an L = 75 pile of about 500 grains at rest (``data/bench_pile_L75.parquet``,
made by ``pilesim.deposit(75, seed=1)`` with every stage at ``Params.dt_safety``, the steps of
commit 6d577fb, and kept as it was made so that every commit is timed on the same 588 grains;
``--rebuild-fixture`` deposits it again, another pile of the same protocol with today's rounding),
a hole of width 5 opened at the centre, 100 000 steps at dt = 1e-3, one core.
Compile time is measured separately and excluded; the run is repeated and the
median reported.  A second, instrumented pass splits the time into neighbour
search, forces and integration by timing each kernel in a compiled loop on the
states met along the run.
"""

from __future__ import annotations

import argparse
import contextlib
import hashlib
import json
import os
import platform
import statistics
import sys
import time

import numpy as np
from numba import njit

from .core.compile import compile_target
from .core.forces import compute_forces
from .core.neighbours import build_verlet_list
from .io import fixture_path, read_pile, write_bank
from .params import Floor, Params
from .pile import Pile, restore

#: the standard scene's Verlet skin, fixed (with its dt = 1e-3) so that its rate compares across
#: commits and with LAMMPS; Params.skin, the workflow's, is tuned for the stages' coarser steps
SCENE_SKIN = 0.3


def standard_scene(pile: Pile, params: Params, hole_width: float = 5.0):
    return restore(pile, params, Floor(pile.length, hole_width), name="bench L=75 w=5")


def state_digest(sim) -> str:
    """SHA-256 of a state's grains (ids, positions, velocities, spins, forces, torques), to compare bits."""
    h = hashlib.sha256()
    for a in (sim.ids, sim.positions, sim.velocities, sim.spins, sim.forces, sim.torques):
        h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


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
    return {
        "wall_s": wall,
        "particle_steps": particle_steps,
        "rebuilds": sim.rebuilds,
        "final_grains": sim.n,
        "left_through_hole": sim.left_through_hole,
        "final_state_sha256": state_digest(sim),
    }


@njit(cache=True)
def _repeat_forces(k, n, grains, verlet, boundary, law, run):
    for _ in range(k):
        compute_forces(n, grains, verlet, boundary, law, 0.0, run)


@njit(cache=True)
def _repeat_rebuild(k, n, grains, verlet, gamma_coef):
    for _ in range(k):
        build_verlet_list(n, grains, verlet, gamma_coef)


def _forces_args(sim):
    return (sim.n, *sim.kernel_state)


def _rebuild_args(sim):
    grains, verlet, _, law, _ = sim.kernel_state
    return (sim.n, grains, verlet, law.gamma_coef)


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
    return {
        "neighbours_s": neighbours_s,
        "forces_s": forces_s,
        "integration_s": integration_s,
        "neighbours_frac": neighbours_s / total_wall,
        "forces_frac": forces_s / total_wall,
        "integration_frac": integration_s / total_wall,
    }


def cpu_model() -> str:
    """The processor's model name (Linux), for quoting a timing with its machine."""
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


@contextlib.contextmanager
def _worktree(rev: str):
    """This checkout and a temporary worktree of revision ``rev``: yields (old tree, this tree, short commits)."""
    import subprocess
    import tempfile
    from pathlib import Path

    here = Path(__file__).resolve().parents[2]
    top = subprocess.run(["git", "rev-parse", "--show-toplevel"], cwd=here, capture_output=True, text=True)
    if top.returncode != 0:
        raise SystemExit("--against needs a git checkout of pilesim (the installed package has no history)")
    repo = Path(top.stdout.strip())
    with tempfile.TemporaryDirectory(prefix="pilesim-bench-") as tmp:
        old = Path(tmp) / "old"
        subprocess.run(["git", "-C", str(repo), "worktree", "add", "--detach", "-q", str(old), rev], check=True)
        try:
            commits = {
                label: subprocess.run(
                    ["git", "-C", str(tree), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
                ).stdout.strip()
                for label, tree in (("old", old), ("new", repo))
            }
            # the new side runs this checkout as it is: say so only when its package has uncommitted edits
            dirty = subprocess.run(
                ["git", "-C", str(repo), "status", "--porcelain", "--", "src"], capture_output=True, text=True
            ).stdout.strip()
            if dirty:
                commits["new"] += " (+ uncommitted changes in src/)"
            yield old, repo, commits
        finally:
            subprocess.run(["git", "-C", str(repo), "worktree", "remove", "--force", str(old)], check=False)


def _in_turn(cmd: list[str], old, repo, pairs: int) -> dict[str, list[dict]]:
    """Run ``cmd`` in the old tree and in this one, in turn, ``pairs`` times; the JSON each printed."""
    import subprocess

    out: dict[str, list[dict]] = {"old": [], "new": []}
    for _ in range(pairs):
        for label, tree in (("old", old), ("new", repo)):
            env = {**os.environ, "PYTHONPATH": str(tree / "src")}
            proc = subprocess.run(cmd, env=env, cwd=tree, capture_output=True, text=True, check=True)
            out[label].append(json.loads(proc.stdout.strip().splitlines()[-1]))
    return out


def _old_and_new(rev: str, commits: dict, values: dict[str, list[float]], key: str) -> tuple[dict, list[float]]:
    """The two sides of a comparison in turn (median and runs of ``key``), and the new/old ratio of each pair."""
    sides = {
        "old": {"revision": rev, "commit": commits["old"]},
        "new": {"commit": commits["new"]},
    }
    for label, side in sides.items():
        side[key] = statistics.median(values[label])
        side["runs"] = values[label]
    return sides, [n / o for n, o in zip(values["new"], values["old"])]


def against(rev: str, pairs: int, steps: int, dt: float) -> dict:
    """This tree's engine against the one at git revision ``rev``, run in turn
    (old, new, old, new, ...) in one go, each in its own process with its
    compile excluded: the median of each, and the median of the pairwise ratios."""
    cmd = [sys.executable, "-m", "pilesim.bench", "--runs", "1", "--no-split", "--steps", str(steps), "--dt", str(dt)]
    with _worktree(rev) as (old, repo, commits):
        runs = _in_turn(cmd, old, repo, pairs)
    rates = {label: [r["particle_steps_per_s"] for r in rs] for label, rs in runs.items()}
    sides, ratios = _old_and_new(rev, commits, rates, "particle_steps_per_s")
    return {
        "benchmark": "standard_scene_L75_w5, new against old",
        **sides,
        "ratio_new_over_old_median": statistics.median(ratios),
        "ratio_new_over_old_runs": ratios,
        "pairs": pairs,
        "steps": steps,
        "dt": dt,
        "cpu": cpu_model(),
        "cpus": os.cpu_count(),
    }


# The API workload, written with the public API that every commit since 6d577fb has
# (deposit, discharge, default settings), so that the same text runs in an old tree and in this one.
WORKLOAD = """
import json, sys, time
from pilesim import deposit, discharge
lengths, piles, widths = json.loads(sys.argv[1])
discharge(deposit(6.0, 0), 1.0)  # compiles or loads the cache: excluded
t0 = time.perf_counter()
answers = []
for length in lengths:
    for k in range(piles):
        p = deposit(float(length), 2010, pile_id=k)
        for w in widths:
            r = discharge(p, float(w))
            answers.append([length, k, w, int(r.avalanche_size), round(float(r.centre_height), 9)])
print(json.dumps({"wall_s": time.perf_counter() - t0, "answers": answers}))
"""


def workload(lengths, piles: int, widths, rev: str | None = None, pairs: int = 3) -> dict:
    """Deposit ``piles`` piles at each L and discharge each at every w, default settings: its wall
    time here, or against revision ``rev`` run in turn, with whether the answers (s, h) agree."""
    spec = json.dumps([list(lengths), int(piles), list(widths)])
    cmd = [sys.executable, "-c", WORKLOAD, spec]
    if rev is None:
        import subprocess

        proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
        run = json.loads(proc.stdout.strip().splitlines()[-1])
        return {
            "benchmark": "api_workload",
            "spec": {"lengths": list(lengths), "piles": piles, "widths": list(widths)},
            "wall_s": run["wall_s"],
            "answers": len(run["answers"]),
            "cpu": cpu_model(),
        }
    with _worktree(rev) as (old, repo, commits):
        runs = _in_turn(cmd, old, repo, pairs)
    walls = {label: [r["wall_s"] for r in rs] for label, rs in runs.items()}
    sides, ratios = _old_and_new(rev, commits, walls, "wall_s")
    same = sum(a == b for a, b in zip(runs["old"][0]["answers"], runs["new"][0]["answers"]))
    return {
        "benchmark": "api_workload, new against old",
        "spec": {"lengths": list(lengths), "piles": piles, "widths": list(widths)},
        **sides,
        "cost_ratio_new_over_old_median": statistics.median(ratios),
        "cost_ratio_new_over_old_runs": ratios,
        "answers_identical": same,
        "answers": len(runs["new"][0]["answers"]),
        "pairs": pairs,
        "cpu": cpu_model(),
        "cpus": os.cpu_count(),
    }


def grains_per_step(steps, counts) -> float:
    """The mean number of grains a step moved, from the grain counts at the checks (steps done,
    grains in the domain): each interval between two checks at the mean of its two counts. A
    discharge that drains early spends most of its steps with the grains that stay, which the mean
    of its first and last counts would overstate."""
    steps = np.asarray(steps, dtype=float)
    counts = np.asarray(counts, dtype=float)
    if steps.size == 0:
        return float("nan")
    span = steps[-1] - steps[0]
    if span <= 0:
        return float(counts[-1])
    return float(np.sum(np.diff(steps) * 0.5 * (counts[1:] + counts[:-1])) / span)


def discharge_split(lengths, widths, piles: int = 1, seed: int = 2010) -> dict:
    """Where a discharge's time goes, for each L and w: steps of the flow phase (to the last grain
    that left), of the settling phase after it, and the equilibrium checks (count and their own
    cost); grains per step; wall time. One pile per L unless ``piles`` says more; compile excluded."""
    from .deposition import deposit
    from .discharge import discharge
    from .equilibrium import equilibrium_figures

    timed_run(read_pile(fixture_path()), Params(dt=1e-3), 10)  # compile first
    rows = []
    for length in lengths:
        bank = [deposit(float(length), seed, pile_id=k) for k in range(piles)]
        for pile in bank:
            for w in widths:
                checks = []

                def record(sim, floor, checks=checks):
                    t0 = time.perf_counter()
                    equilibrium_figures(sim)  # what one check costs on this state
                    checks.append(
                        (sim.steps_done, sim.left_through_hole + sim.left_over_sides, sim.n, time.perf_counter() - t0)
                    )

                t0 = time.perf_counter()
                r = discharge(pile, float(w), on_check=record)
                wall = time.perf_counter() - t0
                gone = [c[1] for c in checks]
                last_exit = next((c[0] for c, g in zip(checks, gone) if g == gone[-1]), 0) if gone else 0
                check_s = (
                    float(statistics.median(c[3] for c in checks[1:])) * (len(checks) - 1) if len(checks) > 1 else 0.0
                )
                rows.append(
                    {
                        "L": float(length),
                        "w": float(w),
                        "pile_id": pile.pile_id,
                        "grains": pile.n,
                        "avalanche_size": r.avalanche_size,
                        "side_losses": r.side_losses,
                        "steps": r.steps,
                        "flow_steps": int(last_exit),
                        "settling_steps": int(r.steps - last_exit),
                        "checks": len(checks) - 1,
                        "check_s": check_s,
                        "wall_s": wall,
                        "grains_per_step": grains_per_step([c[0] for c in checks], [c[2] for c in checks]),
                    }
                )
    by_length = []
    for length in lengths:
        part = [r for r in rows if r["L"] == float(length)]
        steps = sum(r["steps"] for r in part)
        by_length.append(
            {
                "L": float(length),
                "discharges": len(part),
                "grains": statistics.mean(r["grains"] for r in part),
                "steps_mean": steps / len(part),
                "flow_share": sum(r["flow_steps"] for r in part) / steps,
                "settling_share": sum(r["settling_steps"] for r in part) / steps,
                "check_share_of_wall": sum(r["check_s"] for r in part) / sum(r["wall_s"] for r in part),
                "wall_s_mean": statistics.mean(r["wall_s"] for r in part),
            }
        )
    return {
        "benchmark": "discharge_time_split",
        "rows": rows,
        "by_length": by_length,
        "cpu": cpu_model(),
        "cpus": os.cpu_count(),
    }


def skin_costs(lengths, skins, widths, piles: int = 2, rounds: int = 3, seed: int = 2010) -> dict:
    """CPU per grain-step of each Verlet skin, in turn on the same work (``rounds`` rounds, medians and
    the median of each round's ratio to the first skin): depositions of ``piles`` piles per L, and
    their discharges at every width. Each skin's runs are other trajectories of a chaotic flow (the
    forces agree to rounding, the order of summation follows the list), so their step counts differ;
    the cost per grain-step is what a skin changes. Compile excluded."""
    from .deposition import deposit
    from .discharge import discharge, grain_steps_at

    discharge(deposit(6.0, 0), 1.0)  # compiles (or loads the cache)
    bank = {float(length): [deposit(float(length), seed, pile_id=k) for k in range(piles)] for length in lengths}
    per = {(stage, length, skin): [] for stage in ("deposition", "discharge") for length in bank for skin in skins}
    for r in range(rounds):
        for length, piles_of_l in bank.items():
            for skin in skins:
                cpu, work = 0.0, 0.0
                for k in range(piles):
                    t0 = time.process_time()
                    p = deposit(length, seed + 1 + r, Params(skin=skin), pile_id=k)
                    cpu += time.process_time() - t0
                    work += p.meta["grain_steps"]
                per[("deposition", length, skin)].append(cpu / work)
                cpu, work = 0.0, 0.0
                for pile in piles_of_l:
                    for w in widths:
                        at = []
                        t0 = time.process_time()
                        res = discharge(
                            pile,
                            float(w),
                            pile.params.replace(skin=skin),
                            on_check=lambda sim, floor, at=at: at.append((sim.steps_done, sim.n)),
                        )
                        cpu += time.process_time() - t0
                        at.append((res.steps, len(res.grains)))
                        work += grain_steps_at(at)[-1]
                per[("discharge", length, skin)].append(cpu / work)
    rows = []
    for (stage, length, skin), values in per.items():
        first = per[(stage, length, skins[0])]
        rows.append(
            {
                "stage": stage,
                "L": length,
                "skin": skin,
                "ns_per_grain_step": 1e9 * statistics.median(values),
                "ratio_to_first_skin": statistics.median(a / b for a, b in zip(values, first)),
            }
        )
    return {
        "benchmark": "skin_costs",
        "spec": {"lengths": list(bank), "skins": list(skins), "widths": list(widths), "piles": piles, "rounds": rounds},
        "rows": rows,
        "cpu": cpu_model(),
        "cpus": os.cpu_count(),
    }


def main(argv: list[str] | None = None) -> int:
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
    args = ap.parse_args(argv)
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
    if args.rebuild_fixture:
        from .deposition import DepositionProtocol, deposit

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
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
