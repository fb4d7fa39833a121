"""What each scene leaves out: every skipped piece of work, its saving, and that skipping it changes nothing."""

from __future__ import annotations

import dataclasses
import math
import time
import warnings

import numpy as np
import pandas as pd

from ..deposition import DepositionProtocol, deposit
from ..discharge import DISCHARGE_EQUILIBRIUM, DischargeProtocol, discharge
from ..params import Floor, Params
from ..pile import restore
from ..simulation import Simulation
from .settings import DEFAULTS


def _explicit_floor_scene(pile, w: float, params: Params):
    """The same scene, springs included, with the floor as ordinary list particles that never
    move (inv_m = inv_I = 0) and damp like a wall (huge mass: m_eff -> m_i): what the lattice
    lookup saves.  The contact law is the same, so only cost and round-off differ."""
    floor = Floor(pile.length, hole_width=w)
    present = floor.present().astype(bool)
    site_x = floor.site_x()[present]
    particle_of_site = np.full(present.size, -1)
    g = pile.grains
    n = pile.n
    particle_of_site[present] = n + np.arange(site_x.size)
    pos = np.vstack([np.column_stack([g["x"], g["y"]]), np.column_stack([site_x, np.zeros_like(site_x)])])
    d = np.concatenate([g["d"], np.full(site_x.size, floor.grain_diameter)])
    dt = restore(pile, params).dt
    # built with a legal step for its tiny floor "grains", then run at the lattice scene's step
    p = params.replace(dt=None, diameter_min=floor.grain_diameter)
    sim = Simulation(pos, d, params=p, floor=None, name="explicit floor")
    sim.set_time_step(dt)
    sim.fix_grains(np.arange(n, sim.n))
    sim.set_exit(-params.removal_depth, 0.5 * pile.length)
    a = pile.arrays()
    kept = particle_of_site[a["floor_site"]] >= 0
    sim.set_springs(
        np.concatenate([a["pair_i"], a["floor_i"][kept]]),
        np.concatenate([a["pair_j"], particle_of_site[a["floor_site"][kept]]]),
        np.concatenate([a["pair_spring"], a["floor_spring"][kept]]),
        [],
        [],
        [],
    )
    return sim


def _timed(fn, repeat: int = 3):
    best = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best.append(time.perf_counter() - t0)
    return out, float(np.median(best))


def leaves_out(
    pile,
    w: float = 5.0,
    steps: int = DEFAULTS.leaves_out_steps,
    length_free_fall: float = DEFAULTS.free_fall_length,
    seeds: int = DEFAULTS.seeds,
    fixed_duration: float = DISCHARGE_EQUILIBRIUM.max_time,
) -> pd.DataFrame:
    """Each skipped piece of work: the wall time with it skipped and done, the work itself counted
    where it can be (``work_unit``: particle-steps or steps; deterministic, unlike the wall times of a
    shared machine), and whether results agree.  The equilibrium stop is set against a fixed run of
    ``fixed_duration`` (default the discharge's time cap: what a run without the stop must take)."""
    params = Params()
    return pd.DataFrame(
        [
            _free_fall(length_free_fall, seeds, params),
            _floor_lookup(pile, w, steps, params),
            *_tangential(pile, w, steps, params),
            _arch(pile, params),
            _compaction(pile, w, steps, params),
            _equilibrium_stop(pile, w, params, fixed_duration),
        ]
    )


def _row(work, how, on, off, result_on, result_off, same, note="", counted=(np.nan, np.nan, "")) -> dict:
    """One skipped piece of work: wall times skipping and doing it, the work counted, the results."""
    work_on, work_off, unit = counted
    return {
        "work_skipped": work,
        "turned_off_by": how,
        "wall_s_skipping": on,
        "wall_s_doing_it": off,
        "saving": 1.0 - on / off if off > 0 else np.nan,
        "work_unit": unit,
        "work_skipping": work_on,
        "work_doing_it": work_off,
        "work_saving": 1.0 - work_on / work_off if work_off > 0 else np.nan,
        "result_skipping": result_on,
        "result_doing_it": result_off,
        "agrees": bool(same),
        "note": note,
    }


def _free_fall(length_free_fall: float, seeds: int, params: Params) -> dict:
    """Free fall not simulated, against a rain that simulates it, on ``seeds`` piles."""
    # free fall not simulated: the grain-steps avoided are counted exactly; wall times
    # and N differ between the two also through chaos (different piles), hence several seeds.
    # The work with the fall is the run's own plus the fall's grain-steps it skipped: the other
    # run's count is another trajectory's (at L = 10 its relaxation alone varies 2.5x between two
    # piles), so it goes into the note only
    ns_on, ns_off, t_on, t_off, skipped, simulated, simulated_full = [], [], 0.0, 0.0, 0.0, 0.0, 0.0
    for k in range(seeds):
        t0 = time.perf_counter()
        a = deposit(length_free_fall, 5, params, pile_id=k)
        t_on += time.perf_counter() - t0
        t0 = time.perf_counter()
        b = deposit(length_free_fall, 5, params, DepositionProtocol(simulate_free_fall=True), pile_id=k)
        t_off += time.perf_counter() - t0
        ns_on.append(a.n)
        ns_off.append(b.n)
        skipped += a.meta["free_fall_steps_skipped"]
        simulated += a.meta["grain_steps"]
        simulated_full += b.meta["grain_steps"]
    diff = abs(np.mean(ns_on) - np.mean(ns_off))
    err = math.sqrt(np.var(ns_on, ddof=1) / seeds + np.var(ns_off, ddof=1) / seeds)
    return _row(
        "free fall not simulated",
        "DepositionProtocol(simulate_free_fall=True)",
        t_on,
        t_off,
        f"N = {np.mean(ns_on):.1f} ± {np.std(ns_on, ddof=1) / math.sqrt(seeds):.1f}",
        f"N = {np.mean(ns_off):.1f} ± {np.std(ns_off, ddof=1) / math.sqrt(seeds):.1f}",
        seeds >= 4 and diff <= 3 * err,  # a two-sample z within 3, on enough piles to have an error
        f"L = {length_free_fall:g}, {seeds} piles; {skipped / (skipped + simulated):.0%} of the grain-steps "
        f"skipped ({simulated:.3g} simulated vs {simulated_full:.3g} with the fall); mean N within 3 standard errors",
        counted=(simulated, simulated + skipped, "particle-steps"),
    )


def _floor_lookup(pile, w: float, steps: int, params: Params) -> dict:
    """The floor by lattice lookup, against floor grains as ordinary list particles."""

    # floor by lattice lookup, no floor-floor pairs, fixed grains never integrated.  A flow
    # amplifies round-off chaotically, so the two are compared on the early trajectory (same
    # grains, 1 000 steps) and timed over the whole run.
    def by_id(sim, count):
        keep = sim.ids < count
        order = np.argsort(sim.ids[keep])
        return sim.positions[keep][order]

    def lattice(k):
        sim = restore(pile, params, Floor(pile.length, w))
        sim.step(k)
        return by_id(sim, pile.n), sim.grain_steps

    def explicit(k):
        sim = _explicit_floor_scene(pile, w, params)
        sim.step(k)
        return by_id(sim, pile.n), sim.grain_steps  # the floor grains are particle-steps too

    (early_a, _), (early_b, _) = lattice(1000), explicit(1000)
    gap = float(np.max(np.abs(early_a - early_b))) if early_a.shape == early_b.shape else np.inf
    ((_, work_on), t_on), ((_, work_off), t_off) = _timed(lambda: lattice(steps)), _timed(lambda: explicit(steps))
    return _row(
        "floor by lattice lookup (no floor neighbour search, no floor-floor pairs)",
        "floor grains as ordinary list particles with inv_m = 0",
        t_on,
        t_off,
        "trajectory",
        f"max |dx| after 1000 steps = {gap:.1e}",
        gap < 1e-9,
        f"L = {pile.length:g} pile, w = {w:g}, timed over {steps} steps: the same contact law, round-off apart",
        counted=(work_on, work_off, "particle-steps"),
    )


def _tangential(pile, w: float, steps: int, params: Params) -> list[dict]:
    """No tangential work when mu = 0 or kt = 0, against the tangential path run anyway."""
    rows = []
    for label, p0 in (("mu = 0", params.replace(mu=0.0)), ("kt = 0", params.replace(kt=0.0))):
        (x_on, t_on) = _timed(lambda p0=p0: _tangential_run(pile, p0, w, steps // 4, force_path=False))
        (x_off, t_off) = _timed(lambda p0=p0: _tangential_run(pile, p0, w, steps // 4, force_path=True))
        same = x_on.shape == x_off.shape and np.array_equal(x_on, x_off)
        rows.append(
            _row(
                f"tangential springs when {label}",
                "the tangential path run anyway (springs stay zero)",
                t_on,
                t_off,
                f"{x_on.shape[0]} grains",
                f"{x_off.shape[0]} grains",
                same,
                "bit-identical trajectories",
            )
        )
    return rows


def _arch(pile, params: Params) -> dict:
    """Arch detection only where a figure needs it."""
    (r_on, t_on) = _timed(lambda: discharge(pile, 2.0, params, DischargeProtocol(detect_arch=False)), 1)
    (r_off, t_off) = _timed(lambda: discharge(pile, 2.0, params, DischargeProtocol(detect_arch=True)), 1)
    return _row(
        "arch detection only for Fig. 1",
        "DischargeProtocol(detect_arch=True)",
        t_on,
        t_off,
        f"s = {r_on.avalanche_size}, h = {r_on.centre_height:.4f}",
        f"s = {r_off.avalanche_size}, h = {r_off.centre_height:.4f}",
        r_on.avalanche_size == r_off.avalanche_size and r_on.centre_height == r_off.centre_height,
    )


def _compaction(pile, w: float, steps: int, params: Params) -> dict:
    """Removed grains compacted away, against fallen grains kept falling."""

    # compared on the grains still present after 1 000 steps
    def removal(depth, k):
        sim = restore(pile, params.replace(removal_depth=depth), Floor(pile.length, w))
        sim.step(k)
        above = sim.positions[:, 1] >= -params.removal_depth
        ids = sim.ids[above]
        return ids, sim.positions[above][np.argsort(ids)]

    (ids_a, xa), (ids_b, xb) = removal(params.removal_depth, 1000), removal(1e9, 1000)
    same_ids = np.array_equal(np.sort(ids_a), np.sort(ids_b))
    gap = float(np.max(np.abs(xa - xb))) if same_ids and xa.size else (0.0 if same_ids else np.inf)
    (_, t_on), (_, t_off) = (_timed(lambda: removal(params.removal_depth, steps)), _timed(lambda: removal(1e9, steps)))
    return _row(
        "removed grains compacted away",
        "removal_depth = 1e9 (fallen grains kept falling)",
        t_on,
        t_off,
        "trajectory",
        f"same grains, max |dx| after 1000 steps = {gap:.1e}",
        same_ids and gap < 1e-9,
        f"timed over {steps} steps",
    )


def _equilibrium_stop(pile, w: float, params: Params, fixed_duration: float) -> dict:
    """The stop at equilibrium, against a fixed run of ``fixed_duration``."""
    (r_on, t_on) = _timed(lambda: discharge(pile, w, params), 1)
    fixed = dataclasses.replace(
        DISCHARGE_EQUILIBRIUM,
        force_tolerance=0.0,
        kinetic_tolerance=0.0,
        weight_tolerance=0.0,
        max_time=fixed_duration,
    )
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        (r_off, t_off) = _timed(lambda: discharge(pile, w, params, DischargeProtocol(equilibrium=fixed)), 1)
    return _row(
        "stop at equilibrium",
        f"a fixed run of {fixed_duration:g} time units (equilibrium reached at {r_on.duration:.0f})",
        t_on,
        t_off,
        f"s = {r_on.avalanche_size}, h = {r_on.centre_height:.4f}",
        f"s = {r_off.avalanche_size}, h = {r_off.centre_height:.4f}",
        r_on.avalanche_size == r_off.avalanche_size and abs(r_on.centre_height - r_off.centre_height) < 1e-3,
        counted=(r_on.steps, r_off.steps, "steps"),
    )


def _tangential_run(pile, params: Params, w: float, steps: int, force_path: bool):
    sim = restore(pile, params, Floor(pile.length, w))
    sim.set_tangential_path(force_path)
    sim.step(steps)
    return sim.positions
