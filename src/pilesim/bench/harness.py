"""Old against new, in turn: the engine of another git revision in a worktree of its own, the bench
scene or the API workload run pair by pair with the current tree."""

from __future__ import annotations

import contextlib
import json
import os
import statistics
import sys

#: the standard scene's Verlet skin, fixed (with its dt = 1e-3) so that its rate compares across
#: commits and with LAMMPS; Params.skin, the workflow's, is tuned for the stages' coarser steps
from .scene import cpu_model


@contextlib.contextmanager
def _worktree(rev: str):
    """This checkout and a temporary worktree of revision ``rev``: yields (old tree, this tree, short commits)."""
    import subprocess
    import tempfile
    from pathlib import Path

    here = Path(__file__).resolve().parents[3]  # the checkout: src/pilesim/bench/harness.py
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
