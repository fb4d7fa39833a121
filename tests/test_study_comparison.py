"""Two studies compared observable by observable (pilesim.verification.study_comparison), on
results/ directories written here: a study against itself, against a second sample of the same
distributions, and against samples with one observable moved."""

import json

import numpy as np
import pandas as pd
import pytest

from pilesim.io import write_table
from pilesim.verification.compare import Z95, deviation
from pilesim.verification.study_comparison import (
    _flagged,
    compare_studies,
    comparison_verdict,
    main,
    pile_permutation,
)

WIDTHS = np.arange(1.0, 7.0, 0.5)
LENGTHS = (25.0, 50.0)
PILES = 400


def _study(path, seed, height_shift=None, size_factor=None, piles=PILES, tied=False, bank_shift=None):
    """A study's results/: per L a bank and its discharges at every w; heights and peaks from them
    as the statistics would give (means with bootstrap-like intervals from the sample's own error).

    ``tied``: every pile's heights follow its N (a bank with more grains clogs higher), so that one
    bank's N moves all the heights of its L together; ``bank_shift`` (L, shift in N's spreads): that
    bank's N is drawn that much higher, its heights following if tied."""
    rng = np.random.default_rng(seed)
    heights, peaks = [], []
    for length in LENGTHS:
        d = path / f"L{length:g}"
        d.mkdir(parents=True)
        excess = rng.normal(0, 1, piles)  # each pile's N in its spreads from the mean
        if bank_shift and bank_shift[0] == length:
            excess = excess + bank_shift[1]
        bank = pd.DataFrame({"L": length, "pile_id": np.arange(piles), "N": 10 * length + 5 * excess})
        write_table(bank, d / "bank.parquet")
        rows = []
        for w in WIDTHS:
            h = rng.normal(0.1 * length / w, 0.02 * length, piles) / length
            if tied:
                h = 0.1 / w * (1 + 0.3 * excess) + rng.normal(0, 0.002, piles)
            if height_shift and height_shift[:2] == (length, w):
                h = h + height_shift[2]
            sizes = rng.geometric(0.05 * 4 / w, piles)
            if size_factor and size_factor[:2] == (length, w):
                sizes = sizes * size_factor[2]
            rows.append(
                pd.DataFrame(
                    {
                        "L": length,
                        "w": w,
                        "pile_id": np.arange(piles),
                        "avalanche_size": sizes,
                        "centre_height_over_L": h,
                    }
                )
            )
            se = h.std(ddof=1) / np.sqrt(piles)
            heights.append(
                {
                    "L": length,
                    "w": w,
                    "mean_h_over_L": h.mean(),
                    "mean_lo": h.mean() - 1.96 * se,
                    "mean_hi": h.mean() + 1.96 * se,
                    "sigma_h_over_L": h.std(ddof=1),
                    "sigma_se": h.std(ddof=1) / np.sqrt(2 * (piles - 1)),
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
    assert main([str(a), str(a), "--table", str(tmp_path / "rows.csv"), "--deals", "20"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["pile_permutation"]["all"]["flags"] == 0 and out["pile_permutation"]["all"]["p"] == 1.0
    assert out["all"]["consistent"] and out["by_observable"]["F(s)"]["identical"] == len(LENGTHS) * WIDTHS.size
    assert len(pd.read_csv(tmp_path / "rows.csv")) == out["all"]["observables"]


def test_a_study_dealt_against_itself_flags_nothing(tmp_path):
    a = _study(tmp_path / "a", seed=1, piles=20)
    out = pile_permutation(a, a, deals=50, seed=0)
    assert set(out) == {f"{length:g}" for length in LENGTHS} | {"all"}
    for length in LENGTHS:
        row = out[f"{length:g}"]
        assert row["observables"] == 1 + 3 * WIDTHS.size and row["piles"] == [20, 20]
        assert row["flags"] == 0 and row["p"] == 1.0
    assert pile_permutation(a, a, deals=50, seed=0) == out  # the same seed deals the same


def test_the_pile_permutation_keeps_its_level_where_one_bank_moves_every_observable_of_its_l(tmp_path):
    # same distributions, heights tied to N: a bank drawn high moves N and every height of its L
    # together, so counting those as independent rejects far more often than 5 % (29 of 200 such
    # pairs of 12 piles; 10 of these 40), while dealing the piles again keeps the correlation in the
    # null (6 of 200; 0 of these 40)
    naive = dealt = 0
    for r in range(40):
        a = _study(tmp_path / f"a{r}", seed=100 + 2 * r, piles=12, tied=True)
        b = _study(tmp_path / f"b{r}", seed=101 + 2 * r, piles=12, tied=True)
        naive += not comparison_verdict(compare_studies(a, b))["consistent"]
        dealt += pile_permutation(a, b, deals=200, seed=0)["all"]["p"] < 0.05
    assert dealt <= 6  # 2 expected of 40 at the 5 % level; 7 or more has a chance under 1 %
    assert naive >= dealt + 3


def test_a_bank_drawn_from_another_distribution_is_found_by_dealing_its_piles(tmp_path):
    a = _study(tmp_path / "a", seed=1, piles=20, tied=True)
    b = _study(tmp_path / "b", seed=2, piles=20, tied=True, bank_shift=(25.0, 1.0))  # N one spread higher
    out = pile_permutation(a, b, deals=200, seed=0)
    assert out["25"]["p"] <= 0.01 and out["25"]["flags"] > out["25"]["null_95"]
    assert out["50"]["p"] > 0.05


def test_the_dealt_counts_flag_a_difference_by_the_rule_of_the_table():
    # the permutation test and the table must call the same pairs different, edge cases included:
    # both drained (exact and equal), exact and unequal, no value on either or on one side, no error
    nan = np.nan
    cases = [
        (1.0, 0.1, 1.1, 0.1),  # z = 0.71
        (1.0, 0.1, 1.5, 0.1),  # z = 3.5
        (1.0, 0.0, 1.0 + 1e-12, 0.0),  # no error judges a difference
        (0.0, 0.0, 0.0, 0.0),  # every pile drained on both sides
        (nan, nan, nan, nan),  # neither has a value
        (nan, nan, 2.0, 0.1),  # only one has
        (1.0, nan, 1.0, 0.1),  # one error unknown, the values equal
        (1.0, nan, 2.0, 0.1),  # one error unknown, the values differ
    ]
    a, ea, b, eb = (np.array(c) for c in zip(*cases))
    table_rule = [not (np.isfinite(z) and abs(z) < Z95) for z in (deviation(*c) for c in cases)]
    assert _flagged(a, ea, b, eb).tolist() == table_rule
    assert table_rule == [False, True, True, False, False, True, False, True]
