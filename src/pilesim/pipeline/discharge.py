"""Stage 2, one discharge per pile and width: a chunk of the bank discharged at w, the refined widths."""

from __future__ import annotations

import logging
from collections.abc import Sequence

import pandas as pd

from ..config import make_discharge, make_params
from ..discharge import discharge
from ..io import (
    read_bank,
    read_tables,
    write_json,
    write_table,
)

log = logging.getLogger("pilesim")


def discharge_chunk(bank: str, w: float, physics: dict, protocol: dict, out: str, timing_out: str) -> None:
    """One discharge per bank pile at width w; their wall times go to ``timing_out``, apart from the results."""
    params, proto = make_params(physics), make_discharge(protocol)
    piles = read_bank(bank)
    rows, timing = [], []
    for done, pile in enumerate(piles, start=1):
        r = discharge(pile, w, params, proto)
        rows.append(r.row())
        timing.append(r.timing_row())
        log.info(
            "L=%g w=%g pile %d: s=%d, h/L=%.4f, %s after %d steps -- piles done %d/%d",
            pile.length,
            w,
            pile.pile_id,
            r.avalanche_size,
            r.centre_height_over_length,
            r.stopped_by,
            r.steps,
            done,
            len(piles),
        )
        if r.stopped_by != "equilibrium":
            log.warning("L=%g w=%g pile %d stopped by the time cap", pile.length, w, pile.pile_id)
    write_table(pd.DataFrame(rows), out)
    write_table(pd.DataFrame(timing), timing_out)


def refine_widths(coarse: dict[str, Sequence[str]], widths: dict, outs: Sequence[str]) -> None:
    """For every L (``coarse``: its coarse discharge tables, by L, in the order of ``outs``), the
    widths added inside its peak window, from sigma_h(w) on the coarse grid (``widths``: the
    configuration's, with its ``refine``); one JSON record of the choice per L."""
    from ..analysis import refinement
    from ..config import widths_at_length

    refine = widths.get("refine") or {"step": None, "half_width": None}  # None: the coarse grid only
    for (length, tables), out in zip(coarse.items(), outs, strict=True):
        at = widths_at_length(widths, float(length))
        w, sigma, top, added = refinement.refine_grid(read_tables(tables), float(length), at)
        log.info("L = %s: coarse sigma_h/L largest at w = %s; %d widths added: %s", length, top, len(added), added)
        write_json(
            {
                "L": float(length),
                "coarse_widths": [float(x) for x in w],
                "coarse_sigma_h_over_L": [float(x) for x in sigma],
                "peak_w": top,
                "step": None if refine["step"] is None else float(refine["step"]),
                "half_width": None if refine["half_width"] is None else float(refine["half_width"]),
                "added": added,
            },
            out,
        )


def concat_tables(inputs: Sequence[str], out: str) -> None:
    write_table(read_tables(inputs), out)


def fig1_pile(
    banks: Sequence[str],
    pile_id: int | None,
    candidates: int,
    widths: Sequence[float],
    outcomes: Sequence[str],
    physics: dict,
    protocol: dict,
    out: str,
    grain_outs: Sequence[str],
    contact_outs: Sequence[str],
) -> None:
    """Fig. 1's pile, chosen by rule: the first candidate whose discharges end as ``outcomes``
    (or the given ``pile_id``); writes the choice, how often candidates match, and its snapshots."""
    from scipy.stats import binomtest

    from ..export import snapshot

    params, discharge_protocol = make_params(physics), make_discharge(protocol)

    bank = [p for path in banks for p in read_bank(path)]
    ids = [pile_id] if pile_id is not None else list(range(candidates))
    seen, chosen, best = {}, None, (-1, None)
    for k in ids:
        pile = next(p for p in bank if p.pile_id == k)
        shots = [snapshot(pile, float(w), params, discharge_protocol) for w in widths]
        seen[k] = [s[2] for s in shots]
        score = sum(a == b for a, b in zip(seen[k], outcomes))
        if pile_id is None and score == len(widths) and chosen is None:
            chosen = (k, shots)
        if score > best[0]:
            best = (score, (k, shots))
        log.info("Fig. 1 candidate pile %d: %s", k, ", ".join(f"w={w:g} {o}" for w, o in zip(widths, seen[k])))
    matched = chosen is not None or pile_id is not None
    k, shots = chosen or best[1]
    matches = sum(all(a == b for a, b in zip(v, outcomes)) for v in seen.values())
    interval = binomtest(matches, len(seen)).proportion_ci(0.95, method="wilson")
    rule = (
        f"pile {pile_id} as configured"
        if pile_id is not None
        else f"the first of piles 0..{candidates - 1} whose discharges end as {list(outcomes)}"
        + ("" if chosen else "; none did, so the pile matching most widths is shown")
    )
    for (grains, contacts, _), g_out, c_out in zip(shots, grain_outs, contact_outs):
        write_table(grains, g_out)
        write_table(contacts, c_out)
    write_json(
        {
            "L": float(bank[0].length),
            "pile_id": int(k),
            "rule": rule,
            "matched": bool(matched),
            "widths": [float(w) for w in widths],
            "wanted": list(outcomes),
            "outcomes": {str(p): v for p, v in seen.items()},
            "candidates": len(seen),
            "matches": int(matches),
            "match_share": matches / len(seen),
            "match_share_lo": float(interval.low),
            "match_share_hi": float(interval.high),
        },
        out,
    )
