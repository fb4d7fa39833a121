"""Params and Floor: validation with clear errors, and the derived time step."""

import math

import numpy as np
import pytest

from pilesim import Floor, Params, Simulation, StabilityError


@pytest.mark.parametrize(
    "field,value",
    [
        ("kn", -1.0),
        ("kn", 0.0),
        ("kt", -5.0),
        ("mu", -0.1),
        ("damping_ratio", -0.5),
        ("gravity", float("nan")),
        ("skin", 0.0),
        ("dt", -1e-3),
        ("dt", float("inf")),
        ("dt_safety", 1.5),
        ("max_overlap", 0.4),
        ("kn", float("inf")),
        ("mu", "0.9"),
    ],
)
def test_bad_value_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        Params(**{field: value})


def test_paper_defaults():
    p = Params()
    assert (p.kn, p.kt, p.mu, p.damping_ratio, p.clip_tensile, p.gravity, p.dt) == (
        1000,
        750,
        0.9,
        1.0,
        False,
        1.0,
        None,
    )


def test_stability_bound_is_the_stiffest_mode():
    # lightest grain d = 0.95: m = (0.95/1.05)^2.  With critical damping the
    # groove mode (omega^2 = 2 kn/m, damping ratio sqrt 2) is the tightest:
    # (2/omega)(sqrt 3 - sqrt 2); undamped, the tangential-rotational mode
    # omega^2 = 6 kt/m beats the normal pair mode omega^2 = 2 kn/m.
    m = (0.95 / 1.05) ** 2
    groove = 2.0 / math.sqrt(2000 / m) * (math.sqrt(3.0) - math.sqrt(2.0))
    assert Params().stability_bound() == pytest.approx(groove, rel=1e-12)
    tangential = 2.0 / math.sqrt(6 * 750 / m)
    assert Params(damping_ratio=0.0).stability_bound() == pytest.approx(tangential, rel=1e-12)
    assert Params(damping_ratio=0.0, kt=0.0).stability_bound() == pytest.approx(2.0 / math.sqrt(2000 / m), rel=1e-12)
    p = Params()
    assert p.time_step() == pytest.approx(p.dt_safety * p.stability_bound(), rel=1e-12)
    assert p.time_step() == pytest.approx(1.03e-3, rel=1e-2)  # the paper scale's step


def test_too_large_dt_is_refused_before_the_first_step():
    bound = Params().stability_bound()
    with pytest.raises(StabilityError, match="stability bound"):
        Simulation([[0.0, 1.0]], [1.0], params=Params(dt=1.01 * bound))
    sim = Simulation([[0.0, 1.0]], [1.0], params=Params(dt=0.99 * bound))
    assert sim.steps_done == 0


@pytest.mark.parametrize(
    "kw",
    [
        {"length": -1.0},
        {"length": float("nan")},
        {"length": 10.0, "hole_width": -1.0},
        {"length": 10.0, "hole_width": float("inf")},
    ],
)
def test_bad_floor(kw):
    with pytest.raises(ValueError, match="Floor"):
        Floor(**kw)


def test_floor_lattice_and_hole():
    f = Floor(75.0, hole_width=5.0, hole_edges="lattice")
    x = f.site_x()
    assert f.n_sites == 751 and x[0] == -37.5 and x[-1] == pytest.approx(37.5)
    present = f.present().astype(bool)
    # the grains whose centres lie within w/2 of x = 0 are removed: 49 of them (|x| < 2.5)
    assert (~present).sum() == 49
    assert present[abs(x) >= 2.5 - 1e-9].all() and not present[abs(x) < 2.5 - 1e-9].any()
    # the exact hole: the sites at +-2.6 move to +-2.55 (edges at +-2.5) and the 51 between go
    exact = Floor(75.0, hole_width=5.0)
    xe, kept = exact.site_x(), exact.present().astype(bool)
    assert (~kept).sum() == 51 and np.flatnonzero(xe != x).tolist() == [349, 401]
    assert xe[349] == -2.55 and xe[401] == 2.55 and kept[[349, 401]].all()
    with pytest.raises(ValueError, match="hole_edges"):
        Floor(75.0, 5.0, hole_edges="round")
    assert Floor(10.0).present().all()
