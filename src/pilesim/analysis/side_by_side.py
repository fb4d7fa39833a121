"""Two protocols, one table: the paper's rows and w_c(L) under each, with each one's verdict.

The calibration rule (docs/reproduction.md) chooses the default protocol from N_L alone; every other
row is a prediction.  This table puts the default's predictions beside those of the scenario
``literal`` (the paper's open choices read literally), row by row, from each run's
``paper_comparison.csv`` and ``summary.csv``; it measures nothing itself.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from .comparison import number_cell


def _cell(value, lo, hi) -> str:
    if not np.isfinite(value):
        return "—"
    interval = f" [{number_cell(lo)}, {number_cell(hi)}]" if np.isfinite(lo) and np.isfinite(hi) else ""
    return f"{number_cell(value, '{:.4g}')}{interval}"


def _paper_cell(r) -> str:
    if r.get("paper_reads"):
        return str(r["paper_reads"])
    if not r.get("paper_error_kind"):
        return ("+" if r["paper"] > 0 else "−") + " (trend)"
    return f"{number_cell(r['paper'])} ± {number_cell(r['paper_error'])}"


def critical_width_rows(summary: pd.DataFrame) -> pd.DataFrame:
    """w_c(L) of a run's summary.csv as comparison-shaped rows (no paper value: a prediction the paper
    shows in its Fig. 5 only; a flagged peak gives no value and says why)."""
    rows = []
    for _, r in summary.iterrows():
        if str(r["L"]) == "inf":
            continue  # w_c(inf) is a row of the comparison already
        located = bool(r.get("peak_fit_ok")) and r.get("w_c") is not None and np.isfinite(float(r["w_c"]))
        rows.append(
            {
                "quantity": "w_c(L): the centre of the sigma_h peak",
                "L": float(r["L"]),
                "paper": np.nan,
                "paper_error": np.nan,
                "paper_error_kind": "",
                "paper_reads": "Fig. 5 (points)",
                "pilesim": float(r["w_c"]) if located else np.nan,
                "pilesim_lo": float(r["w_c_lo"]) if located else np.nan,
                "pilesim_hi": float(r["w_c_hi"]) if located else np.nan,
                "verdict": "prediction" if located else (r.get("peak_flag") or "no peak fitted"),
            }
        )
    return pd.DataFrame(rows)


def side_by_side_markdown(protocols: dict[str, tuple[pd.DataFrame, pd.DataFrame]]) -> str:
    """One markdown table: per row of the first protocol's comparison (and its w_c(L)), the paper's
    value, then each protocol's value [interval] and verdict.  ``protocols``: name -> (the run's
    paper_comparison.csv, its summary.csv), the default first."""
    text = ["quantity", "paper_error_kind", "paper_reads", "verdict"]
    tables = {}
    for name, (comparison, summary) in protocols.items():
        t = pd.concat([comparison, critical_width_rows(summary)], ignore_index=True)
        t[text] = t[text].fillna("").astype(str)  # a CSV reads an empty text cell as NaN
        tables[name] = t
    names = list(tables)
    head = "| quantity | L | paper | " + " | ".join(f"{n} [interval] | verdict" for n in names) + " |"
    lines = [head, "|---|---|---|" + "---|---|" * len(names)]
    keyed = {n: {(r["quantity"], number_cell(r["L"], "{:g}")): r for _, r in t.iterrows()} for n, t in tables.items()}
    for _, r in tables[names[0]].iterrows():
        key = (r["quantity"], number_cell(r["L"], "{:g}"))
        cells = []
        for n in names:
            other = keyed[n].get(key)
            if other is None:
                cells.append("— | not run")
            else:
                cells.append(
                    f"{_cell(other['pilesim'], other['pilesim_lo'], other['pilesim_hi'])} | {other['verdict']}"
                )
        lines.append(f"| {key[0]} | {key[1]} | {_paper_cell(r)} | " + " | ".join(cells) + " |")
    counts = []
    for n in names:
        v = tables[n]["verdict"].value_counts()
        counts.append(f"{n}: " + ", ".join(f"{c} {k}" for k, c in v.items()))
    return "\n".join(lines) + "\n\nVerdicts, " + "; ".join(counts) + ".\n"
