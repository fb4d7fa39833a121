"""Stage 4, the paper side by side."""

from __future__ import annotations

from collections.abc import Sequence

import pandas as pd

from ..io import (
    read_json,
    read_table,
    read_tables,
    write_csv,
    write_text,
)


def paper_comparison(
    paper_values: str,
    banks: Sequence[str],
    discharges: Sequence[str],
    height_table: str,
    sigma_table: str,
    peak_table: str,
    critical_json: str,
    boundaries: str,
    replicates: int,
    confidence: float,
    seed: int,
    out_csv: str,
    out_md: str,
) -> None:
    """Every number the paper reports against pilesim's (results/paper_comparison.csv and .md)."""
    from ..analysis import comparison
    from ..io import read_yaml

    paper = read_yaml(paper_values)
    table = comparison.paper_comparison(
        paper,
        read_tables(banks),
        read_tables(discharges),
        read_table(height_table),
        read_table(sigma_table),
        read_table(peak_table),
        read_json(critical_json),
        pd.read_csv(boundaries),
        replicates,
        confidence,
        seed,
    )
    write_csv(table, out_csv)
    write_text(comparison.comparison_markdown(table, paper, confidence), out_md)
