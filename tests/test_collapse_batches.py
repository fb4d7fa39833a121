"""Batch means of a study's own bank for w_half(L): the batches' scatter against the errors their
intervals claim and against the whole bank's, with no widening (docs/reproduction.md)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pilesim.pipeline.collapse import size_table
from pilesim.verification import collapse_batches as cb
from pilesim.verification import collapse_synthetic as synthetic


def test_an_interval_claims_half_its_width_over_z():
    z = stats.norm.ppf(0.975)
    assert cb.claimed_se(1.0, 1.0 + 2 * z * 0.3) == pytest.approx(0.3)


@pytest.mark.parametrize(("se", "verdict"), [(1.0, "within"), (0.5, "too narrow"), (5.0, "too wide")])
def test_the_chi2_of_known_batches_and_its_verdict(se, verdict):
    # five batches at 0 ... 4 with equal errors: the inverse-variance mean is 2, chi^2 = 10 / se^2 on 4
    batches = pd.DataFrame(
        {"L": 50.0, "batch": range(5), "piles": 10, "w_half": np.arange(5.0), "se": se, "why_not": ""}
    )
    z = stats.norm.ppf(0.975)
    whole = pd.DataFrame({"L": [50.0], "w_half": [2.0], "w_half_lo": [2.0 - z * se], "w_half_hi": [2.0 + z * se]})
    row = cb.batch_half_summary(batches, whole).iloc[0]
    assert row["chi2_own"] == pytest.approx(10.0 / se**2)
    # the whole bank's error se stands for batches of a fifth of its piles: their variance 5 se^2
    assert row["chi2_whole"] == pytest.approx(10.0 / (5 * se**2))
    assert row["verdict_own"] == verdict
    assert (row["chi2_own_lo"], row["chi2_own_hi"]) == pytest.approx(stats.chi2.ppf([0.025, 0.975], 4))


def test_a_batch_without_a_transition_is_named_and_costs_its_degree_of_freedom():
    rng = np.random.default_rng(3)
    critical, delta = synthetic.paper_like_truth()
    d = synthetic.draw_study(rng, critical, delta, piles={75.0: 30}, widths=lambda wc: np.array([1.0, 1.5]))
    table = cb.batch_half_widths(d, "logit", batches=3, replicates=49, seed=1)
    assert table["w_half"].isna().all() and (table["why_not"] != "").all()
    whole = pd.DataFrame({"L": [75.0], "w_half": [np.nan], "w_half_lo": [np.nan], "w_half_hi": [np.nan]})
    summary = cb.batch_half_summary(table, whole)
    assert summary.iloc[0]["batches_with_w_half"] == 0 and summary.iloc[0]["dof"] == 0
    assert summary.iloc[0]["verdict_own"] == ""


def test_batches_of_a_correlated_study_scatter_as_their_intervals_claim():
    # synthetic studies of five times the default's piles, each pile its own transition (rho = 0.7):
    # pooled over the studies, the batches' chi^2 per degree of freedom against their own claimed
    # errors and against the whole bank's lies within chi^2's 99.9 % range of its degrees of freedom
    # (0.98 and 1.19 on 118). The profile-likelihood intervals, which read a pile's discharges as
    # independent, give the same batches sqrt(chi^2/dof) = 1.51 on 120, chi^2/dof 2.27: far outside
    critical, delta = synthetic.paper_like_truth()
    piles = {length: 5 * n for length, n in synthetic.DEFAULT_PILES.items()}
    totals = {"own": [0.0, 0], "whole": [0.0, 0]}
    for seed in range(6):
        d = synthetic.draw_study(np.random.default_rng(100 + seed), critical, delta, piles=piles)
        sizes, _ = size_table(d, "logit", 99, 0.95, seed)
        table = cb.batch_half_widths(d, "logit", batches=5, replicates=99, seed=seed)
        summary = cb.batch_half_summary(table, sizes)
        per_length, pooled = summary.iloc[:-1], summary.iloc[-1]
        assert pooled["batches_with_w_half"] >= 23, table["why_not"].unique()
        totals["own"][0] += pooled["chi2_own"]
        totals["own"][1] += int((per_length["batches_with_w_half"] - 1).clip(lower=0).sum())
        totals["whole"][0] += pooled["chi2_whole"]
        totals["whole"][1] += pooled["dof"]
    for name, (chi2, dof) in totals.items():
        assert stats.chi2.ppf(0.0005, dof) <= chi2 <= stats.chi2.ppf(0.9995, dof), (name, chi2 / dof)
