"""The sigma_h peak fits and the extrapolation of their w_c(L): flags, widening, weights, coverage."""

import math

import numpy as np
import pandas as pd
import pytest

from pilesim.analysis import fits, statistics


def synthetic_discharges(seed=0):
    """Two sizes whose <h>/L drops over a band that narrows with L, and whose sigma_h peak moves right."""
    rng = np.random.default_rng(seed)
    rows = []
    for length, centre, band in ((25.0, 2.0, 2.0), (50.0, 3.0, 0.5)):
        for pile in range(60):
            drop = centre + band * (rng.random() - 0.5)  # this pile collapses above w = drop
            for w in np.arange(1.0, 6.01, 0.25):
                h = 0.0 if w > drop else 0.3 * length * (1 + 0.05 * rng.standard_normal())
                rows.append(
                    {
                        "L": length,
                        "w": round(w, 4),
                        "pile_id": pile,
                        "avalanche_size": 0 if h > 0 else 100,
                        "centre_height": h,
                        "centre_height_over_L": h / length,
                    }
                )
    return pd.DataFrame(rows)


PILES = {25.0: 48, 50.0: 32, 75.0: 24, 100.0: 16, 125.0: 8}  # the default study's, unequal per L
REPLICATES = 300


def w_c_inf_coverage(replicates_of, studies: int = 300) -> float:
    """The share of synthetic studies whose reported w_c(inf) interval holds the truth, 5: at each L of
    PILES every pile gives its own w_c(L) = 5 - 60/L + N(0, 1.2), w_c(L) is their mean, its replicates
    are ``replicates_of(per_pile, study, L, rng)``, and w_c(inf) with its interval comes from the
    function the workflow calls (the percentile interval of the replicates' refits)."""
    rng = np.random.default_rng(20261223)
    covered = 0
    for study in range(studies):
        peaks, reps = [], []
        for length, n in PILES.items():
            per_pile = 5.0 - 60.0 / length + rng.normal(0.0, 1.2, n)
            boot = replicates_of(per_pile, study, length, rng)
            peaks.append({"L": length, "ok": True, "w_c": per_pile.mean(), "w_c_se": boot.std(ddof=1)})
            reps.append(pd.DataFrame({"L": length, "replicate": np.arange(REPLICATES), "w_c": boot}))
        result = statistics.critical_width_at_infinity(pd.DataFrame(peaks), pd.concat(reps), 0.95)
        assert result["ok"] and result["w_c_inf_lo"] <= result["w_c_inf"] <= result["w_c_inf_hi"]
        covered += result["w_c_inf_lo"] <= 5.0 <= result["w_c_inf_hi"]
    return covered / studies


def test_the_reported_w_c_inf_interval_covers_the_truth_in_95_percent_of_studies():
    """With w_c(L) replicates that scatter as w_c(L) does between independent banks (what the
    workflow's error scale makes of the pile bootstrap)."""

    def independent(per_pile, study, length, rng):
        return per_pile.mean() + rng.normal(0.0, 1.2 / math.sqrt(per_pile.size), REPLICATES)

    assert abs(w_c_inf_coverage(independent) - 0.95) <= 0.03


def test_the_pile_bootstrap_alone_is_too_narrow_at_a_few_piles():
    """Why the workflow widens w_c(L)'s replicates (fits.W_C_ERROR_SCALE): with the replicates of the
    pile bootstrap as they come (the package's own streams) the interval covers clearly fewer than 95 %,
    since a bootstrap of n piles spreads as (n - 1)/n of the sampling variance and the large sizes,
    which weigh most in the extrapolation, have 16 and 8."""

    def bootstrap(per_pile, study, length, rng):
        return per_pile[statistics.length_picks(per_pile.size, REPLICATES, study, length)].mean(axis=1)

    assert w_c_inf_coverage(bootstrap) < 0.92


# ---------------------------------------------------------------------- peak fits: negative bases, false w_c
def test_a_fitted_peak_never_goes_below_zero():
    w = np.arange(1.0, 7.01, 0.5)
    sigma = np.where(w < 3.5, 0.02, 0.0) + 0.1 * np.exp(-0.5 * ((w - 3.5) / 0.3) ** 2)  # clogged side above the drained
    f = fits.fit_peak(w, sigma, np.full(w.size, 0.005), window=None)
    assert f.base >= 0.0
    assert np.all(f.curve(np.linspace(w.min(), w.max(), 400)) >= 0.0)


def test_a_centre_away_from_the_sampled_maximum_is_flagged():
    w = np.arange(2.5, 7.01, 0.5)
    sigma = np.array([0.05, 0.05, 0.05, 0.05, 0.05, 0.08, 0.0, 0.0, 0.0, 0.0])  # maximum at 5.0
    good = fits.PeakFit("gaussian", 0.05, 4.9, 0.4, 0.0, 1.0, True, 3.5, 6.5)
    assert fits.peak_flag(w, sigma, good, 4.8, 5.0) == ""
    wrong = fits.PeakFit("gaussian", 0.05, 2.99, 0.4, 0.0, 1.0, True, 3.5, 6.5)
    assert "sampled maximum at w = 5" in fits.peak_flag(w, sigma, wrong, 2.98, 5.0)
    assert "wider than the fitted window" in fits.peak_flag(w, sigma, good, 3.0, 6.9)
    assert "no peak" in fits.peak_flag(w, sigma, fits.PeakFit("gaussian", *[np.nan] * 5, False), np.nan, np.nan)


def test_on_a_fine_grid_a_noisy_maximum_may_sit_within_the_centres_interval():
    # the paper's 0.2 grid at L = 50, 32 piles: the sampled maximum at 3.8, the fit at 3.48 [3.33, 3.61]
    w = np.round(np.arange(2.0, 5.01, 0.2), 6)
    sigma = 0.01 + 0.03 * np.exp(-0.5 * ((w - 3.5) / 0.6) ** 2)
    sigma[np.isclose(w, 3.8)] += 0.005
    fit = fits.PeakFit("gaussian", 0.03, 3.48, 0.6, 0.01, 1.0, True, 2.4, 5.0)
    assert fits.peak_flag(w, sigma, fit, 3.33, 3.61) == ""
    assert "sampled maximum at w = 3.8" in fits.peak_flag(w, sigma, fit, 3.45, 3.51)  # a narrow interval does not reach


def test_a_flagged_fit_is_not_a_critical_width():
    rng = np.random.default_rng(5)
    w = np.arange(1.0, 7.01, 0.5)
    sigma = 0.1 * np.exp(-0.5 * ((w - 4.0) / 0.5) ** 2)
    reps = sigma + rng.normal(0, 0.003, (200, w.size))
    c = fits.critical_width(w, sigma, np.full(w.size, 0.003), reps)
    assert c.ok and c.flag == "" and abs(c.fit.centre - 4.0) < 0.05
    flat = np.full(w.size, 0.05) + rng.normal(0, 0.01, w.size)  # no peak: a centre wherever the noise puts it
    reps = flat + rng.normal(0, 0.01, (200, w.size))
    c = fits.critical_width(w, flat, np.full(w.size, 0.01), reps)
    assert not c.ok


def test_widening_the_error_of_w_c_scales_its_interval_and_error_about_the_same_centre():
    rng = np.random.default_rng(7)
    w = np.arange(1.0, 7.01, 0.5)
    sigma = 0.1 * np.exp(-0.5 * ((w - 4.0) / 0.7) ** 2)
    reps = sigma + rng.normal(0, 0.004, (300, w.size))
    err = np.full(w.size, 0.004)
    raw = fits.critical_width(w, sigma, err, reps)
    wide = fits.critical_width(w, sigma, err, reps, error_scale=1.5)
    assert raw.ok and wide.ok and wide.fit.centre == raw.fit.centre and raw.error_scale == 1.0
    # every replicate 1.5x as far from the centre: the interval's ends and the error follow exactly
    centre = raw.fit.centre
    assert wide.lo == pytest.approx(centre + 1.5 * (raw.lo - centre), abs=1e-12)
    assert wide.hi == pytest.approx(centre + 1.5 * (raw.hi - centre), abs=1e-12)
    assert wide.se == pytest.approx(1.5 * raw.se) and wide.bootstrap_se == pytest.approx(raw.se)
    assert np.allclose(wide.centres - centre, 1.5 * (raw.centres - centre), equal_nan=True)
    with pytest.raises(ValueError, match="error_scale"):
        fits.critical_width(w, sigma, err, reps, error_scale=0.5)


def test_an_error_scale_per_length_is_read_at_the_nearest_listed_length():
    scale = {25.0: 1.2, "75": 2.0}  # keys as a configuration spells them: numbers or text
    assert [fits.error_scale_at(scale, x) for x in (10, 25, 49.9, 50, 60, 100, 125)] == [
        1.2,
        1.2,
        1.2,
        2.0,  # as near to 25 as to 75: the larger L's, the wider
        2.0,
        2.0,
        2.0,
    ]
    assert fits.error_scale_at(1.5, 100) == 1.5
    with pytest.raises(ValueError, match="at least one L"):
        fits.error_scale_at({}, 50)


def test_the_delta_method_error_of_a_standard_deviation_is_the_moments_formula_and_the_sampling_spread():
    # by hand: 30 ones and 70 zeros, m2 = 0.21, m4 = 0.21 (1 - 3 p + 3 p^2) = 0.0777 (p = 0.3),
    # Var(s^2) = (m4 - m2^2 97/99) / 100, s = sqrt(0.21 * 100/99), se = sqrt(Var(s^2)) / (2 s) = 0.020162
    x = np.r_[np.ones(30), np.zeros(70)]
    assert statistics.sd_standard_error(x) == pytest.approx(0.020162, abs=2e-6)
    # against the spread of s over independent samples: normal (sigma / sqrt(2 n)) and two-valued
    rng = np.random.default_rng(3)
    for sample in (rng.normal(0.0, 2.0, (4000, 200)), (rng.random((4000, 200)) < 0.3) * 1.0):
        spread = np.std(np.std(sample, axis=1, ddof=1), ddof=1)
        assert np.median(statistics.sd_standard_error(sample, axis=1)) == pytest.approx(spread, rel=0.05)
    # every value the same: no spread, no error; one value: no standard deviation at all
    got = statistics.sd_standard_error(np.array([[1.0, 1.0, 1.0], [1.0, np.nan, np.nan]]), axis=1)
    assert got[0] == 0.0 and np.isnan(got[1])


def test_delta_weights_make_the_fitted_w_c_independent_of_the_bootstrap():
    d = synthetic_discharges()
    d = d[d["L"] == 50.0]
    centre = {}
    for weights in ("bootstrap", "delta"):
        for replicates, seed in ((200, 1), (400, 1), (200, 9)):
            _, _, c = statistics.critical_width_of(d, 50.0, replicates, seed, "gaussian", 1.5, weights=weights)
            assert c.fit.ok
            centre[weights, replicates, seed] = c.fit.centre
    delta = {v for (k, *_), v in centre.items() if k == "delta"}
    bootstrap = {v for (k, *_), v in centre.items() if k == "bootstrap"}
    assert len(delta) == 1  # the same piles: the same w_c, bit for bit, whatever the bootstrap
    assert len(bootstrap) == 3  # the bootstrap's weights move it with the replicates drawn
    assert abs(delta.pop() - 3.0) < 0.15
    with pytest.raises(ValueError, match="peak weights"):
        statistics.critical_width_of(d, 50.0, 50, 1, "gaussian", 1.5, weights="equal")


def test_the_summary_names_each_widening_with_its_lengths():
    from pilesim.pipeline import widening_note

    per_l = pd.DataFrame({"error_scale": [1.4, 1.4, 2.1, 2.1]}, index=pd.Index([25.0, 50.0, 75.0, 100.0], name="L"))
    assert "widened 1.4x at L = 25, 50, 2.1x at L = 75, 100 about each estimate" in widening_note(per_l)
    assert "widened 1.4x about" in widening_note(per_l.assign(error_scale=1.4))
    assert widening_note(per_l.assign(error_scale=1.0)) == ""
