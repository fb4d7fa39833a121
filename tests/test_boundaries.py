"""w1 and w2 from a logistic fit of the share of large avalanches: known curves are found again, and
the estimate does not drift with the number of piles (as an "every discharge is large" rule does)."""

import math

import numpy as np
import pandas as pd
import pytest

from pilesim.analysis.boundaries import THRESHOLD, crossings, fit_logistic, logistic, smooth_boundaries


def test_the_crossings_are_where_the_curve_meets_the_threshold():
    c, a = 3.5, 0.2
    w1, w2 = crossings(c, a)
    assert logistic(w1, c, a) == pytest.approx(THRESHOLD)
    assert 1 - logistic(w2, c, a) == pytest.approx(THRESHOLD)


def test_the_binomial_fit_finds_a_known_curve():
    widths = np.arange(1.0, 7.01, 0.25)
    n = np.full(widths.size, 4000)
    k = np.round(n * logistic(widths, 3.4, 0.25))
    c, a = fit_logistic(widths, k, n)
    assert c == pytest.approx(3.4, abs=0.01) and a == pytest.approx(0.25, abs=0.01)
    assert all(math.isnan(x) for x in fit_logistic(widths, np.zeros_like(n), n))  # no transition


def synthetic(piles, seed=0, centre=3.4, scale=0.25):
    """Discharges at 0.5-spaced widths whose share of large avalanches (s = 100 against 2) is logistic."""
    rng = np.random.default_rng(seed)
    rows = []
    for pile in range(piles):
        for w in np.arange(1.0, 7.01, 0.5):
            large = rng.random() < logistic(w, centre, scale)
            rows.append({"L": 75.0, "w": round(w, 4), "pile_id": pile, "avalanche_size": 100 if large else 2})
    return pd.DataFrame(rows)


def test_the_estimate_does_not_move_right_with_more_piles():
    # the paper's w2 rule "every discharge at and beyond w is large" moves right as piles are added
    # (a small avalanche at some large w gets ever likelier); the fitted crossing does not
    true_w1, true_w2 = crossings(3.4, 0.25)
    out = smooth_boundaries(synthetic(800), 75.0, split=50.0, probes=(2.9, 4.0), replicates=100)
    assert out["w1"] == pytest.approx(true_w1, abs=0.1) and out["w2"] == pytest.approx(true_w2, abs=0.1)
    assert out["w1_lo"] <= out["w1"] <= out["w1_hi"] and out["w2_lo"] <= out["w2"] <= out["w2_hi"]
    for part in ("quarter", "half"):
        assert abs(out[f"w2_{part}"] - out["w2"]) <= 3 * out["w2_se"] * math.sqrt(800 / out[f"{part}_piles"])
    p, lo, hi = out["p_large_at_2.9"]
    assert lo <= logistic(2.9, 3.4, 0.25) <= hi and p == pytest.approx(logistic(2.9, 3.4, 0.25), abs=0.02)
    assert out["w2_spacing"] == 0.5
