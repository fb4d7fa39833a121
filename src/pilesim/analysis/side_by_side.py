"""Two protocols, one table: the paper's claims and w_c(L) under each, with each one's verdicts.

The calibration rule (docs/reproduction.md) chooses the default protocol from N_L alone; every other
claim is a prediction.  This table puts the default's rows beside those of the scenario ``literal``
(the paper's open choices read literally), row by row, from each run's ``paper_comparison.csv`` and
``summary.csv``, and each one's tally by claim (:func:`pilesim.analysis.comparison.tally`); it
measures nothing itself.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .comparison import number_cell, tally, tally_line
from .verdicts import INFORMATION, NOT_RUN


def _cell(value, lo, hi) -> str:
    if not np.isfinite(value):
        return "—"
    interval = f" [{number_cell(lo)}, {number_cell(hi)}]" if np.isfinite(lo) and np.isfinite(hi) else ""
    return f"{number_cell(value, '{:.4g}')}{interval}"


def critical_width_rows(summary: pd.DataFrame) -> pd.DataFrame:
    """w_c(L) of a run's summary.csv as comparison-shaped rows (information: the paper shows it in its
    Fig. 5 only, without numbers; a flagged peak gives no value and says why)."""
    rows = []
    for _, r in summary.iterrows():
        if str(r["L"]) == "inf":
            continue  # w_c(inf) is a claim of the comparison already
        located = bool(r.get("peak_fit_ok")) and r.get("w_c") is not None and np.isfinite(float(r["w_c"]))
        rows.append(
            {
                "claim": "critical_width_points",
                "title": "w_c(L), the σ_h peak (Fig. 5, points)",
                "role": INFORMATION,
                "quantity": "w_c(L): the centre of the σ_h peak",
                "L": float(r["L"]),
                "paper_reads": "Fig. 5 (points)",
                "pilesim": float(r["w_c"]) if located else np.nan,
                "pilesim_lo": float(r["w_c_lo"]) if located else np.nan,
                "pilesim_hi": float(r["w_c_hi"]) if located else np.nan,
                "verdict": "information" if located else (r.get("peak_flag") or "no peak fitted"),
            }
        )
    return pd.DataFrame(rows)


def side_by_side_markdown(protocols: dict[str, tuple[pd.DataFrame, pd.DataFrame]]) -> str:
    """One markdown table: per row of the first protocol's comparison (and its w_c(L)), the claim and
    its verdict under each protocol, the paper's value, then each protocol's value [interval] and part
    verdict.  ``protocols``: name -> (the run's paper_comparison.csv, its summary.csv), the default first."""
    text = ["claim", "title", "role", "quantity", "paper_reads", "verdict"]
    tables, verdicts = {}, {}
    for name, (comparison, summary) in protocols.items():
        comparison = comparison.copy()
        comparison[text] = comparison[text].fillna("").astype(str)  # a CSV reads an empty text cell as NaN
        verdicts[name] = tally(comparison).set_index("claim")["verdict"]
        t = pd.concat([comparison, critical_width_rows(summary)], ignore_index=True)
        t[text] = t[text].fillna("").astype(str)
        tables[name] = t
    names = list(tables)
    head = "| claim | L | what is measured | paper | " + " | ".join(f"{n} [interval] | part" for n in names) + " |"
    lines = [head, "|---|---|---|---|" + "---|---|" * len(names)]
    keyed = {
        n: {(r["claim"], r["quantity"], number_cell(r["L"], "{:g}")): r for _, r in t.iterrows()}
        for n, t in tables.items()
    }
    seen = set()
    for _, r in tables[names[0]].iterrows():
        key = (r["claim"], r["quantity"], number_cell(r["L"], "{:g}"))
        claim = ""
        if r["claim"] not in seen:
            seen.add(r["claim"])
            missing = NOT_RUN if r["role"] != INFORMATION else INFORMATION  # a claim one protocol lacks
            said = "; ".join(f"{n}: **{verdicts[n].get(r['claim'], missing)}**" for n in names)
            claim = f"{r['title']} ({said})"
        cells = []
        for n in names:
            other = keyed[n].get(key)
            if other is None:
                cells.append("— | not run")
            else:
                cells.append(
                    f"{_cell(other['pilesim'], other['pilesim_lo'], other['pilesim_hi'])} | {other['verdict']}"
                )
        lines.append(f"| {claim} | {key[2]} | {key[1]} | {r['paper_reads']} | " + " | ".join(cells) + " |")
    counts = [f"{n}: {tally_line(protocols[n][0].fillna({'role': '', 'verdict': ''}))}" for n in names]
    return "\n".join(lines) + "\n\n" + "\n\n".join(counts) + "\n"
