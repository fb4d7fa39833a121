"""Where a discharge's time goes (flow, settling, checks) and what the Verlet skin costs."""

from __future__ import annotations

import os
import statistics
import time

import numpy as np

from ..io import fixture_path, read_pile
from ..params import Params

#: the standard scene's Verlet skin, fixed (with its dt = 1e-3) so that its rate compares across
#: commits and with LAMMPS; Params.skin, the workflow's, is tuned for the stages' coarser steps
from .scene import cpu_model, timed_run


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
    from ..deposition import deposit
    from ..discharge import discharge
    from ..equilibrium import equilibrium_figures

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
    from ..deposition import deposit
    from ..discharge import discharge, grain_steps_at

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
