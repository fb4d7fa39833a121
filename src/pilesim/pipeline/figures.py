"""Stage 5, Figs 1-5 and the figures beside them."""

from __future__ import annotations

import logging
from collections.abc import Sequence

from ..io import (
    read_bank,
    read_csv_tables,
    read_json,
    read_table,
)

log = logging.getLogger("pilesim")


def _chosen_pile(banks: Sequence[str], choice: str):
    """Fig. 1's pile: the one its choice file names, from whichever bank chunk holds it."""
    wanted = read_json(choice)["pile_id"]
    for path in banks:
        for p in read_bank(path):
            if p.pile_id == wanted:
                return p
    raise ValueError(f"{choice} names pile {wanted}, which none of {list(banks)} holds")


def fig1(
    banks: Sequence[str], choice: str, snapshot_tables: Sequence[str], outputs: Sequence[str], style: dict
) -> None:
    from ..plots import figures

    pile = _chosen_pile(banks, choice)
    snapshots = []
    for path in snapshot_tables:
        s = read_table(path)
        grains = s[s["grain"] >= 0]
        arch = grains.loc[grains["in_arch"], "grain"].to_numpy()
        snapshots.append(
            {
                "w": float(s["w"].iloc[0]),
                "grains": grains,
                "arch": arch if arch.size else None,
                "avalanche_size": int(s["avalanche_size"].iloc[0]),
                "centre_height": float(s["centre_height"].iloc[0]),
            }
        )
    figures.fig1(pile, snapshots, outputs, style)


def fig1_forces(
    banks: Sequence[str],
    choice: str,
    contact_tables: Sequence[str],
    widths: Sequence[float],
    outputs: Sequence[str],
    style: dict,
) -> None:
    """Force chains of Fig. 1's piles: the bank pile at rest, then after each discharge."""
    from ..export import contact_segments, pile_frame
    from ..plots import figures

    pile = _chosen_pile(banks, choice)
    panels = [(f"(a) L = {pile.length:g}, before discharge", contact_segments(pile_frame(pile)), 0.0)]
    for k, (path, w) in enumerate(zip(contact_tables, widths)):
        panels.append((f"({chr(98 + k)}) after the discharge at w = {w:g}", read_table(path), float(w)))
    figures.force_chains(pile.length, panels, outputs, style)


def fig2(
    cdf_table: str,
    regime_table: str,
    length: float,
    widths: Sequence[float] | None,
    outputs: Sequence[str],
    style: dict,
) -> None:
    from ..plots import figures

    figures.fig2(read_table(cdf_table), length, widths, outputs, style, read_table(regime_table))


def collapse_probability(regime_table: str, outputs: Sequence[str], style: dict) -> None:
    from ..plots import figures

    figures.collapse_probability(read_table(regime_table), outputs, style)


def fig3(height_table: str, outputs: Sequence[str], style: dict) -> None:
    from ..plots import figures

    figures.fig3(read_table(height_table), outputs, style)


def fig4(height_table: str, peak_table: str, outputs: Sequence[str], style: dict) -> None:
    from ..plots import figures

    figures.fig4(read_table(height_table), read_table(peak_table), outputs, style)


def fig5(
    peak_table: str,
    critical_json: str,
    outputs: Sequence[str],
    style: dict,
    collapse_sizes: str | None = None,
    collapse_joint: str | None = None,
) -> None:
    from ..plots import figures

    sizes = read_csv_tables([collapse_sizes], "why_not") if collapse_sizes else None
    joint = read_json(collapse_joint) if collapse_joint else None
    figures.fig5(read_table(peak_table), read_json(critical_json), outputs, style, sizes, joint)


def collapse_scaling(regime_table: str, collapse_joint: str, outputs: Sequence[str], style: dict) -> None:
    from ..plots import collapse

    collapse.collapse_scaling(read_table(regime_table), read_json(collapse_joint), outputs, style)
