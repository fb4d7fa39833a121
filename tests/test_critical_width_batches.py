"""Batch means of a study's own bank: the error of its w_c measured by disjoint batches of its piles."""

import numpy as np
import pandas as pd
import pytest
from scipy.stats import norm, t

from pilesim.analysis import statistics
from pilesim.verification.critical_width_batches import (
    batch_critical_widths,
    batch_piles,
    batch_summary,
    widening,
)


def test_batches_are_disjoint_runs_of_consecutive_piles_covering_the_bank():
    parts = batch_piles([7, 3, 0, 1, 2, 4, 5, 6, 8, 9, 3], 3)  # unsorted, one id twice
    assert [p.tolist() for p in parts] == [[0, 1, 2, 3], [4, 5, 6], [7, 8, 9]]
    # five batches of a five-times bank: each the default's count, batch 0 the default's own piles
    parts = batch_piles(np.arange(240), 5)
    assert [p.size for p in parts] == [48] * 5 and parts[0].tolist() == list(range(48))
    with pytest.raises(ValueError, match="at least 2 batches"):
        batch_piles(np.arange(10), 1)


def batch_rows(length, w_c, se):
    return pd.DataFrame({"L": float(length), "batch": np.arange(len(w_c)), "piles": 8, "w_c": w_c, "se": se})


def test_the_summary_by_hand():
    # five batches 0.1 and 0.2 either side of 3.0: sum of squared deviations 0.1
    batches = pd.concat(
        [
            batch_rows(50, [3.0, 3.1, 2.9, 3.2, 2.8], [0.1] * 5),
            # L = 75: one batch's fit gave no w_c, and the whole bank's fit is no w_c either
            batch_rows(75, [4.0, np.nan, 4.2, 4.1, 3.9], [0.1, np.nan, 0.1, 0.1, 0.1]),
        ],
        ignore_index=True,
    )
    peaks = pd.DataFrame({"L": [50.0, 75.0], "w_c": [3.01, np.nan], "w_c_bootstrap_se": [0.05, np.nan]})
    peaks["ok"] = [True, False]
    s = batch_summary(batches, peaks)
    at50, at75, pooled = s.iloc[0], s.iloc[1], s.iloc[2]
    # against the whole bank's error: each batch holds a fifth of its piles, variance 5 se^2
    assert at50["chi2_whole"] == pytest.approx(0.1 / (5 * 0.05**2)) and at50["dof"] == 4
    assert at50["ratio_whole"] == pytest.approx(np.sqrt(2.0))
    assert at50["batch_means_se"] == pytest.approx(np.std([3.0, 3.1, 2.9, 3.2, 2.8], ddof=1) / np.sqrt(5))
    # against their own errors: the scatter study's chi^2, here 0.1 / 0.01 on 4 degrees of freedom
    assert at50["chi2_own"] == pytest.approx(10.0) and at50["ratio_own"] == pytest.approx(np.sqrt(2.5))
    # the widening carries the t quantile of the scale's own degrees of freedom
    assert at50["error_scale"] == pytest.approx(np.sqrt(2.0) * t.ppf(0.975, 4) / norm.ppf(0.975))
    # L = 75 judges the batches against each other (3 degrees of freedom) but not the whole bank
    assert at75["batches_with_w_c"] == 4 and at75["dof"] == 0 and np.isnan(at75["ratio_whole"])
    assert at75["chi2_own"] == pytest.approx(0.05 / 0.01) and np.isnan(at75["error_scale"])
    # pooled over L: L = 75 adds nothing against the whole bank, its 3 degrees of freedom to the own
    assert np.isnan(pooled["L"]) and pooled["dof"] == 4 and pooled["ratio_whole"] == pytest.approx(np.sqrt(2.0))
    assert pooled["batches"] == 10 and pooled["batches_with_w_c"] == 9
    assert pooled["ratio_own"] == pytest.approx(np.sqrt(15.0 / 7.0))


def test_the_widening_never_narrows_and_needs_a_degree_of_freedom():
    assert widening(0.5, 20) == 1.0
    assert widening(1.5, 20) == pytest.approx(1.5 * 2.0860 / 1.9600, rel=1e-4)
    assert np.isnan(widening(1.5, 0)) and np.isnan(widening(np.nan, 20))


@pytest.mark.parametrize("understated", [1.0, 2.0])
def test_batch_means_measure_how_far_a_bootstrap_understates_the_error(understated):
    """Whole-bank estimates whose true error is ``understated`` times the claimed se: batches of a fifth
    of the piles scatter with sd sqrt(5) times the true error, and the pooled ratio finds the factor."""
    rng = np.random.default_rng(3)
    lengths, se = np.arange(1.0, 401.0), 0.05
    true = understated * se * np.sqrt(5.0)
    batches = pd.concat([batch_rows(x, 3.0 + true * rng.standard_normal(5), [0.1] * 5) for x in lengths])
    peaks = pd.DataFrame({"L": lengths, "w_c": 3.0, "w_c_bootstrap_se": se, "ok": True})
    pooled = batch_summary(batches, peaks).iloc[-1]
    assert pooled["dof"] == 1600
    assert pooled["ratio_whole"] == pytest.approx(understated, rel=0.06)
    assert pooled["p_whole"] > 0.01 if understated == 1.0 else pooled["p_whole"] < 1e-6


def collapsing_piles(length, centre, piles, seed):
    """One L whose piles each collapse above their own width, spread normally about ``centre``: sigma_h
    peaks where half of them have collapsed, at ``centre``."""
    rng = np.random.default_rng(seed)
    rows = []
    for pile in range(piles):
        drop = centre + 0.6 * rng.standard_normal()
        for w in np.arange(1.0, 6.01, 0.25):
            h = 0.0 if w > drop else 0.3 * (1 + 0.05 * rng.standard_normal())
            rows.append({"L": float(length), "w": round(w, 4), "pile_id": pile, "centre_height_over_L": h})
    return pd.DataFrame(rows)


def test_each_batch_is_fitted_as_the_statistics_stage_fits_a_bank():
    d = pd.concat([collapsing_piles(25, 2.5, 60, 1), collapsing_piles(50, 3.5, 60, 2)], ignore_index=True)
    table = batch_critical_widths(d, 3, replicates=60, seed=4)
    assert len(table) == 6 and (table["piles"] == 20).all()
    assert table.groupby("L")["first_pile"].apply(list).tolist() == [[0, 20, 40]] * 2
    # each batch locates the peak it was built with (within 0.5: 20 piles put it within 0.1-0.25)
    assert (table["flag"] == "").all() and (abs(table["w_c"] - table["L"].map({25.0: 2.5, 50.0: 3.5})) < 0.5).all()
    # batch 1 at L = 50 is the statistics stage's fit of piles 20-39 alone, its bootstrap unwidened
    _, _, c = statistics.critical_width_of(
        d[(d["L"] == 50) & d["pile_id"].between(20, 39)], 50.0, 60, 4, "gaussian", 1.5, error_scale=1.0
    )
    row = table[(table["L"] == 50) & (table["batch"] == 1)].iloc[0]
    assert c.ok and row["w_c"] == c.fit.centre and row["se"] == c.se
    # a batch of one pile has no sigma_h: not judged, with its reason
    one = batch_critical_widths(d[d["pile_id"] < 3], 3, replicates=20, seed=4)
    assert (one["flag"] == "fewer than 2 piles").all() and one["w_c"].isna().all()


def test_w_c_inf_under_each_widening_scales_its_interval_as_the_widening_does():
    """The extrapolation is a weighted line in 1/L: one widening at every L moves each replicate's
    intercept that many times as far from the estimate, so its interval about the estimate scales by
    exactly that factor; the configured row is the statistics stage's own w_c(inf)."""
    from pilesim.verification.critical_width_batches import extrapolation_by_widening, rewidened

    rng = np.random.default_rng(8)
    lengths = [25.0, 50.0, 75.0, 100.0]
    truth = {x: 5.0 - 80.0 / x for x in lengths}
    se = {25.0: 0.04, 50.0: 0.04, 75.0: 0.05, 100.0: 0.08}
    written = {25.0: 1.4, 50.0: 1.4, 75.0: 2.1, 100.0: 2.1}  # as the statistics stage wrote them
    peaks = pd.DataFrame(
        {
            "L": lengths,
            "w_c": [truth[x] + 0.02 * rng.standard_normal() for x in lengths],
            "w_c_bootstrap_se": [se[x] for x in lengths],
            "error_scale": [written[x] for x in lengths],
            "ok": True,
        }
    )
    peaks["w_c_se"] = peaks["w_c_bootstrap_se"] * peaks["error_scale"]
    centres = pd.concat(
        [
            pd.DataFrame(
                {"L": x, "replicate": np.arange(400), "w_c": wc + written[x] * se[x] * rng.standard_normal(400)}
            )
            for x, wc in zip(lengths, peaks["w_c"])
        ],
        ignore_index=True,
    )
    # undoing the written widening and applying it again gives back the tables as written
    p, c = rewidened(peaks, centres, written)
    assert np.allclose(c["w_c"], centres["w_c"]) and np.allclose(p["w_c_se"], peaks["w_c_se"])
    summary = pd.DataFrame({"L": [*lengths, np.nan], "error_scale": [1.2, 2.5, 1.1, np.nan, 1.5]})
    table = extrapolation_by_widening(peaks, centres, summary).set_index("widening")
    direct = statistics.critical_width_at_infinity(peaks, centres)
    assert table.loc["configured", "w_c_inf"] == pytest.approx(direct["w_c_inf"])
    assert table.loc["configured", "lo"] == pytest.approx(direct["w_c_inf_lo"])
    # one factor everywhere: the same estimate, the bootstrap's interval about it times the factor
    alone, pooled = table.loc["pile bootstrap alone"], table.loc["batch means, pooled"]
    assert pooled["w_c_inf"] == pytest.approx(alone["w_c_inf"])
    for side in ("lo", "hi"):
        assert pooled[side] - pooled["w_c_inf"] == pytest.approx(1.5 * (alone[side] - alone["w_c_inf"]))
    assert pooled["half_width"] == pytest.approx(1.5 * alone["half_width"])
    # L = 100 has no widening of its own: that row says so instead of borrowing one
    assert np.isnan(table.loc["batch means, each L its own", "w_c_inf"])
    assert "100: nan" in table.loc["batch means, each L its own", "scales"]
