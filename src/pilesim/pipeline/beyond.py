"""Beyond the paper: the analysis of the scenarios."""

from __future__ import annotations


def beyond_analysis(
    studies: dict, replicates: int, confidence: float, seed: int, out: dict, figures: dict, style: dict
) -> None:
    """The studies of ``snakemake beyond`` side by side (results/beyond/, figures/beyond/)."""
    from .. import beyond

    beyond.write_all(studies, replicates, confidence, seed, out, figures, style)
