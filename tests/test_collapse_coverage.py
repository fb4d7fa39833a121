"""The collapse estimators on synthetic studies of known truth at the default's sizes, piles and grid
(docs/verification.md, "w_c from every discharge"): intervals that cover, estimates that do not
drift with the number of piles, and a form without a finite limit found when the truth has none."""

from __future__ import annotations

import pytest
from scipy import stats

from pilesim.analysis import scaling
from pilesim.verification import collapse_coverage as coverage


@pytest.fixture(scope="module")
def paper_like():
    # 200 studies, each with its own stream: the sample the coverage goal of docs/verification.md names
    return coverage.summary(coverage.run(200, seed=51, replicates=199, forms=("inverse_L",)))


def test_the_95_percent_intervals_cover_the_truth_within_the_binomial_range(paper_like):
    full = paper_like[paper_like["fraction"] == 1.0].set_index("quantity")
    for quantity in [f"w_half_{x}" for x in (25, 50, 75, 100, 125)] + ["w_inf_inverse_L"]:
        row = full.loc[quantity]
        assert row["with_interval"] == row["studies"] == 200, quantity
        covered = round(row["coverage"] * row["with_interval"])
        # two-sided: too narrow and too wide both fail (p < 0.001 for one of six quantities)
        p = stats.binomtest(covered, int(row["with_interval"]), 0.95).pvalue
        assert p >= 0.001, (quantity, row["coverage"])


def test_the_estimates_do_not_drift_with_the_number_of_piles(paper_like):
    # on a quarter, a half and all of the piles the mean estimate lies within a quarter of one
    # study's standard deviation of the truth (the sigma_h peak's bias, 0.03 to 0.1 at the default's
    # piles, was a third of its error and more)
    rows = paper_like[paper_like["quantity"] != "aic_gap"]
    for row in rows.itertuples():
        assert abs(row.bias) <= 0.25 * row.sd, (row.quantity, row.fraction, row.bias, row.sd)


@pytest.mark.parametrize(
    ("truth", "finite_at_most", "finite_at_least"), [("unbounded", 0.2, 0.0), ("paper_like", 1.0, 0.7)]
)
def test_the_rule_finds_a_finite_limit_only_where_the_truth_has_one(truth, finite_at_most, finite_at_least):
    # sizes up to L = 500 (the cluster's), 16 piles beyond 125: at the default's five sizes alone the
    # forms are too close to tell apart (docs/verification.md)
    piles = {**coverage.synthetic.DEFAULT_PILES, 250.0: 16, 500.0: 16}
    rows = coverage.run(
        20, seed=52, truth=truth, replicates=0, forms=tuple(scaling.FORMS), piles=piles, fractions=(1.0,)
    )
    gap = coverage.summary(rows).set_index("quantity").loc["aic_gap"]
    assert finite_at_least <= gap["finite"] <= finite_at_most
    if truth == "paper_like":
        assert gap["without_limit"] <= 0.1
