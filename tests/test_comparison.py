"""The paper, claim by claim, on hand-made studies with known answers: each claim's rule, the paper's
numbers as printed, and the tally by claim."""

import math

import numpy as np
import pandas as pd
import pytest
from scipy.stats import chi2

from pilesim.analysis import avalanche_claims, claims
from pilesim.analysis import comparison as cmp
from pilesim.analysis import verdicts as v
from pilesim.analysis.boundaries import logistic
from pilesim.io import paper_values_path, read_yaml

PAPER = read_yaml(paper_values_path())
CLAIMS = {c["name"]: c for c in PAPER["claims"]}


def test_every_claim_names_its_section_and_words_and_only_n_l_is_calibrated():
    assert "Magalh" in PAPER["citation"] and "Phys. Rev. E" in PAPER["citation"]
    assert list(CLAIMS) == [
        "grains_per_pile",
        "grains_spread",
        "exponential_below_w1",
        "w1",
        "w2",
        "coexistence",
        "step",
        "peak_moves_right",
        "critical_width_grows",
        "finite_limit",
        "critical_width_infinity",
        "no_soc",
    ]
    assert all(c["section"] and len(c["words"]) > 20 and c["title"] for c in CLAIMS.values())
    assert [c["name"] for c in CLAIMS.values() if c["role"] == v.CALIBRATED] == ["grains_per_pile"]
    # the paper states F(s)'s single exponential for L = 75 only (Fig. 2)
    assert CLAIMS["exponential_below_w1"]["L"] == 75 and "75d" in CLAIMS["exponential_below_w1"]["words"]
    assert [e["printed"] for e in PAPER["grains_per_pile"]][0] == "(3 ± 1) × 10"


def test_the_papers_errors_carry_the_rounding_of_its_last_printed_digit():
    n25, n125 = PAPER["grains_per_pile"][0], PAPER["grains_per_pile"][4]
    # (3 +- 1) x 10: the mean's error 10 / sqrt(10 000) and the rounding step 10 / sqrt(12)
    assert v.paper_se(n25) == pytest.approx(math.hypot(0.1, 10 / math.sqrt(12)))
    assert v.paper_se(n125) == pytest.approx(math.hypot(100 / math.sqrt(1000), 100 / math.sqrt(12)))
    assert v.paper_se(PAPER["critical_width_infinity"]) == pytest.approx(math.hypot(0.1, 0.1 / math.sqrt(12)))
    # a value read on a grid is its own rounding: uniform over the 0.2 step
    assert v.paper_se(PAPER["regime_boundaries"][0]) == pytest.approx(0.2 / math.sqrt(12))
    with pytest.raises(ValueError, match="error_kind"):
        v.paper_se({"error": 1.0, "error_kind": "guess"})


@pytest.mark.parametrize(
    "z, confidence, verdict",
    [
        (1.95, 0.95, v.AGREES),
        (1.97, 0.95, v.DIFFERS),
        (-1.97, 0.95, v.DIFFERS),
        (2.5, 0.99, v.AGREES),
        (2.6, 0.99, v.DIFFERS),
    ],
)
def test_n_l_turns_at_the_confidences_quantile_of_the_combined_error(z, confidence, verdict):
    """Eight piles 30 + z c -+ 1 at L = 25, c the combined error with the paper's rounding in it."""
    entry = PAPER["grains_per_pile"][0]
    combined = math.hypot(math.sqrt(8 / 7) / math.sqrt(8), v.paper_se(entry))
    mean = 30.0 + z * combined
    banks = pd.DataFrame({"L": [25.0] * 8, "N": [mean - 1, mean + 1] * 4})
    r = pd.DataFrame(cmp.grains_rows(PAPER, banks, confidence)).set_index("L").loc[25.0]
    assert r["z"] == pytest.approx(z, rel=1e-9) and r["verdict"] == verdict and r["role"] == v.CALIBRATED


def test_a_mean_over_fewer_than_five_piles_is_not_judged():
    for n, verdict in ((4, v.NOT_JUDGED), (5, v.AGREES)):
        banks = pd.DataFrame({"L": [25.0] * n, "N": [30.0 + (-1) ** k for k in range(n)]})
        assert pd.DataFrame(cmp.grains_rows(PAPER, banks, 0.95)).iloc[0]["verdict"] == verdict


def test_the_spread_test_is_the_chi2_of_the_sample_variance_over_the_printed_interval():
    # inside the printed interval: p = 1 at the sigma that puts the statistic at chi2's median
    p, sigma = cmp.spread_p(50.0, 24, 45.0, 55.0)
    assert p == pytest.approx(1.0) and 45 <= sigma <= 55
    # the referee's example: sd 21.1 over 24 piles against 50 (p ~ 4e-6); the interval's end 45 is the best
    p, sigma = cmp.spread_p(21.1, 24, 45.0, 55.0)
    assert sigma == 45.0 and p == pytest.approx(2 * chi2.cdf(23 * 21.1**2 / 45.0**2, 23))
    assert p < 1e-4 and chi2.cdf(23 * 21.1**2 / 50.0**2, 23) == pytest.approx(4e-6, rel=0.2)  # one-sided at 50
    banks = pd.DataFrame({"L": [75.0] * 24, "N": 500 + 21.1 * np.resize([-1.0, 1.0], 24) * math.sqrt(23 / 24)})
    r = pd.DataFrame(cmp.spread_rows(PAPER, banks, 0.95)).set_index("L").loc[75.0]
    assert (
        r["pilesim"] == pytest.approx(21.1) and r["verdict"] == v.DIFFERS and r["pilesim_lo"] < 21.1 < r["pilesim_hi"]
    )


def test_a_spread_as_the_paper_prints_it_agrees_in_at_least_95_percent_of_banks():
    """The test's false alarms: banks of 24 normal piles with sd 50 (L = 75's printed spread)."""
    rng = np.random.default_rng(4)
    differs = 0
    for _ in range(400):
        banks = pd.DataFrame({"L": 75.0, "N": rng.normal(500.0, 50.0, 24)})
        differs += pd.DataFrame(cmp.spread_rows(PAPER, banks, 0.95)).set_index("L").loc[75.0, "verdict"] == v.DIFFERS
    assert differs / 400 <= 0.05


def _l75_study(centre=3.45, scale=0.15, piles=400, widths=None, seed=2):
    widths = np.arange(1.0, 7.01, 0.5) if widths is None else widths
    rng = np.random.default_rng(seed)
    rows = []
    for pile in range(piles):
        for w in widths:
            large = rng.random() < logistic(w, centre, scale)
            rows.append(
                {"L": 75.0, "w": round(float(w), 4), "pile_id": pile, "avalanche_size": 100 if large else 2}
                | {"centre_height": 0.0 if large else 20.0}
            )
    return pd.DataFrame(rows)


def test_w1_and_w2_are_bands_over_the_thresholds_and_hold_the_truth():
    d = _l75_study()
    b = avalanche_claims.boundary_bands(d, 75.0, 50.0, replicates=200, seed=0)
    for t in (0.005, 0.05, 0.2):
        half = 0.15 * math.log((1 - t) / t)
        w1, lo1, hi1 = b["at"][t]["w1"]
        w2, lo2, hi2 = b["at"][t]["w2"]
        assert lo1 <= 3.45 - half + 0.05 and hi1 >= 3.45 - half - 0.05  # each truth inside (grid 0.5)
        assert lo2 <= 3.45 + half + 0.05 and hi2 >= 3.45 + half - 0.05
    # the band of w1: from the lower bound at 0.5 % to the upper one at 20 %; that of w2 the other way
    assert b["w1_band"] == (b["at"][0.005]["w1"][1], b["at"][0.2]["w1"][2])
    assert b["w2_band"] == (b["at"][0.2]["w2"][1], b["at"][0.005]["w2"][2])
    rows = {
        e["name"]: avalanche_claims.band_row(CLAIMS[e["name"]], e, d, 50.0, 200, 0.95, 0, b)
        for e in PAPER["regime_boundaries"]
    }
    # the band of w1 (truths 2.66 ... 3.24) reaches 2.9 +- 0.1; that of w2 (3.66 ... 4.24) reaches 4.0 +- 0.1
    assert rows["w1"]["verdict"] == v.AGREES and rows["w2"]["verdict"] == v.AGREES
    far = dict(PAPER["regime_boundaries"][0], value=1.5)
    assert avalanche_claims.band_row(CLAIMS["w1"], far, d, 50.0, 200, 0.95, 0, b)["verdict"] == v.DIFFERS


def test_coexistence_needs_one_width_with_both_states():
    d = _l75_study(piles=60, widths=np.arange(2.5, 4.51, 0.25))
    r = avalanche_claims.coexistence_row(CLAIMS["coexistence"], d, 0.95)
    assert r["verdict"] == v.AGREES and r["pilesim"] >= 2 and "3.5:" in r["note"]
    # a sharp step between two grid widths: every width in [2.9, 4.0] all one state or the other
    sharp = d.assign(centre_height=np.where(d["w"] > 3.4, 0.0, 20.0))
    assert avalanche_claims.coexistence_row(CLAIMS["coexistence"], sharp, 0.95)["verdict"] == v.DIFFERS
    assert avalanche_claims.clopper_pearson(0, 10)[0] == 0.0 and avalanche_claims.clopper_pearson(1, 10)[0] > 0.0


def _clogged_study(exponent, seed=3):
    """Three sizes, clogged avalanches geometric with mean 3 (L/25)^exponent at w <= 2.5, collapses above."""
    rng = np.random.default_rng(seed)
    rows = []
    for length in (25.0, 50.0, 100.0):
        for pile in range(40):
            for w in (1.0, 1.5, 2.0, 2.5, 4.0):
                clog = w <= 2.5
                mean = 3.0 * (length / 25.0) ** exponent
                s = int(rng.geometric(1.0 / mean)) if clog else int(length**2 / 5)
                rows.append({"L": length, "w": w, "pile_id": pile, "avalanche_size": s, "centre_height": 5.0 * clog})
    return pd.DataFrame(rows)


@pytest.mark.parametrize("exponent, verdict", [(0.0, v.AGREES), (1.0, v.DIFFERS)])
def test_no_soc_agrees_with_a_flat_size_scale_and_differs_from_one_that_grows_with_l(exponent, verdict):
    rows = avalanche_claims.no_soc_rows(CLAIMS["no_soc"], _clogged_study(exponent), 300, 0.95, 0)
    head = rows[0]
    assert head["verdict"] == verdict and head["pilesim_lo"] <= exponent <= head["pilesim_hi"]
    assert [r["quantity"] for r in rows[1:]] == [f"κ at w = {w:g}" for w in (1.0, 1.5, 2.0, 2.5)]
    assert all(r["role"] == v.INFORMATION for r in rows[1:])


def test_f_s_is_judged_at_l_75_only_and_the_other_sizes_are_information():
    rng = np.random.default_rng(5)
    rows = []
    for law, length in (("exp", 75.0), ("pow", 50.0)):
        for w in (1.5, 2.0, 2.5, 3.5):
            sizes = rng.geometric(1 / 10.0, 300) if law == "exp" else np.floor(rng.pareto(1.2, 300) + 1)
            rows += [{"L": length, "w": w, "avalanche_size": int(s), "pile_id": k} for k, s in enumerate(sizes)]
    r = pd.DataFrame(avalanche_claims.exponential_rows(CLAIMS["exponential_below_w1"], pd.DataFrame(rows)))
    assert list(r["L"]) == [75.0, 50.0]  # the counted size first
    r = r.set_index("L")
    assert r.at[75.0, "verdict"] == v.AGREES and r.at[75.0, "role"] == v.PREDICTION
    assert r.at[50.0, "verdict"] == v.DIFFERS and r.at[50.0, "role"] == v.INFORMATION
    assert "3.5" not in r.at[75.0, "note"]  # only the widths below the paper's w1 = 2.9


def _joint(theta=(0.3, 0.1, 0.5), slopes=None, w_inf=(4.8, 4.6, 5.0)):
    """A joint fit's quantity table and summary as the collapse stage writes them."""
    rows = []
    for form in ("inverse_L", "power_L"):
        rows.append({"form": form, "quantity": "theta", "estimate": theta[0], "lo": theta[1], "hi": theta[2]})
        rows.append({"form": form, "quantity": "w_inf", "estimate": w_inf[0], "lo": w_inf[1], "hi": w_inf[2]})
    for length, (est, lo, hi) in (slopes or {25.0: (0.05, 0.03, 0.07), 50.0: (0.01, 0.002, 0.02)}).items():
        rows.append({"form": "inverse_L", "quantity": f"dw_c_dL_{length:g}", "estimate": est, "lo": lo, "hi": hi})
    t = pd.DataFrame(rows).assign(robust_se=0.1, profile_lo=np.nan, profile_hi=np.nan)
    forms = {
        "inverse_L": {"aic": 100.0},
        "power_L": {"aic": 101.0},
        "log_L": {"aic": 110.0},
        "power_growth": {"aic": 112.0},
    }
    return t, {"forms": forms, "lengths": [25.0, 50.0], "aic_finite_minus_unbounded": -10.0, "discharges": 900}


@pytest.mark.parametrize(
    "theta, verdict", [((0.3, 0.1, 0.5), v.AGREES), ((0.0, -0.2, 0.2), v.INCONCLUSIVE), ((-0.3, -0.5, -0.1), v.DIFFERS)]
)
def test_the_step_is_theta_above_zero(theta, verdict):
    t, s = _joint(theta=theta)
    r = claims.step_row(CLAIMS["step"], t, s)
    assert r["verdict"] == verdict and r["pilesim"] == theta[0] and "inverse_L" in r["note"]


def test_w_c_grows_at_every_size_run_and_one_size_against_it_differs():
    t, s = _joint()
    rows = claims.grows_rows(CLAIMS["critical_width_grows"], t, s)
    assert [r["L"] for r in rows] == [25.0, 50.0] and {r["verdict"] for r in rows} == {v.AGREES}
    t, s = _joint(slopes={25.0: (0.05, 0.03, 0.07), 50.0: (-0.02, -0.03, -0.01)})
    parts = [r["verdict"] for r in claims.grows_rows(CLAIMS["critical_width_grows"], t, s)]
    assert v.claim_verdict(parts) == v.DIFFERS
    t, s = _joint(slopes={25.0: (0.05, 0.03, 0.07), 50.0: (0.0, -0.03, 0.02)})
    parts = [r["verdict"] for r in claims.grows_rows(CLAIMS["critical_width_grows"], t, s)]
    assert v.claim_verdict(parts) == v.INCONCLUSIVE


@pytest.mark.parametrize("gap, verdict", [(-10.0, v.AGREES), (-1.0, v.INCONCLUSIVE), (3.0, v.DIFFERS)])
def test_a_finite_limit_is_the_aic_rule(gap, verdict):
    _, s = _joint()
    s["aic_finite_minus_unbounded"] = gap
    assert claims.finite_row(CLAIMS["finite_limit"], s)["verdict"] == verdict


def test_w_c_inf_of_form_i_against_five_with_its_rounding_and_the_peaks_as_information():
    t, s = _joint(w_inf=(4.8, 4.6, 5.0))
    critical = {"ok": True, "w_c_inf": 4.7, "w_c_inf_lo": 4.5, "w_c_inf_hi": 4.9, "lengths_used": [25.0, 50.0]}
    joint, peaks = claims.infinity_rows(
        CLAIMS["critical_width_infinity"], PAPER["critical_width_infinity"], t, s, critical, 0.95
    )
    paper = math.hypot(0.1, 0.1 / math.sqrt(12))
    assert joint["z"] == pytest.approx(-0.2 / math.hypot(0.4 / (2 * 1.959964), paper), rel=1e-5)
    assert joint["verdict"] == v.AGREES and joint["role"] == v.PREDICTION
    assert peaks["role"] == v.INFORMATION and peaks["z"] == pytest.approx(
        -0.3 / math.hypot(0.2 / 1.959964, paper), rel=1e-5
    )


def test_the_peak_moves_right_from_the_peaks_replicates():
    rng = np.random.default_rng(1)
    peaks = pd.DataFrame({"L": [25.0, 50.0, 75.0], "ok": [True, True, True], "w_c": [2.0, 3.0, 3.5]})
    reps = pd.concat(
        [
            pd.DataFrame({"L": L, "replicate": np.arange(200), "w_c": m + rng.normal(0, 0.1, 200)})
            for L, m in zip(peaks["L"], peaks["w_c"])
        ]
    )
    r = claims.peak_moves_right_row(CLAIMS["peak_moves_right"], peaks, reps, 0.95)
    assert r["pilesim"] == pytest.approx(np.polyfit([25, 50, 75], [2.0, 3.0, 3.5], 1)[0]) and r["verdict"] == v.AGREES
    flat = reps.assign(w_c=3.0 + rng.normal(0, 0.3, len(reps)))
    r = claims.peak_moves_right_row(CLAIMS["peak_moves_right"], peaks.assign(w_c=3.0), flat, 0.95)
    assert r["verdict"] == v.INCONCLUSIVE


def test_a_claim_is_judged_once_over_its_parts():
    assert v.claim_verdict([v.AGREES, v.AGREES, v.NOT_RUN]) == v.AGREES
    assert v.claim_verdict([v.AGREES, v.DIFFERS]) == v.DIFFERS
    assert v.claim_verdict([v.AGREES, v.NOT_JUDGED]) == v.INCONCLUSIVE
    assert v.claim_verdict([v.NOT_RUN]) == v.NOT_RUN


@pytest.fixture(scope="module")
def study_table():
    """A whole hand-made study at L = 25, 50, 75: the collapse stage's own joint fit on it."""
    from pilesim.analysis import collapse, scaling

    rng = np.random.default_rng(0)
    rows = []
    for length, wc in ((25.0, 2.0), (50.0, 3.2), (75.0, 3.8)):
        for pile in range(30):
            for w in np.arange(1.0, 6.01, 0.5):
                collapsed = rng.random() < logistic(w, wc, 0.3)
                h = 0.0 if collapsed else 0.3 * length
                s = int(length**2 / 5) if collapsed else int(rng.geometric(0.3))
                rows.append({"L": length, "w": round(w, 3), "pile_id": pile, "avalanche_size": s, "centre_height": h})
    d = pd.DataFrame(rows)
    banks = pd.DataFrame(
        {
            "L": np.repeat([25.0, 50.0, 75.0], 30),
            "N": np.r_[rng.normal(30, 10, 30), rng.normal(190, 30, 30), rng.normal(500, 50, 30)],
        }
    )
    sizes = pd.DataFrame([collapse.size_estimate(d, L, "logit", 100, 0, 0.95)[0] for L in (25.0, 50.0, 75.0)])
    joint, summary = scaling.joint_estimate(d, sizes, "logit", 100, 0, 0.95)
    peaks = pd.DataFrame({"L": [25.0, 50.0, 75.0], "ok": True, "w_c": [1.9, 3.1, 3.7]})
    reps = pd.concat(
        [
            pd.DataFrame({"L": L, "replicate": np.arange(100), "w_c": m + rng.normal(0, 0.1, 100)})
            for L, m in zip(peaks["L"], peaks["w_c"])
        ]
    )
    critical = {"ok": True, "w_c_inf": 4.6, "w_c_inf_lo": 4.3, "w_c_inf_hi": 4.9, "lengths_used": [25.0, 50.0, 75.0]}
    boundaries = pd.DataFrame({"L": [25.0, 50.0, 75.0], "split": 50.0})
    study = cmp.StudyResults(banks, d, peaks, reps, critical, boundaries, joint, summary)
    return cmp.paper_comparison(PAPER, study, 100, 0.95, 0)


def test_every_claim_gets_one_verdict_and_the_tally_counts_predictions_only(study_table):
    t = cmp.tally(study_table)
    assert list(t["claim"]) == list(CLAIMS)
    assert (t["role"] == v.CALIBRATED).sum() == 1
    line = cmp.tally_line(study_table)
    assert line.startswith("11 predictions: ") and "3 of 3 sizes" in line
    # no verdict counted from a row marked information
    info = study_table[study_table["role"] == v.INFORMATION]
    assert set(info["claim"]) >= {"exponential_below_w1", "critical_width_infinity", "no_soc"}
    assert set(study_table[study_table["claim"] == "grains_per_pile"]["verdict"]) == {v.AGREES, v.NOT_RUN}


def test_the_markdown_has_every_row_and_the_claims_in_the_papers_words(study_table):
    md = cmp.comparison_markdown(study_table, PAPER, 0.95)
    table_lines = [line for line in md.splitlines() if line.startswith("| ") and not line.startswith("| #")]
    assert len(table_lines) == len(study_table)
    for k, c in enumerate(PAPER["claims"], start=1):
        assert f"{k}. {c['section']}: “{c['words']}”" in md
        assert sum(line.startswith(f"| {k} | {c['title']} ({c['section']}) | **") for line in table_lines) == 1
