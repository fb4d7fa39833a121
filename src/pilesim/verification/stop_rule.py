"""Stop when the answer is known: can a discharge end before the whole heap is static?

A discharge needs s (the grains through the hole) and h (the heap's height on x = 0). Both are
fixed once the neighbourhood of the hole is at rest (``at_rest_near_centre``) at two checks in a
row, even while the far flanks still creep -- if that is true. This study runs every discharge to
the strict criteria while evaluating the candidate rule at every check (the hook of
``discharge``: the trajectory is the same), and compares s and h at the moment the candidate rule
would have stopped with the strict answer, with the steps it would have saved.
"""

from __future__ import annotations

import pandas as pd

from ..deposition import deposit
from ..discharge import DischargeProtocol, centre_height, discharge
from ..equilibrium import at_rest_near_centre


def stop_rule_study(
    lengths, widths, piles: int, seed: int = 1, margins=(2.0, 3.0, 5.0), protocol: DischargeProtocol | None = None
) -> pd.DataFrame:
    """One row per (L, w, pile, margin): s and h strict and at the candidate stop, and the steps of each."""
    protocol = protocol or DischargeProtocol()
    crit = protocol.equilibrium
    rows = []
    for length in lengths:
        bank = [deposit(float(length), seed, pile_id=k) for k in range(piles)]
        for pile in bank:
            for w in widths:
                trace = []

                def record(sim, floor, w=w, trace=trace):
                    pos, d = sim.positions, sim.diameters
                    known = [at_rest_near_centre(sim, 0.5 * w + m, crit) for m in margins]
                    trace.append((sim.steps_done, sim.left_through_hole, centre_height(pos[:, 0], pos[:, 1], d), known))

                r = discharge(pile, float(w), protocol=protocol, on_check=record)
                for k, margin in enumerate(margins):
                    stop = None
                    for a in range(crit.confirmations, len(trace)):  # trace[0] is the start
                        run = trace[a - crit.confirmations + 1 : a + 1]
                        if all(t[3][k] for t in run):
                            stop = trace[a]
                            break
                    if stop is None:  # never before the strict rule: it stops with it
                        stop = (r.steps, r.avalanche_size, r.centre_height, None)
                    rows.append(
                        {
                            "L": float(length),
                            "w": float(w),
                            "pile_id": pile.pile_id,
                            "margin": margin,
                            "s_strict": r.avalanche_size,
                            "h_strict": r.centre_height,
                            "steps_strict": r.steps,
                            "s_early": stop[1],
                            "h_early": stop[2],
                            "steps_early": min(stop[0], r.steps),
                        }
                    )
    t = pd.DataFrame(rows)
    t["same_s"] = t["s_early"] == t["s_strict"]
    t["h_gap"] = (t["h_early"] - t["h_strict"]).abs()
    t["saving"] = 1.0 - t["steps_early"] / t["steps_strict"]
    return t


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per margin: discharges, how many have identical s and h within 1e-3, the worst h gap, the step saving."""
    out = []
    for margin, g in table.groupby("margin"):
        out.append(
            {
                "margin": margin,
                "discharges": len(g),
                "same_s": int(g["same_s"].sum()),
                "h_within_1e-3": int((g["h_gap"] <= 1e-3).sum()),
                "worst_h_gap": float(g["h_gap"].max()),
                "step_saving": float(1.0 - g["steps_early"].sum() / g["steps_strict"].sum()),
            }
        )
    return pd.DataFrame(out)
