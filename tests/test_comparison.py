"""The comparison with the paper on hand-made statistics with known answers, and the peak-fit flags."""

import math

import numpy as np
import pandas as pd
import pytest

from pilesim.analysis import comparison as cmp
from pilesim.analysis import fits, statements, statistics, verdicts
from pilesim.io import paper_values_path, read_yaml

PAPER = read_yaml(paper_values_path())


def test_the_paper_file_holds_every_reported_number_with_its_citation():
    assert "Magalh" in PAPER["citation"] and "Phys. Rev. E" in PAPER["citation"]
    assert [e["L"] for e in PAPER["grains_per_pile"]] == [25, 50, 75, 100, 125]
    assert {e["name"] for e in PAPER["regime_boundaries"]} == {"w1", "w2"}
    assert PAPER["critical_width_infinity"]["value"] == 5.0
    assert {e["name"] for e in PAPER["statements"]} == {
        "mean_height_steepens",
        "peak_moves_right",
        "critical_width_grows",
        "exponential_tails",
    }


def test_paper_errors_are_read_as_stated():
    assert cmp.paper_se({"error": 10.0, "error_kind": "spread", "samples": 100}) == pytest.approx(1.0)
    assert cmp.paper_se({"error": 0.1, "error_kind": "resolution"}) == pytest.approx(0.2 / math.sqrt(12))
    assert cmp.paper_se({"error": 0.1, "error_kind": "standard_error"}) == 0.1
    with pytest.raises(ValueError, match="error_kind"):
        cmp.paper_se({"error": 1.0, "error_kind": "guess"})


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


@pytest.fixture(scope="module")
def table():
    d = synthetic_discharges()
    heights, reps = statistics.height_statistics(d, replicates=200, seed=1)
    sigma = statistics.replicate_table(heights, reps)
    banks = pd.DataFrame({"L": [25.0] * 6 + [50.0] * 6, "N": [29, 31] * 3 + [400, 410] * 3})
    boundaries = pd.DataFrame(
        [
            {"L": 75.0, "piles": 100, "split": 50.0, "grid_step": 0.2, "w1": 2.9, "w1_lo": 2.9, "w1_hi": 2.9}
            | {"w2": np.nan, "w2_lo": np.nan, "w2_hi": np.nan}
        ]
    )
    peaks = pd.DataFrame([{"L": 25.0, "ok": True, "flag": ""}, {"L": 50.0, "ok": False, "flag": "a reason"}])
    critical = {
        "ok": True,
        "lengths_used": [25.0, 50.0],
        "w_c_inf": 5.1,
        "w_c_inf_lo": 4.9,
        "w_c_inf_hi": 5.3,
        "slope": -60.0,
        "slope_se": 5.0,
    }
    return cmp.paper_comparison(PAPER, banks, d, heights, sigma, peaks, critical, boundaries, replicates=200)


def row(table, start, length=None):
    t = table[table["quantity"].str.startswith(start)]
    if length is not None:
        t = t[t["L"] == length]
    assert len(t) == 1
    return t.iloc[0]


def test_grains_per_pile_verdicts(table):
    n25 = row(table, "N", 25.0)
    # mean 30 = the paper's (3 +- 1) x 10; se 0.447 pilesim's, 0.1 the paper's (10 / sqrt(10 000))
    assert n25["pilesim"] == 30.0 and n25["z"] == pytest.approx(0.0) and n25["verdict"] == cmp.AGREES
    n50 = row(table, "N", 50.0)
    se = np.std([400, 410] * 3, ddof=1) / math.sqrt(6)
    assert n50["z"] == pytest.approx((405 - 190) / math.hypot(se, 30 / 100)) and n50["verdict"] == cmp.DIFFERS
    for length in (75.0, 100.0, 125.0):
        assert row(table, "N", length)["verdict"] == cmp.NOT_RUN


def test_regime_boundaries_come_from_the_logistic_fit_with_the_threshold_rows():
    # L = 75 discharges whose share of large avalanches is logistic (c = 3.45, a = 0.15): w1 and w2 at
    # c -+ a ln 19 = 3.01 and 3.89, near the paper's 2.9 and 4.0 within their resolution
    from pilesim.analysis.boundaries import logistic

    rng = np.random.default_rng(2)
    rows = []
    for pile in range(400):
        for w in np.arange(1.0, 7.01, 0.5):
            large = rng.random() < logistic(w, 3.45, 0.15)
            rows.append({"L": 75.0, "w": round(w, 4), "pile_id": pile, "avalanche_size": 100 if large else 2})
    d = pd.DataFrame(rows)
    b = pd.DataFrame([{"L": 75.0, "piles": 400, "split": 50.0, "grid_step": 0.5}])
    r = pd.DataFrame(cmp.boundary_rows(PAPER, b, d, 0.95, 100, 0)).set_index("quantity")
    w1 = r.loc[[q for q in r.index if q.startswith("w1")][0]]
    w2 = r.loc[[q for q in r.index if q.startswith("w2")][0]]
    # within three of their bootstrap errors (a steep curve on a 0.5 grid: three widths carry it)
    assert abs(w1["pilesim"] - (3.45 - 0.15 * math.log(19))) <= 3 * w1["pilesim_se"]
    assert abs(w2["pilesim"] - (3.45 + 0.15 * math.log(19))) <= 3 * w2["pilesim_se"]
    assert w1["pilesim_se"] < 0.1 and w2["pilesim_se"] < 0.1
    assert "local grid spacing 0.5" in w1["note"] and "piles:" in w1["note"]
    p_large = r.loc[[q for q in r.index if q.startswith("P_large")][0]]
    p_small = r.loc[[q for q in r.index if q.startswith("P_small")][0]]
    assert p_large["pilesim"] == pytest.approx(logistic(2.9, 3.45, 0.15), abs=0.02)
    assert p_small["pilesim"] == pytest.approx(1 - logistic(4.0, 3.45, 0.15), abs=0.02)
    assert p_large["pilesim_lo"] <= p_large["pilesim"] <= p_large["pilesim_hi"]


def test_regime_boundaries_and_the_extrapolation(table):
    # the synthetic study has no L = 75: the boundaries are not run there
    assert row(table, "w1")["verdict"] == cmp.NOT_RUN and row(table, "w2")["verdict"] == cmp.NOT_RUN
    wc = row(table, "w_c(inf)")
    assert wc["z"] == pytest.approx(0.1 / math.hypot(0.2 / 1.959964, 0.1), rel=1e-4) and wc["verdict"] == cmp.AGREES
    assert "left out: L = 50 (a reason)" in wc["note"]


def test_the_qualitative_statements_are_measured(table):
    # two sizes cannot carry the extrapolation of the drop width (a + b/L): not run
    assert row(table, "drop width of <h>/L at L -> inf")["verdict"] == cmp.NOT_RUN
    moves = row(table, "d(w at the sigma_h maximum)")
    assert moves["pilesim"] > 0 and moves["verdict"] == cmp.AGREES
    grows = row(table, "d w_c")
    assert grows["pilesim"] == -60.0 and grows["verdict"] == cmp.AGREES


def test_a_trend_against_the_paper_differs_and_a_flat_one_is_inconclusive():
    entry = {"name": "x", "sign": 1, "what": "grows"}
    rng = np.random.default_rng(0)
    assert verdicts.trend_row(entry, "q", -1.0, rng.normal(-1, 0.1, 200), "", 1, 0.95)["verdict"] == cmp.DIFFERS
    assert verdicts.trend_row(entry, "q", 0.0, rng.normal(0, 0.1, 200), "", 1, 0.95)["verdict"] == cmp.INCONCLUSIVE
    assert verdicts.trend_row(entry, "q", 1.0, rng.normal(1, 0.1, 200), "", 1, 0.95)["verdict"] == cmp.AGREES


def test_too_few_piles_are_not_judged_and_five_are():
    for n, verdict in ((1, cmp.NOT_JUDGED), (2, cmp.NOT_JUDGED), (4, cmp.NOT_JUDGED), (5, cmp.AGREES)):
        banks = pd.DataFrame({"L": [25.0] * n, "N": [30.0 + (-1) ** k for k in range(n)]})
        r = row(pd.DataFrame(cmp.grains_rows(PAPER, banks, 0.95)), "N", 25.0)
        assert r["verdict"] == verdict and r["samples"] == n
        if verdict == cmp.NOT_JUDGED:
            assert np.isnan(r["z"])  # shown without a z: there is no error to divide by


@pytest.mark.parametrize(
    "z, confidence, verdict",
    [
        (1.95, 0.95, cmp.AGREES),
        (1.97, 0.95, cmp.DIFFERS),
        (-1.97, 0.95, cmp.DIFFERS),
        (2.5, 0.99, cmp.AGREES),
        (2.6, 0.99, cmp.DIFFERS),
    ],
)
def test_the_verdict_turns_at_the_confidences_quantile(z, confidence, verdict):
    """Eight piles 30 + z c -+ 1 at L = 25, c the combined error: z lands just either side of the
    two-sided quantile (1.960 at 95 %, 2.576 at 99 %)."""
    entry = PAPER["grains_per_pile"][0]
    se_pilesim = math.sqrt(8 / 7) / math.sqrt(8)  # sd of four -1 and four +1 deviations, over sqrt(8)
    combined = math.hypot(se_pilesim, cmp.paper_se(entry))
    mean = float(entry["value"]) + z * combined
    banks = pd.DataFrame({"L": [25.0] * 8, "N": [mean - 1, mean + 1] * 4})
    r = row(pd.DataFrame(cmp.grains_rows(PAPER, banks, confidence)), "N", 25.0)
    assert r["z"] == pytest.approx(z, rel=1e-9) and r["verdict"] == verdict


def test_a_falling_trend_agrees_with_a_paper_that_states_a_fall_and_differs_from_one_that_states_a_rise():
    rng = np.random.default_rng(2)
    falling = rng.normal(-1.0, 0.1, 200)
    fall, rise = {"name": "x", "sign": -1, "what": "falls"}, {"name": "x", "sign": 1, "what": "rises"}
    assert verdicts.trend_row(fall, "q", -1.0, falling, "", 1, 0.95)["verdict"] == cmp.AGREES
    assert verdicts.trend_row(rise, "q", -1.0, falling, "", 1, 0.95)["verdict"] == cmp.DIFFERS
    assert verdicts.trend_row(fall, "q", 1.0, -falling, "", 1, 0.95)["verdict"] == cmp.DIFFERS
    # fewer than 20 replicates: no interval, no verdict
    assert verdicts.trend_row(fall, "q", -1.0, falling[:19], "", 1, 0.95)["verdict"] == cmp.NOT_RUN


def test_a_w_c_inf_away_from_the_papers_differs():
    peaks = pd.DataFrame([{"L": 25.0, "ok": True, "flag": ""}, {"L": 50.0, "ok": True, "flag": ""}])
    critical = {"ok": True, "lengths_used": [25.0, 50.0], "w_c_inf": 4.5, "w_c_inf_lo": 4.3, "w_c_inf_hi": 4.7}
    r = cmp.critical_row(PAPER, critical, peaks, 0.95)
    se = 0.4 / (2 * 1.959964)
    assert r["z"] == pytest.approx(-0.5 / math.hypot(se, 0.1), rel=1e-5) and r["verdict"] == cmp.DIFFERS
    assert cmp.critical_row(PAPER, {"ok": False}, peaks, 0.95)["verdict"] == cmp.NOT_RUN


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


def test_the_markdown_has_a_row_per_quantity(table):
    md = cmp.comparison_markdown(table, PAPER, 0.95)
    assert md.count("\n| ") == len(table) + 1  # header + rows (the separator starts with "|-")
    assert "not run at this configuration" in md and "Reference: Magalh" in md


def test_drop_width_of_a_linear_ramp():
    # from 1 at w = 1 to 0 at w = 3: 90 % at 1.2, 10 % at 2.8
    w = np.linspace(1, 3, 21)
    assert statements.drop_width(w, 1 - (w - 1) / 2) == pytest.approx(1.6)
    assert np.isnan(statements.drop_width(w, np.ones_like(w)))  # no drop


# ---------------------------------------------------------------------- peak fits (issue: negative bases, false w_c)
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


@pytest.mark.parametrize(
    "limit, noise, verdict",
    [(0.0, 0.02, cmp.AGREES), (0.75, 0.02, cmp.DIFFERS), (0.0, 2.0, cmp.INCONCLUSIVE)],
)
def test_a_step_in_the_limit_agrees_a_drop_that_levels_off_differs_and_noise_is_not_shown(limit, noise, verdict):
    # drop width = limit + 40 / L at the paper's five sizes, replicates scattered by ``noise``
    lengths = [25.0, 50.0, 75.0, 100.0, 125.0]
    drops = [limit + 40.0 / L for L in lengths]
    rng = np.random.default_rng(1)
    reps = [list(np.asarray(d) + noise * rng.standard_normal(200)) for d in drops]
    entry = {"name": "mean_height_steepens", "sign": -1, "what": "tends to a step"}
    r = statements.step_row(entry, lengths, drops, reps, 100, 0.95)
    assert r["verdict"] == verdict
    assert r["pilesim"] == pytest.approx(limit, abs=1e-9)


def test_exponential_tails_below_w1_agree_and_a_power_law_differs():
    # the synthetic study's avalanches are all 100 (every collapse the same): no law fits better than
    # the other there; draws from each law decide
    rng = np.random.default_rng(5)
    rows = []
    for law, length in (("exp", 25.0), ("pow", 50.0)):
        for w in (1.5, 2.0, 2.5, 3.5):
            sizes = rng.geometric(1 / 10.0, 300) if law == "exp" else np.floor(rng.pareto(1.2, 300) + 1)
            rows += [{"L": length, "w": w, "avalanche_size": int(s), "pile_id": k} for k, s in enumerate(sizes)]
    r = pd.DataFrame(statements.tail_rows(PAPER, pd.DataFrame(rows))).set_index("L")
    assert r.at[25.0, "verdict"] == cmp.AGREES and r.at[25.0, "pilesim"] == 1.0
    assert r.at[50.0, "verdict"] == cmp.DIFFERS
    assert "3.5" not in r.at[25.0, "note"]  # only the widths below the paper's w1 = 2.9
    assert r.at[25.0, "paper_reads"] == "exponential"
