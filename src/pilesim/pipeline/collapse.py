"""Stage 3b, the collapse probability: w_half(L) per size and the joint fit over L (w_c from every
discharge, docs/model.md "The collapse probability")."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..analysis import collapse as cp
from ..analysis import scaling
from ..io import read_tables, write_csv, write_json, write_table

#: the second threshold of docs/model.md: h/L below it counts as collapsed, to show the choice of
#: h = 0 changes no estimate beyond its error
CHECK_THRESHOLD = 0.05


def size_table(d: pd.DataFrame, link: str, replicates: int, confidence: float, seed: int):
    """One row per L: w_half with its intervals, the predicted sigma_h peak, the estimate at h/L <
    0.05 and on a quarter and a half of the piles; and the bootstrap replicates of w_half."""
    rows, reps = [], []
    lengths = sorted(d["L"].unique())
    for length in lengths:
        row, r = cp.size_estimate(d, length, link, replicates, seed, confidence)
        check, _ = cp.size_estimate(d, length, link, replicates, seed, confidence, CHECK_THRESHOLD, profiles=False)
        row["w_half_at_005"] = check.get("w_half", np.nan)
        row["w_half_at_005_se"] = check.get("w_half_robust_se", np.nan)
        for name, fraction in (("quarter", 0.25), ("half", 0.5)):
            ids = np.sort(d.loc[d["L"] == length, "pile_id"].unique())
            part = d[(d["L"] != length) | d["pile_id"].isin(ids[: int(np.ceil(fraction * ids.size))])]
            sub, _ = cp.size_estimate(part, length, link, replicates, seed, confidence, profiles=False)
            row[f"w_half_{name}"] = sub.get("w_half", np.nan)
            row[f"w_half_{name}_se"] = sub.get("w_half_robust_se", np.nan)
        if row["located"]:
            row.update(cp.predicted_peak(d, length, row))
        rows.append(row)
        reps.append(pd.DataFrame({"L": float(length), "replicate": np.arange(r.size), "w_half": r}))
    return pd.DataFrame(rows), pd.concat(reps, ignore_index=True)


def collapse(
    discharges: Sequence[str],
    link: str,
    replicates: int,
    confidence: float,
    seed: int,
    out_sizes: str,
    out_replicates: str,
    out_joint: str,
    out_summary: str,
) -> None:
    """results/statistics/collapse_sizes.csv (w_half(L)), collapse_joint.csv (every form's w_inf,
    theta and predictions), collapse_joint.json (the forms compared, the link and the sizes used)."""
    d = read_tables(discharges)
    lengths = sorted(d["L"].unique())
    aic = {}
    if link == "aic":
        link, aic = cp.choose_link(d, lengths)
    sizes, reps = size_table(d, link, replicates, confidence, seed)
    joint, summary = scaling.joint_estimate(d, sizes, link, replicates, seed, confidence)
    summary["link_aic"] = aic
    summary["confidence"] = confidence
    write_csv(sizes, out_sizes)
    write_table(reps, out_replicates)
    write_csv(joint, out_joint)
    write_json(summary, out_summary)
