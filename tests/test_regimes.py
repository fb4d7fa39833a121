"""The regime classification of F(s) on synthetic sizes with known answers."""

import numpy as np
import pandas as pd
import pytest

from pilesim.analysis import regimes as rg


def geometric(rng, mean, n):
    return rng.geometric(1.0 / (1.0 + mean), n) - 1  # support 0, 1, 2, ... with this mean


def test_one_exponential_scale_is_one_scale():
    rng = np.random.default_rng(1)
    for mean in (0.5, 3.0, 20.0):
        model = rg.size_model(geometric(rng, mean, 400))
        assert model.model == "geometric" and model.scales == 1 and model.split == np.inf


def test_two_exponential_scales_are_two_scales_and_the_split_lies_between():
    rng = np.random.default_rng(2)
    s = np.concatenate([geometric(rng, 2.0, 300), 60 + geometric(rng, 150.0, 200)])
    model = rg.size_model(s)
    assert model.model == "mixture"
    assert 2.0 < model.split < 60.0
    assert model.small_mean == pytest.approx(2.0, rel=0.25)
    assert model.small_weight == pytest.approx(0.6, abs=0.05)


def test_one_large_scale_alone():
    rng = np.random.default_rng(3)
    model = rg.size_model(np.round(rng.normal(350.0, 30.0, 300)))
    assert model.model == "normal" and model.split == -np.inf


def synthetic_study(shares, piles=200, seed=4):
    """Discharges at widths 1, 2, ...: at width k a share shares[k] of the piles collapse (s ~ 300)."""
    rng = np.random.default_rng(seed)
    u = rng.random(piles)  # one number per pile: a pile collapses at every width whose share exceeds it
    rows = []
    for k, share in enumerate(shares):
        for pile in range(piles):
            large = u[pile] < share
            s = int(rng.normal(300, 20)) if large else int(geometric(rng, 1.0 + k, 1)[0])
            rows.append(
                {"L": 50.0, "w": 1.0 + k, "pile_id": pile, "avalanche_size": s, "centre_height": 0.0 if large else 5.0}
            )
    return pd.DataFrame(rows)


def test_regimes_and_boundaries_of_a_synthetic_study():
    shares = [0.0, 0.0, 0.3, 0.7, 1.0, 1.0]
    per_width, per_length = rg.regimes(synthetic_study(shares), replicates=200)
    assert per_width["regime"].tolist() == [rg.ONE_EXPONENTIAL] * 2 + [rg.TWO_SCALES] * 2 + [rg.ONE_LARGE] * 2
    b = per_length.iloc[0]
    assert b["model"] == "mixture"
    assert b["w1"] == 2.5 and b["w2"] == 4.5  # midpoints around the changes
    assert b["w1_lo"] <= 2.5 <= b["w1_hi"] and b["w2_lo"] <= 4.5 <= b["w2_hi"]
    # the large avalanches are the collapses here, and the collapse share has an interval
    assert np.allclose(per_width["large_share"], per_width["collapse_probability"])
    assert (per_width["collapse_lo"] <= per_width["collapse_probability"]).all()
    assert per_width.loc[2, "large_share"] == pytest.approx(0.3, abs=0.1)


def test_boundaries_outside_the_widths_run_are_not_invented():
    assert np.isnan(rg.boundary([1.0, 2.0], [rg.ONE_EXPONENTIAL] * 2, (rg.TWO_SCALES, rg.ONE_LARGE)))
    assert rg.boundary([1.0, 2.0], [rg.ONE_LARGE] * 2, (rg.ONE_LARGE,)) == -np.inf
    # a second scale that comes and goes: the boundary is where it stays
    labels = [rg.ONE_EXPONENTIAL, rg.TWO_SCALES, rg.ONE_EXPONENTIAL, rg.TWO_SCALES, rg.ONE_LARGE]
    assert rg.boundary([1, 2, 3, 4, 5], labels, (rg.TWO_SCALES, rg.ONE_LARGE)) == 3.5
