"""The calibration rule of docs/reproduction.md, applied: which reading of the paper's text becomes the
default protocol, decided by N_L alone.

Input: one row per deposited pile (choice, L, pile, N, equilibrium, wall_s and,
from 0.6.0, cpu_s), the same piles under every
candidate.  :func:`summary` gives N_L per candidate with its standard error and the paired shift from
the default; :func:`verdict` applies the rule: a candidate passes if every pile reached static
equilibrium and |N_L - P_L| <= s_L at every size it ran; among those that pass the smallest
Z = sqrt(mean ((N_L - P_L)/s_L)^2) wins, a Z within ``TIE`` of the best being a tie that goes to the
more literal reading (``LITERAL_ORDER``), and a candidate whose default study would take longer than
``MAX_STUDY_S`` is taken only if no cheaper one passes.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: most literal first (docs/reproduction.md, "The calibration rule", item 4)
LITERAL_ORDER = (
    "stack_units",
    "tangential_printed",
    "damping_lightest",
    "damping_heaviest",
    "default",
    "dispersion_sd",
    "clip_tensile",
)
#: two Z closer than this are a tie
TIE = 0.1
#: the default study's wall on 2 cores that a candidate may cost at most (30 min)
MAX_STUDY_S = 1800.0


def summary(records: pd.DataFrame) -> pd.DataFrame:
    """One row per (choice, L): piles, mean N and its standard error, the shift from the default's
    same piles and its standard error, unrelaxed piles, mean seconds per pile (CPU where recorded, else wall)."""
    rows = []
    base = records[records["choice"] == "default"].set_index(["L", "pile"])["N"]
    for (choice, length), g in records.groupby(["choice", "L"], sort=False):
        n = g["N"].to_numpy(float)
        paired = g.set_index(["L", "pile"])["N"].sub(base).dropna().to_numpy(float)
        rows.append(
            {
                "choice": choice,
                "L": float(length),
                "piles": int(n.size),
                "N_mean": float(n.mean()),
                "N_se": float(n.std(ddof=1) / math.sqrt(n.size)) if n.size > 1 else math.nan,
                "shift": float(paired.mean()) if paired.size else math.nan,
                "shift_se": float(paired.std(ddof=1) / math.sqrt(paired.size)) if paired.size > 1 else math.nan,
                "unrelaxed": int((~g["equilibrium"].astype(bool)).sum()),
                # CPU seconds where recorded (0.6.0 on): the wall also counts whatever shares the cores
                "cost_s_per_pile": float(g["cpu_s" if "cpu_s" in g else "wall_s"].mean()),
            }
        )
    return pd.DataFrame(rows)


def verdict(table: pd.DataFrame, paper: dict[float, tuple[float, float]], default_study_s: float) -> pd.DataFrame:
    """One row per candidate of ``table`` (:func:`summary`): the sizes it ran, whether it passes and
    why not, Z, its predicted default-study wall (``default_study_s`` times its wall per pile over the
    default's, summed over the sizes it ran), its rank, and ``chosen`` for the one the rule picks."""
    default = table[table["choice"] == "default"].set_index("L")
    out = []
    for choice, g in table.groupby("choice", sort=False):
        g = g.set_index("L")
        sizes = sorted(length for length in g.index if length in paper)
        z = [(g.at[length, "N_mean"] - paper[length][0]) / paper[length][1] for length in sizes]
        outside = [f"{length:g}" for length, zl in zip(sizes, z) if abs(zl) > 1.0]
        unrelaxed = int(g["unrelaxed"].sum())
        cost = sum(g.at[length, "cost_s_per_pile"] for length in sizes) / max(
            sum(default.at[length, "cost_s_per_pile"] for length in sizes if length in default.index), 1e-300
        )
        reasons = []
        if outside:
            reasons.append(f"outside the paper's spread at L = {', '.join(outside)}")
        if unrelaxed:
            reasons.append(f"{unrelaxed} pile(s) not at rest within the cap")
        if not reasons and len(sizes) < len(paper):
            # a candidate within the spread at the sizes it ran, not yet run at the others: its runs are
            # unfinished, so it is not judged (a reading of item 2, made at 0.6.0 after the runs: every
            # candidate deposits every size, and a fail at one size ends a candidate's runs)
            reasons.append(f"not judged: run at L = {', '.join(f'{x:g}' for x in sizes)} only")
        out.append(
            {
                "choice": choice,
                "sizes": " ".join(f"{length:g}" for length in sizes),
                "passes": not reasons,
                "why_not": "; ".join(reasons),
                "Z": float(np.sqrt(np.mean(np.square(z)))) if z else math.nan,
                "study_s": default_study_s * cost,
            }
        )
    result = pd.DataFrame(out)
    result["chosen"] = False
    passing = result[result["passes"]]
    if len(passing):
        cheap = passing[passing["study_s"] <= MAX_STUDY_S]
        pool = cheap if len(cheap) else passing
        best = pool["Z"].min()
        tied = pool[pool["Z"] <= best + TIE]
        rank = {name: k for k, name in enumerate(LITERAL_ORDER)}
        winner = min(tied["choice"], key=lambda name: rank.get(name, len(rank)))
        result.loc[result["choice"] == winner, "chosen"] = True
    return result


def markdown(
    table: pd.DataFrame, decided: pd.DataFrame, paper: dict[float, tuple[float, float]], choose: bool = True
) -> str:
    """The candidates' N_L against the paper's, and the rule's verdict on each (``choose`` False: only
    whether each passes, as for candidates the rule did not need); a verdict on fewer sizes than the
    table's says on which."""
    lengths = sorted(table["L"].unique())
    lines = [
        "| candidate | " + " | ".join(f"N{length:g}" for length in lengths) + " | Z | passes | default study |",
        "|---|" + "---|" * len(lengths) + "---|---|---|",
        "| paper | " + " | ".join(f"{paper[length][0]:g} ± {paper[length][1]:g}" for length in lengths) + " | | | |",
    ]
    for _, d in decided.iterrows():
        g = table[table["choice"] == d["choice"]].set_index("L")
        cells = [
            f"{g.at[length, 'N_mean']:.1f} ± {g.at[length, 'N_se']:.1f}" if length in g.index else "not run"
            for length in lengths
        ]
        verdict_cell = "**chosen**" if d["chosen"] and choose else ("yes" if d["passes"] else f"no: {d['why_not']}")
        if d["passes"] and d["sizes"] != " ".join(f"{length:g}" for length in lengths):
            verdict_cell += f" (on L = {d['sizes'].replace(' ', ', ')} only)"
        lines.append(
            f"| {d['choice']} | "
            + " | ".join(cells)
            + f" | {d['Z']:.2f} | {verdict_cell} | {d['study_s'] / 60:.0f} min |"
        )
    return "\n".join(lines) + "\n"
