"""F(s)'s tail: the likelihood comparison tells samples drawn from each law apart."""

import math

import numpy as np
import pytest
from scipy.special import zeta

from pilesim.analysis.tails import MIN_AVALANCHES, exponential_loglik, power_loglik, tail_fit


def test_exponential_samples_prefer_the_exponential():
    rng = np.random.default_rng(3)
    s = rng.geometric(1 / 12.0, size=400)  # numpy's geometric is on 1, 2, ...: mean 12
    fit = tail_fit(s)
    assert fit["preferred"] == "exponential" and fit["exponential_weight"] > 0.99


def test_power_law_samples_prefer_the_power_law_and_its_exponent_is_found():
    # inverse-CDF draws of the zeta law with alpha = 2.2, to s = 10^6
    rng = np.random.default_rng(4)
    alpha, s_max = 2.2, 10**6
    k = np.arange(1, s_max + 1, dtype=float)
    cdf = np.cumsum(k**-alpha) / zeta(alpha)
    s = np.searchsorted(cdf, rng.random(2000) * cdf[-1]) + 1
    fit = tail_fit(s)
    assert fit["preferred"] == "power law"
    assert fit["alpha"] == pytest.approx(alpha, abs=0.1)


def test_the_likelihoods_are_the_laws_own():
    s = np.array([1.0, 2.0, 3.0, 6.0])
    q = 1 - 1 / s.mean()
    assert exponential_loglik(s) == pytest.approx(sum(math.log((1 - q) * q ** (x - 1)) for x in s))
    ll, alpha = power_loglik(s)
    assert ll == pytest.approx(sum(-alpha * math.log(x) - math.log(zeta(alpha)) for x in s))


def test_too_few_avalanches_are_not_fitted():
    assert tail_fit(np.ones(MIN_AVALANCHES - 1) * 3)["preferred"] == "too few avalanches"
    assert tail_fit(np.zeros(100))["avalanches"] == 0  # s = 0 is not an avalanche
