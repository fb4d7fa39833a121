"""Two studies compared observable by observable (pilesim.verification.study_comparison), on
results/ directories written here: a study against itself, against a second sample of the same
distributions, and against samples with one observable moved."""

import json

import numpy as np
import pandas as pd
import pytest

from pilesim.io import write_table
from pilesim.verification.study_comparison import compare_studies, comparison_verdict, main

WIDTHS = np.arange(1.0, 7.0, 0.5)
LENGTHS = (25.0, 50.0)
PILES = 400


def _study(path, seed, height_shift=None, size_factor=None):
    """A study's results/: per L a bank and its discharges at every w; heights and peaks from them
    as the statistics would give (means with bootstrap-like intervals from the sample's own error)."""
    rng = np.random.default_rng(seed)
    heights, peaks = [], []
    for length in LENGTHS:
        d = path / f"L{length:g}"
        d.mkdir(parents=True)
        bank = pd.DataFrame({"L": length, "pile_id": np.arange(PILES), "N": rng.normal(10 * length, 5, PILES)})
        write_table(bank, d / "bank.parquet")
        rows = []
        for w in WIDTHS:
            h = rng.normal(0.1 * length / w, 0.02 * length, PILES) / length
            if height_shift and height_shift[:2] == (length, w):
                h = h + height_shift[2]
            sizes = rng.geometric(0.05 * 4 / w, PILES)
            if size_factor and size_factor[:2] == (length, w):
                sizes = sizes * size_factor[2]
            rows.append(pd.DataFrame({"L": length, "w": w, "pile_id": np.arange(PILES), "avalanche_size": sizes}))
            se = h.std(ddof=1) / np.sqrt(PILES)
            heights.append(
                {
                    "L": length,
                    "w": w,
                    "mean_h_over_L": h.mean(),
                    "mean_lo": h.mean() - 1.96 * se,
                    "mean_hi": h.mean() + 1.96 * se,
                    "sigma_h_over_L": h.std(ddof=1),
                    "sigma_se": h.std(ddof=1) / np.sqrt(2 * (PILES - 1)),
                }
            )
        write_table(pd.concat(rows), d / "discharges.parquet")
        peaks.append({"L": length, "w_c": 3.0 + length / 50 + rng.normal(0, 0.05), "w_c_se": 0.05, "ok": True})
    stats = path / "statistics"
    stats.mkdir()
    write_table(pd.DataFrame(heights), stats / "heights.parquet")
    write_table(pd.DataFrame(peaks), stats / "peaks.parquet")
    inf = {"ok": True, "w_c_inf": 5.0 + rng.normal(0, 0.1), "w_c_inf_se": 0.1}
    (stats / "critical_width.json").write_text(json.dumps(inf))
    return path


def test_a_study_is_identical_to_itself(tmp_path):
    a = _study(tmp_path / "a", seed=1)
    table = compare_studies(a, a)
    verdict = comparison_verdict(table)
    # N and w_c per L, w_c(inf), and <h>/L, sigma_h/L and F(s) at every (L, w)
    assert verdict["observables"] == 2 * len(LENGTHS) + 1 + 3 * len(LENGTHS) * WIDTHS.size
    assert verdict["identical"] == verdict["observables"]
    assert verdict["differ"] == 0 and verdict["consistent"]


def test_a_second_sample_of_the_same_distributions_is_consistent(tmp_path):
    table = compare_studies(_study(tmp_path / "a", seed=1), _study(tmp_path / "b", seed=2))
    verdict = comparison_verdict(table)
    assert verdict["identical"] == 0  # every number is a new sample
    assert verdict["consistent"], verdict
    assert verdict["differ_familywise_95"] == 0


@pytest.mark.parametrize(
    "moved, observable",
    [
        ({"height_shift": (50.0, 3.0, 0.01)}, "mean_h_over_L"),  # some 7 errors of the mean
        ({"size_factor": (25.0, 2.0, 3)}, "F(s)"),
    ],
)
def test_a_moved_observable_is_found_where_it_moved(tmp_path, moved, observable):
    a = _study(tmp_path / "a", seed=1)
    table = compare_studies(a, _study(tmp_path / "b", seed=2, **moved))
    verdict = comparison_verdict(table)
    assert not verdict["consistent"] and verdict["differ_familywise_95"] >= 1
    length, w = next(iter(moved.values()))[:2]
    row = table[(table["observable"] == observable) & (table["L"] == length) & (table["w"] == w)].iloc[0]
    assert not row["indistinguishable"]
    # every other observable of its kind still agrees at family-wise 95 %
    rest = table[(table["observable"] == observable) & ~((table["L"] == length) & (table["w"] == w))]
    assert comparison_verdict(rest)["differ_familywise_95"] == 0


def test_the_command_prints_the_verdict_as_json(tmp_path, capsys):
    a = _study(tmp_path / "a", seed=1)
    assert main([str(a), str(a), "--table", str(tmp_path / "rows.csv")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["all"]["consistent"] and out["by_observable"]["F(s)"]["identical"] == len(LENGTHS) * WIDTHS.size
    assert len(pd.read_csv(tmp_path / "rows.csv")) == out["all"]["observables"]
