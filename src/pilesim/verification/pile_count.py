"""The pile-count gap: which of the deposition protocol's open choices move N, and by how much.

Each named choice changes one value of the protocol or the physics away from the default and
deposits the same piles (the same random streams: seed, L and pile id) again, so that the change
in N is measured pile by pile (paired differences, much tighter than two independent means).
Release height and layer size are given per L (as fractions of L) because the paper states them
that way.
"""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pandas as pd

from ..deposition import DepositionProtocol, default_layer_interval, deposit
from ..equilibrium import EquilibriumCriteria
from ..params import Params

# name -> (what it changes, in words; a function L -> (params overrides, deposition overrides))
CHOICES: dict[str, tuple[str, object]] = {
    "default": ("the protocol as in docs/model.md", lambda L: ({}, {})),
    "release_half_L": ("layers released at y = L/2, not L", lambda L: ({}, {"release_height": 0.5 * L})),
    "release_2L": ("layers released at y = 2 L", lambda L: ({}, {"release_height": 2.0 * L})),
    "layer_quarter_floor": (
        "a layer covers a quarter of the floor (L/4 grains)",
        lambda L: ({}, {"grains_per_layer": max(1, round(L / 4))}),
    ),
    "layer_whole_floor": (
        "a layer covers the whole floor (0.9 L grains)",
        lambda L: ({}, {"grains_per_layer": max(1, round(0.9 * L))}),
    ),
    "rain_half_rate": (
        "one layer every 2/f (half the rain rate)",
        lambda L: ({}, {"layer_interval": 2.0 * default_layer_interval(Params())}),
    ),
    "rain_double_rate": (
        "one layer every 1/(2f) (twice the rain rate)",
        lambda L: ({}, {"layer_interval": 0.5 * default_layer_interval(Params())}),
    ),
    "rain_stop_strict": ("rain stops at a 0.5 % plateau, not 2 %", lambda L: ({}, {"stationary_tolerance": 0.005})),
    "rain_stop_loose": ("rain stops at a 10 % plateau", lambda L: ({}, {"stationary_tolerance": 0.10})),
    "short_wait": (
        "recorded at a 1000x looser equilibrium (a short wait)",
        lambda L: ({}, {"equilibrium": dataclasses.asdict(EquilibriumCriteria().scaled(1000.0))}),
    ),
    "removal_shallow": ("grains leave at y < -0.5, not -1.05", lambda L: ({"removal_depth": 0.5}, {})),
    "removal_deep": ("grains leave at y < -5", lambda L: ({"removal_depth": 5.0}, {})),
    "clip_tensile": ("tensile normal force clipped, F_n = max(F_n, 0)", lambda L: ({"clip_tensile": True}, {})),
    "sizes_narrow": ("diameters uniform in [0.99, 1.01]", lambda L: ({"diameter_min": 0.99, "diameter_max": 1.01}, {})),
    "sizes_wide": ("diameters uniform in [0.8, 1.2]", lambda L: ({"diameter_min": 0.8, "diameter_max": 1.2}, {})),
    # the readings of the paper's text (docs/model.md, "Readings of the paper"), each alone
    "stack_units": (
        "k_n, k_t in units of the weight of a complete stack, N_stack(L) = L(L+1)/2 grains",
        lambda L: ({"force_unit": "stack"}, {}),
    ),
    "tangential_printed": (
        "Eqs. (2) and (4) as printed: the applied force capped, the stored spring kept",
        lambda L: ({"tangential_law": "printed"}, {}),
    ),
    "damping_lightest": (
        "one gamma_c for every contact, from the lightest grain's mass",
        lambda L: ({"damping_mass": "lightest"}, {}),
    ),
    "damping_heaviest": ("one gamma_c for every contact, from m_max", lambda L: ({"damping_mass": "heaviest"}, {})),
    "dispersion_sd": (
        "5 % as the standard deviation: d uniform in [1 - 0.05 sqrt 3, 1 + 0.05 sqrt 3]",
        lambda L: ({"diameter_min": 1.0 - 0.05 * 3**0.5, "diameter_max": 1.0 + 0.05 * 3**0.5}, {}),
    ),
}
#: the candidates of the calibration rule (docs/reproduction.md), the default first
READINGS = (
    "default",
    "stack_units",
    "tangential_printed",
    "damping_lightest",
    "damping_heaviest",
    "dispersion_sd",
    "clip_tensile",
)


def overrides_of(choice: str, length: float) -> tuple[dict, dict]:
    """(params overrides, deposition overrides) of a named choice at L, or of two joined by "+"
    (a combination of the calibration rule); two that set the same value are refused."""
    physics, protocol = {}, {}
    for name in choice.split("+"):
        p, d = CHOICES[name][1](length)
        if set(p) & set(physics) or set(d) & set(protocol):
            raise ValueError(f"{choice!r}: {name} sets a value another part of the combination sets")
        physics, protocol = {**physics, **p}, {**protocol, **d}
    return physics, protocol


def deposit_counts(length: float, piles: int, choice: str, seed: int) -> list[int]:
    """N of piles 0..piles-1 at L deposited under one named choice."""
    return [r["N"] for r in deposit_records(length, piles, choice, seed)]


def deposit_records(length: float, piles: int, choice: str, seed: int) -> list[dict]:
    """Piles 0..piles-1 at L deposited under one named choice: N, whether each reached the bank's
    static equilibrium, and its wall time on one core."""
    physics, protocol = overrides_of(choice, float(length))
    params = Params.from_dict(physics)
    prot = DepositionProtocol.from_dict(protocol)
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # an unrelaxed pile is counted, not warned
        for k in range(piles):
            pile = deposit(float(length), seed, params, prot, pile_id=k)
            out.append({"N": pile.n, "equilibrium": bool(pile.meta["equilibrium"]), "wall_s": pile.timing["wall_s"]})
    return out


def pile_count_study(lengths, piles, choices=None, seed: int = 2010) -> pd.DataFrame:
    """One row per (choice, L): mean N, its standard error, and the paired shift from the default."""
    choices = list(choices or CHOICES)
    if "default" not in choices:
        choices = ["default", *choices]
    rows = []
    for length, n_piles in zip(lengths, piles):
        default = deposit_records(length, n_piles, "default", seed)
        base = np.array([r["N"] for r in default], float)
        for choice in choices:
            records = default if choice == "default" else deposit_records(length, n_piles, choice, seed)
            n = np.array([r["N"] for r in records], float)
            shift = n - base
            se_shift = float(np.std(shift, ddof=1) / np.sqrt(n.size)) if n.size > 1 else float("nan")
            rows.append(
                {
                    "choice": choice,
                    "what": " and ".join(CHOICES[name][0] for name in choice.split("+")),
                    "L": float(length),
                    "piles": int(n.size),
                    "N_mean": float(n.mean()),
                    "N_se": float(np.std(n, ddof=1) / np.sqrt(n.size)) if n.size > 1 else float("nan"),
                    "shift": float(shift.mean()),
                    "shift_se": se_shift,
                    "shift_percent": float(100.0 * shift.mean() / base.mean()),
                    "unrelaxed": sum(not r["equilibrium"] for r in records),
                    "cpu_s_per_pile": float(np.mean([r["wall_s"] for r in records])),
                }
            )
    return pd.DataFrame(rows)


def pile_count_markdown(table: pd.DataFrame, paper: dict[float, float] | None = None) -> str:
    """The README table: N_L under each choice, with the paired shift from the default."""
    lengths = sorted(table["L"].unique())
    head = "| choice | " + " | ".join(f"N{length:g} (shift)" for length in lengths) + " |"
    lines = [head, "|---|" + "---|" * len(lengths)]
    if paper:
        lines.append("| paper | " + " | ".join(f"{paper.get(length, float('nan')):g}" for length in lengths) + " |")
    for choice, g in table.groupby("choice", sort=False):
        cells = []
        for length in lengths:
            r = g[g["L"] == length].iloc[0]
            if choice == "default":
                cells.append(f"{r['N_mean']:.1f} ± {r['N_se']:.1f}")
            else:
                cells.append(
                    f"{r['N_mean']:.1f} ({r['shift']:+.1f} ± {r['shift_se']:.1f}, {r['shift_percent']:+.0f} %)"
                )
        lines.append(f"| {choice}: {g['what'].iloc[0]} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
