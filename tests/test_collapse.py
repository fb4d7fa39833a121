"""The collapse probability's estimators (docs/model.md, "The collapse probability"), tested on data
whose truth is known: binomial fits that recover their parameters, a pile-robust error that sees the
correlation of a pile's discharges, sizes without a transition named, the sigma_h peak's offset as
derived, and the joint fit over L."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from pilesim.analysis import binomial, collapse, scaling
from pilesim.verification import collapse_synthetic as synthetic


@pytest.mark.parametrize("link", binomial.LINKS)
def test_links_are_distribution_functions_with_F0_one_half(link):
    eta = np.linspace(-6, 6, 2001)
    f = binomial.link_cdf(link, eta)
    assert binomial.link_cdf(link, np.array([0.0]))[0] == pytest.approx(0.5, abs=1e-12)
    # non-decreasing everywhere (cloglog reaches 1.0 in double precision by eta = 4), strictly in the middle
    assert np.all(np.diff(f) >= 0) and np.all(np.diff(f[(eta > -4) & (eta < 2.5)]) > 0)
    assert f[0] < 0.01 and f[-1] > 0.99
    numeric = np.gradient(f, eta)
    assert np.allclose(binomial.link_pdf(link, eta), numeric, atol=1e-4)
    for p in (0.05, 0.5, 0.9):
        assert binomial.link_cdf(link, np.array([binomial.link_quantile(link, p)]))[0] == pytest.approx(p, abs=1e-10)


def _independent_counts(link, w, centre, delta, n, seed):
    rng = np.random.default_rng(seed)
    p = binomial.link_cdf(link, (w - centre) / delta)
    return rng.binomial(n, p).astype(float), np.full(w.size, float(n))


@pytest.mark.parametrize("link", binomial.LINKS)
def test_size_fit_recovers_its_centre_and_width_within_its_error(link):
    w = np.arange(2.0, 6.01, 0.25)
    k, n = _independent_counts(link, w, 3.7, 0.4, 4000, seed=7)
    fit = collapse.fit_size(w, k[None], n[None], link)
    cov = np.linalg.inv(fit.information[0])
    assert fit.converged[0]
    assert abs(fit.theta[0, 0] - 3.7) < 4 * np.sqrt(cov[0, 0])
    assert abs(fit.theta[0, 1] - np.log(0.4)) < 4 * np.sqrt(cov[1, 1])
    assert np.sqrt(cov[0, 0]) < 0.01  # 68 000 discharges locate it finely


def _pile_outcomes(rho, piles, w, seed):
    """y (G, W) from the synthetic model: each pile its own transition, correlation rho."""
    rng = np.random.default_rng(seed)
    own = 4.0 + rho * 0.5 * rng.standard_normal(piles)
    latent = own[:, None] + np.sqrt(1 - rho**2) * 0.5 * rng.standard_normal((piles, w.size))
    return (w[None, :] > latent).astype(float)


def _robust_over_model_variance(rho, seed):
    """The pile-robust variance of the centre over the model-based one, 3000 piles at 13 widths."""
    w = np.arange(2.5, 5.51, 0.25)
    y = _pile_outcomes(rho, 3000, w, seed=seed)
    k, n = collapse.weighted_counts(y)
    fit = collapse.fit_size(w, k, n, "probit")
    robust = binomial.cluster_covariance("probit", collapse.size_predictor(w), fit.theta, y)[0]
    model = np.linalg.inv(fit.information[0])
    return robust[0, 0] / model[0, 0]


def test_pile_robust_error_equals_the_model_error_for_independent_discharges():
    assert _robust_over_model_variance(0.0, seed=3) == pytest.approx(1.0, abs=0.15)


def test_pile_robust_error_sees_the_correlation_of_a_piles_discharges():
    # a pile with rho = 0.9 is nearly one draw of its transition: its 13 discharges count as few
    assert _robust_over_model_variance(0.9, seed=4) > 3.0


def _study(length, heights):
    return pd.DataFrame(
        {
            "L": length,
            "pile_id": np.repeat(np.arange(heights.shape[0]), heights.shape[1]),
            "w": np.tile(np.arange(1.0, 1.0 + 0.5 * heights.shape[1], 0.5), heights.shape[0]),
            "centre_height": heights.ravel(),
        }
    )


@pytest.mark.parametrize(("fill", "reason"), [(5.0, "no discharge collapsed"), (0.0, "every discharge collapsed")])
def test_a_size_without_both_states_gets_no_w_half_and_says_why(fill, reason):
    d = _study(25.0, np.full((6, 8), fill))
    row, reps = collapse.size_estimate(d, 25.0, "probit", 50, 1)
    assert not row["located"] and row["why_not"] == reason and "w_half" not in row
    assert np.isnan(reps).all()


def test_a_transition_beyond_the_widths_run_is_named_not_fitted():
    heights = np.full((8, 8), 5.0)
    heights[:3, -1] = 0.0  # three of eight collapse at the widest width only: w_half beyond it
    row, _ = collapse.size_estimate(_study(25.0, heights), 25.0, "probit", 50, 1)
    assert not row["located"] and ("outside the widths" in row["why_not"] or "bound" in row["why_not"])


def test_sigma_h_peaks_where_the_two_state_mixture_says():
    # h = 0 with probability p(w), else H + sigma_H e with H, sigma_H constant: the sample sigma_h
    # over many piles peaks at p* = 1/2 - sigma_H^2 / (2 H^2), as docs/model.md derives
    rng = np.random.default_rng(11)
    length, big_h, sig_h, piles = 50.0, 0.30, 0.12, 20000
    w = np.round(np.arange(2.0, 5.001, 0.05), 3)
    p = stats.norm.cdf((w - 3.5) / 0.5)
    collapsed = rng.random((piles, w.size)) < p[None, :]
    h = np.where(collapsed, 0.0, big_h + sig_h * rng.standard_normal((piles, w.size)))
    d = pd.DataFrame({"L": length, "pile_id": np.repeat(np.arange(piles), w.size), "w": np.tile(w, piles)})
    d["centre_height"] = np.clip(h, 1e-6, None).ravel() * length * (~collapsed).ravel()
    row = {"link": "probit", "w_half": 3.5, "delta": 0.5}
    pred = collapse.predicted_peak(d, length, row)
    p_star = 0.5 - sig_h**2 / (2 * big_h**2)
    assert pred["p_star_constant_H"] == pytest.approx(p_star, abs=0.01)
    assert pred["p_at_peak"] == pytest.approx(p_star, abs=0.02)
    sample = (d.assign(h=d.centre_height / length).groupby("w")["h"].std(ddof=0)).to_numpy()
    smooth = np.convolve(sample, np.ones(9) / 9, mode="same")
    assert w[4:-4][np.argmax(smooth[4:-4])] == pytest.approx(3.5 + 0.5 * stats.norm.ppf(p_star), abs=0.1)


def test_joint_fit_recovers_the_truth_of_a_large_independent_study():
    critical, delta = synthetic.paper_like_truth()
    piles = {25.0: 300, 50.0: 300, 75.0: 300, 100.0: 300, 125.0: 300}
    d = synthetic.draw_study(np.random.default_rng(5), critical, delta, rho=0.0, piles=piles)
    sizes = pd.DataFrame([collapse.size_estimate(d, x, "probit", 50, 1, profiles=False)[0] for x in piles])
    table, summary = scaling.joint_estimate(d, sizes, "probit", 50, 1, forms=("inverse_L",), profiles=False)
    row = table.set_index("quantity").loc["w_inf"]
    assert abs(row["estimate"] - 5.0) < 4 * row["robust_se"] and row["robust_se"] < 0.1
    theta = table.set_index("quantity").loc["theta"]
    assert abs(theta["estimate"] - 0.3) < 4 * theta["robust_se"]
    assert summary["lengths"] == list(piles)
    a = summary["forms"]["inverse_L"]["parameters_fitted"]["A"] * scaling.L0
    assert a == pytest.approx(80.0, rel=0.15)


def test_joint_fit_leaves_out_a_size_without_a_transition_and_names_it():
    critical, delta = synthetic.paper_like_truth()
    d = synthetic.draw_study(np.random.default_rng(6), critical, delta)
    d.loc[d["L"] == 125.0, "centre_height"] = 10.0  # nothing collapses at L = 125
    sizes = pd.DataFrame(
        [collapse.size_estimate(d, x, "probit", 30, 1, profiles=False)[0] for x in (25.0, 50.0, 75.0, 100.0, 125.0)]
    )
    _, summary = scaling.joint_estimate(d, sizes, "probit", 30, 1, forms=("inverse_L",), profiles=False)
    assert summary["lengths"] == [25.0, 50.0, 75.0, 100.0]
    assert summary["left_out"] == {"125.0": "no discharge collapsed"}
