"""Stage 5, the paper side by side: claim by claim."""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from ..io import read_json, read_table, read_tables, write_csv, write_text


def paper_comparison(
    paper_values: str,
    banks: Sequence[str],
    discharges: Sequence[str],
    peak_table: str,
    peak_replicates: str,
    critical_json: str,
    boundaries: str,
    joint_table: str,
    joint_json: str,
    replicates: int,
    confidence: float,
    seed: int,
    out_csv: str,
    out_md: str,
) -> None:
    """Every claim of the paper against pilesim's (results/paper_comparison.csv and .md)."""
    from ..analysis import comparison
    from ..io import read_yaml

    study = comparison.StudyResults(
        banks=read_tables(banks),
        discharges=read_tables(discharges),
        peaks=read_table(peak_table),
        peak_replicates=read_table(peak_replicates),
        critical=read_json(critical_json),
        boundaries=pd.read_csv(boundaries),
        joint=pd.read_csv(joint_table),
        joint_summary=read_json(joint_json),
    )
    paper = read_yaml(paper_values)
    table = comparison.paper_comparison(paper, study, replicates, confidence, seed)
    write_csv(table, out_csv)
    write_text(comparison.comparison_markdown(table, paper, confidence), out_md)
