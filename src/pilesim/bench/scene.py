"""The standard scene and its timing: an L = 75 pile discharged through a hole of width 5, the median
of repeated runs, the time split between the kernels, the final state's digest."""

from __future__ import annotations

import hashlib
import platform
import time

import numpy as np
from numba import njit

from ..core.forces import compute_forces
from ..core.neighbours import build_verlet_list
from ..params import Floor, Params
from ..pile import Pile, restore

#: the standard scene's Verlet skin, fixed (with its dt = 1e-3) so that its rate compares across
#: commits and with LAMMPS; Params.skin, the workflow's, is tuned for the stages' coarser steps


#: the standard scene's Verlet skin, fixed (with its dt = 1e-3) so that its rate compares across
#: commits and with LAMMPS; Params.skin, the workflow's, is tuned for the stages' coarser steps
SCENE_SKIN = 0.3


def standard_scene(pile: Pile, params: Params, hole_width: float = 5.0):
    # the hole of 0.3.0 (whole sites removed): the scene, its sha256 and its rate compare across
    # commits; the exact hole moves two floor disks by 0.05 and changes the bits, not the cost
    floor = Floor(pile.length, hole_width, hole_edges="lattice")
    return restore(pile, params, floor, name="bench L=75 w=5")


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
def repeat_forces(k, n, grains, verlet, boundary, law, run):
    for _ in range(k):
        compute_forces(n, grains, verlet, boundary, law, 0.0, run)


@njit(cache=True)
def repeat_rebuild(k, n, grains, verlet, gamma_coef):
    for _ in range(k):
        build_verlet_list(n, grains, verlet, gamma_coef)


def forces_args(sim):
    return (sim.n, *sim.kernel_state)


def rebuild_args(sim):
    grains, verlet, _, law, _ = sim.kernel_state
    return (sim.n, grains, verlet, law.gamma_coef)


def time_split(pile: Pile, params: Params, steps: int, total_wall: float, chunk: int = 1000, reps: int = 200) -> dict:
    """Per-kernel times on the states of the run (forces evaluated without advancing springs)."""
    sim = standard_scene(pile, params)
    forces_s = 0.0
    rebuild_per_call = []
    done = 0
    repeat_forces(1, *forces_args(sim))
    repeat_rebuild(1, *rebuild_args(sim))
    while done < steps:
        k = min(chunk, steps - done)
        rebuilds_before = sim.rebuilds
        sim.step(k)
        done += k
        t0 = time.perf_counter()
        repeat_forces(reps, *forces_args(sim))
        forces_s += (time.perf_counter() - t0) / reps * k
        t0 = time.perf_counter()
        repeat_rebuild(20, *rebuild_args(sim))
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
