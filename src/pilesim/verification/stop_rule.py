"""Stop when the answer is known: can a discharge end before the whole heap is static?

A discharge needs s (the grains through the hole) and h (the heap's height on x = 0). Both are
fixed once the neighbourhood of the hole is at rest (``at_rest_near_centre``) at two checks in a
row, even while the far flanks still creep -- if that is true. This study runs every discharge to
the strict criteria while evaluating the candidate rule at every check (the hook of
``discharge``: the trajectory is the same), and compares s and h at the moment the candidate rule
would have stopped with the strict answer, with the steps it would have saved.

It also measures what no stop rule can beat: the first check from which s and h (within
``H_TOLERANCE``) stay at the strict answer to the end (``steps_known``). A rule that knew the future
would stop there; the steps after it are the most any rule, this one or another, could save.
"""

from __future__ import annotations

import pandas as pd

from ..deposition import deposit
from ..discharge import DischargeProtocol, centre_height, discharge, grain_steps_at
from ..equilibrium import at_rest_near_centre, creep_since, snapshot

#: h counts as the strict answer within this many d (the proof criterion of the stop-rule study)
H_TOLERANCE = 1e-3


def answer_known(trace, s_final: int, h_final: float, steps_final: int, n_final: int) -> tuple[int, float, float]:
    """From a trace of checks ``(steps_done, grains, s, h)`` (the start first): the step of the first
    check from which s equals ``s_final`` and h is within ``H_TOLERANCE`` of ``h_final`` at every
    later check and at the end; with the grain-steps (steps times the grains present, the cost)
    before it and in the whole run."""
    points = [(t[0], t[1], t[2], t[3]) for t in trace] + [(steps_final, n_final, s_final, h_final)]
    first = len(points) - 1
    while first > 0 and points[first - 1][2] == s_final and abs(points[first - 1][3] - h_final) <= H_TOLERANCE:
        first -= 1
    cost = grain_steps_at(points)
    return min(points[first][0], steps_final), float(cost[first]), float(cost[-1])


def _first_stop(trace, k: int, confirmations: int) -> int:
    """The index of the first check at which candidate ``k`` held at ``confirmations`` checks in a row
    (trace[0] is the start), or len(trace): never before the strict rule, so it stops with it."""
    for a in range(confirmations, len(trace)):
        if all(t[4][k] for t in trace[a - confirmations + 1 : a + 1]):
            return a
    return len(trace)


def stop_rule_study(
    lengths,
    widths,
    piles: int,
    seed: int = 1,
    margins=(2.0, 3.0, 5.0),
    protocol: DischargeProtocol | None = None,
    creep=(),
) -> pd.DataFrame:
    """One row per (L, w, pile, candidate): s and h strict and at the candidate's stop, and the steps
    of each. The candidates: ``near_centre`` (the grains within w/2 + margin of the centre at rest,
    ``at_rest_near_centre``), one per margin; ``creep`` (no grain anywhere moved more than the
    tolerance, in d, since the last check, and none in the hole: ``creep_since``), one per tolerance."""
    protocol = protocol or DischargeProtocol()
    crit = protocol.equilibrium
    candidates = [("near_centre", float(m)) for m in margins] + [("creep", float(c)) for c in creep]
    rows = []
    for length in lengths:
        bank = [deposit(float(length), seed, pile_id=k) for k in range(piles)]
        for pile in bank:
            for w in widths:
                trace = []
                last = [None]

                def record(sim, floor, w=w, trace=trace, last=last):
                    pos, d = sim.positions, sim.diameters
                    creep = creep_since(sim, last[0])
                    last[0] = snapshot(sim)
                    held = [
                        at_rest_near_centre(sim, 0.5 * w + value, crit) if rule == "near_centre" else creep <= value
                        for rule, value in candidates
                    ]
                    h = centre_height(pos[:, 0], pos[:, 1], d)
                    trace.append((sim.steps_done, sim.n, sim.left_through_hole, h, held))

                r = discharge(pile, float(w), protocol=protocol, on_check=record)
                known_at, cost_known, cost = answer_known(
                    trace, r.avalanche_size, r.centre_height, r.steps, len(r.grains)
                )
                ends = [(t[0], t[2], t[3]) for t in trace] + [(r.steps, r.avalanche_size, r.centre_height)]
                cost_before = grain_steps_at(trace + [(r.steps, len(r.grains))])
                for k, (rule, value) in enumerate(candidates):
                    at = _first_stop(trace, k, crit.confirmations)
                    stop = ends[at]
                    rows.append(
                        {
                            "L": float(length),
                            "w": float(w),
                            "pile_id": pile.pile_id,
                            "rule": rule,
                            "threshold": value,
                            "s_strict": r.avalanche_size,
                            "h_strict": r.centre_height,
                            "steps_strict": r.steps,
                            "s_early": stop[1],
                            "h_early": stop[2],
                            "steps_early": min(stop[0], r.steps),
                            "grain_steps_early": float(cost_before[at]),
                            "steps_known": known_at,
                            "grain_steps_known": cost_known,
                            "grain_steps_strict": cost,
                        }
                    )
    t = pd.DataFrame(rows)
    t["same_s"] = t["s_early"] == t["s_strict"]
    t["h_gap"] = (t["h_early"] - t["h_strict"]).abs()
    t["saving"] = 1.0 - t["steps_early"] / t["steps_strict"]
    t["known_saving"] = 1.0 - t["steps_known"] / t["steps_strict"]
    return t


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per candidate (rule, threshold): discharges, how many have identical s and h within 1e-3, the
    worst h gap, the step saving; and, the same on every row (it depends on no candidate), the saving
    of a rule that stopped as soon as the answer was final, in steps and in grain-steps: what no stop
    rule can beat."""
    out = []
    for (rule, threshold), g in table.groupby(["rule", "threshold"], sort=False):
        out.append(
            {
                "rule": rule,
                "threshold": threshold,
                "discharges": len(g),
                "same_s": int(g["same_s"].sum()),
                "same_s_and_h": int((g["same_s"] & (g["h_gap"] <= H_TOLERANCE)).sum()),
                "h_within_1e-3": int((g["h_gap"] <= 1e-3).sum()),
                "worst_h_gap": float(g["h_gap"].max()),
                "step_saving": float(1.0 - g["steps_early"].sum() / g["steps_strict"].sum()),
                "grain_step_saving": float(1.0 - g["grain_steps_early"].sum() / g["grain_steps_strict"].sum()),
                "known_step_saving": float(1.0 - g["steps_known"].sum() / g["steps_strict"].sum()),
                "known_grain_step_saving": float(1.0 - g["grain_steps_known"].sum() / g["grain_steps_strict"].sum()),
            }
        )
    return pd.DataFrame(out)


def bound_by_length(table: pd.DataFrame) -> pd.DataFrame:
    """Per L (and over all): the discharges and the saving of a rule that stopped as soon as s and h
    were final, in steps and in grain-steps (the CPU): the most any stop rule could save there."""
    one = table.drop_duplicates(["L", "w", "pile_id"])
    groups = [(float(length), g) for length, g in one.groupby("L")] + [("all", one)]
    return pd.DataFrame(
        [
            {
                "L": length,
                "discharges": len(g),
                "known_step_saving": float(1.0 - g["steps_known"].sum() / g["steps_strict"].sum()),
                "known_grain_step_saving": float(1.0 - g["grain_steps_known"].sum() / g["grain_steps_strict"].sum()),
            }
            for length, g in groups
        ]
    )
