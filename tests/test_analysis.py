"""Statistics and fits on synthetic data with known answers."""

import numpy as np
import pandas as pd
import pytest

from pilesim.analysis import fits, statistics


def test_complementary_cdf():
    c = statistics.complementary_cdf([0, 0, 1, 3, 3, 3])
    assert c["s"].tolist() == [0, 1, 3]
    assert c["F"].tolist() == pytest.approx([1.0, 4 / 6, 3 / 6])


def test_exponential_tail_is_recovered_from_the_cdf():
    rng = np.random.default_rng(0)
    s = rng.geometric(0.1, 20000)
    c = statistics.complementary_cdf(s)
    tail = c[(c["s"] > 5) & (c["s"] < 40)]
    slope = np.polyfit(tail["s"], np.log(tail["F"]), 1)[0]
    assert slope == pytest.approx(np.log(0.9), rel=0.05)


@pytest.mark.parametrize("model", ["gaussian", "lorentzian"])
def test_peak_fit_recovers_the_centre(model):
    w = np.arange(1.0, 7.01, 0.5)
    truth = fits.PEAKS[model](w, 0.2, 4.6, 0.5, 0.01)
    rng = np.random.default_rng(1)
    noisy = truth + rng.normal(0, 0.003, w.size)
    f = fits.fit_peak(w, noisy, np.full(w.size, 0.003), model)  # default window around the maximum
    assert f.ok and f.centre == pytest.approx(4.6, abs=0.05)
    assert np.max(np.abs(f.curve(w) - truth)) < 0.02  # the fitted curve follows the truth
    # over all 13 points (9 dof) the chi2/dof of a correct model lies in [0.3, 2.1] 95 % of the time
    full = fits.fit_peak(w, noisy, np.full(w.size, 0.003), model, window=None)
    assert full.centre == pytest.approx(4.6, abs=0.05) and 0.2 < full.chi2_per_dof < 2.5


@pytest.mark.parametrize("model", ["gaussian", "lorentzian"])
def test_each_peak_models_jacobian_is_its_derivative(model):
    """The fit takes each model's derivatives in closed form: central differences agree to their own error."""
    w = np.linspace(0.0, 8.0, 41)
    p = np.array([0.3, 3.2, 0.7, 0.05])
    h = 1e-6
    numeric = np.stack(
        [(fits.PEAKS[model](w, *(p + h * e)) - fits.PEAKS[model](w, *(p - h * e))) / (2 * h) for e in np.eye(4)],
        axis=1,
    )
    exact = fits.PEAK_JACOBIANS[model](w, *p)
    assert exact.shape == (w.size, 4)
    assert np.max(np.abs(exact - numeric)) < 1e-8 * max(1.0, np.max(np.abs(numeric)))


def test_the_bootstrap_fits_on_several_processes_give_the_same_centres_bit_for_bit():
    # two curves of different lengths, one with replicates whose fit fails (flat: no peak)
    rng = np.random.default_rng(3)
    tasks = {}
    for key, (centre, n_reps) in {25.0: (2.0, 13), 50.0: (3.2, 7)}.items():
        w = np.arange(1.0, 7.01, 0.5)
        reps = fits.gaussian(w, 0.1, centre, 0.6, 0.01) + rng.normal(0, 0.004, (n_reps, w.size))
        reps[0] = 0.05  # flat: its fit has no peak inside, NaN
        reps[-2:] = reps[1]  # repeated resamples, fitted once
        tasks[key] = (w, reps, np.full(w.size, 0.004))
    one = fits.bootstrap_centres_in_parallel(tasks, workers=1)
    two = fits.bootstrap_centres_in_parallel(tasks, workers=2)
    for key, (w, reps, err) in tasks.items():
        alone = fits.bootstrap_centres(w, reps, err)
        assert np.isnan(alone[0]) and np.all(np.isfinite(alone[1:]))
        assert one[key].tobytes() == two[key].tobytes() == alone.tobytes()


def test_the_bootstrap_fits_each_distinct_replicate_once_and_gives_every_replicate_its_own_fit(monkeypatch):
    # a small bank's resamples repeat: 3 distinct curves (one without a peak) in 12 replicates, in
    # shuffled order, and one that differs from another in a single bit
    rng = np.random.default_rng(5)
    w = np.arange(1.0, 7.01, 0.5)
    curves = fits.gaussian(w, 0.1, 3.0, 0.6, 0.01) + rng.normal(0, 0.004, (3, w.size))
    curves[2] = 0.05
    reps = curves[rng.permutation(np.arange(12) % 3)]
    reps[-1] = reps[0]
    reps[-1, 4] = np.nextafter(reps[-1, 4], 1.0)
    err = np.full(w.size, 0.004)
    one_by_one = np.array([f.centre if (f := fits.fit_peak(w, row, err)).ok else np.nan for row in reps])
    calls = []
    fit_peak = fits.fit_peak
    monkeypatch.setattr(fits, "fit_peak", lambda *a, **k: calls.append(1) or fit_peak(*a, **k))
    centres = fits.bootstrap_centres(w, reps, err)
    assert len(calls) == 4  # three curves, and the one a bit away from its first
    assert centres.tobytes() == one_by_one.tobytes()
    assert np.isnan(centres).sum() == np.sum(np.all(reps == 0.05, axis=1))


def test_monotonic_data_has_no_peak_inside():
    w = np.arange(1.0, 7.01, 0.5)
    assert not fits.fit_peak(w, w * 0.01).ok


def test_weighted_line_and_extrapolation_cover_the_truth():
    rng = np.random.default_rng(2)
    lengths = np.array([25.0, 50.0, 75.0, 100.0, 125.0])
    err = np.full(5, 0.05)
    covered = 0
    for _ in range(200):
        wc = 5.0 - 20.0 / lengths + rng.normal(0, 0.05, 5)
        fit, lo, hi = fits.extrapolate_critical_width(lengths, wc, err)
        covered += lo <= 5.0 <= hi
    # a 95 % interval covers the truth in about 95 % of trials
    assert 0.88 <= covered / 200 <= 0.99


def test_height_statistics_resample_piles_and_bracket_the_estimate():
    rng = np.random.default_rng(3)
    rows = []
    for pile in range(40):
        for w in (1.0, 3.0, 5.0):
            h = 10.0 if w < 4 or rng.random() < 0.5 else 0.0
            rows.append({"L": 20.0, "w": w, "pile_id": pile, "centre_height_over_L": h / 20.0})
    table, reps = statistics.height_statistics(pd.DataFrame(rows), replicates=400, seed=1)
    t = table.set_index("w")
    assert t.loc[1.0, "sigma_h_over_L"] == 0.0 and t.loc[5.0, "sigma_h_over_L"] > 0.2
    assert t.loc[5.0, "mean_lo"] <= t.loc[5.0, "mean_h_over_L"] <= t.loc[5.0, "mean_hi"]
    assert reps[20.0].shape == (400, 3)


def test_refinement_adds_the_fine_widths_around_the_coarse_maximum():
    from pilesim.analysis.refinement import refined_widths

    w = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    top, added = refined_widths(w, [0.1, 0.1, 0.3, 0.6, 0.2, 0.0], 1.0, 6.0, 0.2, 1.0)
    assert top == 4.0
    # 3.0 ... 5.0 on the 0.2 grid, less the coarse 3, 4 and 5
    assert added == [3.2, 3.4, 3.6, 3.8, 4.2, 4.4, 4.6, 4.8]
    # at an end of the grid the window is cut there, not shifted
    assert refined_widths(w, [0.0, 0.0, 0.0, 0.0, 0.1, 0.5], 1.0, 6.0, 0.5, 1.0) == (6.0, [5.5])
    # no peak (every pile drained, or a NaN column): nothing to refine
    assert refined_widths(w, [0.0] * 6, 1.0, 6.0, 0.2, 1.0) == (None, [])
    assert refined_widths(w, [np.nan] * 6, 1.0, 6.0, 0.2, 1.0) == (None, [])


def test_refinement_reads_sigma_h_of_the_coarse_discharges():
    from pilesim.analysis.refinement import coarse_sigma

    d = pd.DataFrame(
        {
            "L": 10.0,
            "pile_id": [0, 1, 2, 0, 1, 2],
            "w": [1.0, 1.0, 1.0, 2.0, 2.0, 2.0],
            "centre_height_over_L": [0.5, 0.7, 0.9, 0.1, 0.1, 0.1],
        }
    )
    w, sigma = coarse_sigma(d, 10.0)
    assert list(w) == [1.0, 2.0]
    assert sigma == pytest.approx([0.2, 0.0])


def test_a_peak_fit_the_data_cannot_carry_is_flagged_not_resolved():
    # on a 0.5 grid: a Gaussian of sd 0.15 (FWHM 0.35) lives between two widths; one twice as high
    # as every measured sigma is a spike through one point; a centre outside its own interval is
    # not located.  A fit of sd 0.4 (FWHM 0.94) with a height inside the errors passes.
    from pilesim.analysis.fits import NOT_RESOLVED, PeakFit, resolution_flag

    w = np.arange(2.0, 6.01, 0.5)
    sigma = 0.05 + 0.1 * np.exp(-0.5 * ((w - 4.0) / 0.4) ** 2)
    err = np.full_like(w, 0.005)

    def fit(width=0.4, amplitude=0.1, centre=4.0):
        return PeakFit("gaussian", amplitude, centre, width, 0.05, 1.0, True, 2.0, 6.0)

    assert resolution_flag(w, sigma, fit(), 3.9, 4.1, err) == ""
    narrow = resolution_flag(w, sigma, fit(width=0.15), 3.9, 4.1, err)
    assert narrow.startswith(NOT_RESOLVED) and "full width" in narrow
    high = resolution_flag(w, sigma, fit(amplitude=0.3), 3.9, 4.1, err)
    assert high.startswith(NOT_RESOLVED) and "height" in high
    assert resolution_flag(w, sigma, fit(amplitude=0.108), 3.9, 4.1, err) == ""  # within two errors
    outside = resolution_flag(w, sigma, fit(centre=4.12), 3.9, 4.1, err)
    assert outside.startswith(NOT_RESOLVED) and "interval" in outside
