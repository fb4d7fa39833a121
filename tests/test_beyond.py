"""Beyond the paper: the order parameter and the finite-or-vanishing model comparison on synthetic data."""

import numpy as np
import pandas as pd
import pytest

from pilesim.analysis import clogging as cl
from pilesim.analysis import order


def test_psi6_is_one_on_a_perfect_hexagonal_packing():
    x, y = order.hexagonal_packing(12, 12)
    p = order.psi6(x, y, np.ones(x.size))
    assert np.nanmin(p) == pytest.approx(1.0, abs=1e-12)  # edge grains too: their bonds are still at 60 degrees
    assert np.isfinite(p).all()


def test_psi6_is_markedly_lower_on_a_random_packing():
    rng = np.random.default_rng(0)
    # unit disks placed at random without overlap in a box
    pts = []
    for _ in range(20000):  # random sequential addition: well below its jamming density
        if len(pts) == 220:
            break
        c = rng.uniform(0, 20, 2)
        if all(np.hypot(*(c - q)) >= 1.0 for q in pts):
            pts.append(c)
    pts = np.array(pts)
    p = order.psi6(pts[:, 0], pts[:, 1], np.ones(len(pts)))
    assert np.nanmean(p) < 0.6


def test_psi6_of_a_lone_grain_is_undefined():
    p = order.psi6([0.0, 5.0, 5.9], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0])
    assert np.isnan(p).all()  # one neighbour is not an orientation


def synthetic(form, piles=300, seed=1):
    """Discharges drawn from a known <s>(w) and J(w): each pile clogs with J(w), its size geometric."""
    rng = np.random.default_rng(seed)
    widths = np.arange(1.0, 4.01, 0.25)
    if form == cl.FINITE:
        mean = cl.mean_size_model(cl.FINITE, (2.0, 4.5, 1.5), widths)
        clog = cl.clog_probability_model(cl.FINITE, (4.5, 4.0), widths)
    else:
        mean = cl.mean_size_model(cl.VANISHING, (0.8, 0.35), widths)
        clog = cl.clog_probability_model(cl.VANISHING, (3.5, 3.0), widths)
    rows = []
    for pile in range(piles):
        for w, m, j in zip(widths, mean, clog):
            clogged = rng.random() < j
            s = rng.geometric(1.0 / (1.0 + m)) - 1 if clogged else 500
            rows.append(
                {"L": 50.0, "w": w, "pile_id": pile, "avalanche_size": s, "centre_height": 3.0 if clogged else 0.0}
            )
    return pd.DataFrame(rows)


@pytest.mark.parametrize("form", [cl.FINITE, cl.VANISHING])
def test_the_model_comparison_picks_the_form_the_data_were_drawn_from(form):
    table = cl.compare_forms(synthetic(form), replicates=0)
    for quantity in ("mean_size", "clog_probability"):
        t = table[table["quantity"] == quantity]
        assert set(t["preferred"]) == {form}, (quantity, t[["model", "aic", "finite_weight"]])
        weight = t["finite_weight"].iloc[0]
        assert (weight > 0.95) if form == cl.FINITE else (weight < 0.05)


def test_a_finite_fit_recovers_its_critical_width_with_an_interval():
    table = cl.compare_forms(synthetic(cl.FINITE, piles=150, seed=3), replicates=40)
    row = table[(table["quantity"] == "clog_probability") & (table["model"] == cl.FINITE)].iloc[0]
    assert row["w_c"] == pytest.approx(4.5, abs=0.3)
    assert row["w_c_lo"] <= row["w_c"] <= row["w_c_hi"]


def test_a_finite_fit_whose_critical_width_runs_off_locates_none():
    table = cl.compare_forms(synthetic(cl.FINITE), replicates=0)
    assert table[table["model"] == cl.FINITE]["finite_w_c_located"].all()  # w_c = 4.5 within reach of w <= 4
    assert "runs off" in cl.verdict(cl.FINITE, 0.999, located=False)
    assert cl.verdict(cl.VANISHING, 0.3, located=True) == "vanishing form weakly preferred"
    assert cl.verdict(cl.FINITE, 0.9999, located=True) == "finite form decisively preferred"


def test_each_stage_reports_its_own_time_step_against_the_bound():
    from pilesim.beyond import stage_steps
    from pilesim.params import Params

    bound = Params().stability_bound()
    cfg = {"params": {}, "deposition": {"rain_dt_safety": 0.12, "relax_dt_safety": None}, "discharge": {}}
    steps = stage_steps(cfg)
    assert steps["rain"] == pytest.approx(0.12 * bound)
    assert steps["relaxation"] == pytest.approx(Params().dt_safety * bound)  # a stage naming none: the base step
    assert steps["discharge"] == pytest.approx(0.32 * bound)  # the package default
    # a wider size distribution has a lighter grain, so a smaller bound and step at the same fraction
    wide = stage_steps({**cfg, "params": {"diameter_min": 0.6, "diameter_max": 1.4}})
    assert wide["rain"] < steps["rain"]
    # an explicit dt is every stage's
    assert set(stage_steps({**cfg, "params": {"dt": 1e-3}}).values()) == {1e-3}


def test_findings_flag_an_interval_that_misses_its_own_estimate():
    from pilesim.beyond import findings

    scen = pd.DataFrame(
        [
            {"study": "base", "label": "base (d ± 5 %)", "w_c_inf": 5.0, "w_c_inf_lo": 4.8, "w_c_inf_hi": 5.2}
            | {"shared_lengths": "25 50 75", "w_c_inf_shared": 5.1, "w_c_inf_shared_lo": 4.6, "w_c_inf_shared_hi": 5.4}
            | {f"dt_{s}_over_bound": v for s, v in zip(("rain", "relaxation", "discharge"), (0.12, 0.24, 0.32))}
        ]
    )
    piles = pd.DataFrame({"study": ["base"] * 3, "psi6_mean": [0.7, 0.75, 0.8]})
    common = {"study": "base", "model": cl.FINITE, "finite_weight": 1.0, "verdict": "v", "preferred": cl.FINITE}
    forms = pd.DataFrame(
        [
            common | {"L": 25.0, "quantity": "mean_size", "w_c": 98.0, "w_c_lo": 83.7, "w_c_hi": 126.8},
            common
            | {"L": 50.0, "quantity": "mean_size", "w_c": 122.3, "w_c_lo": 123.2, "w_c_hi": 170.3}
            | {"finite_w_c_located": False},
        ]
    ).fillna({"finite_w_c_located": False})
    arches = pd.DataFrame({"clogged": [0], "with_arch": [0], "arch_span_over_w": [np.nan]})
    text = findings(scen, piles, forms, arches)
    assert "| 0.12, 0.24, 0.32 |" in text
    assert "| 5.00 [4.80, 5.20] | 5.10 [4.60, 5.40] |" in text and "every study located w_c(L): 25, 50, 75." in text
    assert "98.00 [83.70, 126.80] |" in text and "122.30 [123.20, 170.30] † |" in text
    assert "† 1 bootstrap interval(s) miss their own estimate" in text and "1 of them locate no w_c" in text


def peak_study(lengths, w_c, located=None, replicates=40, seed=0):
    """A peak table and its bootstrap replicates: w_c(L) at each L with a standard error of 0.1."""
    rng = np.random.default_rng(seed)
    located = [True] * len(lengths) if located is None else located
    peaks = pd.DataFrame({"L": np.asarray(lengths, float), "w_c": w_c, "w_c_se": 0.1, "ok": located})
    reps = pd.concat(
        [
            pd.DataFrame(
                {"L": float(L), "replicate": np.arange(replicates), "w_c": w + 0.1 * rng.standard_normal(replicates)}
            )
            for L, w in zip(lengths, w_c)
        ],
        ignore_index=True,
    )
    return peaks, reps


def test_studies_are_extrapolated_on_the_sizes_they_share():
    from pilesim.analysis.statistics import critical_width_at_infinity
    from pilesim.beyond import shared_lengths

    lengths = [25, 50, 75, 100, 125]
    # w_c(L) = 5 - 40/L at the three smaller sizes; the two larger ones lie 1 above that line
    w_c = [5 - 40 / L + (1.0 if L > 75 else 0.0) for L in lengths]
    base = peak_study(lengths, w_c)
    scenario = peak_study([25, 50, 75], [5 - 40 / L for L in (25, 50, 75)], located=[True, True, True])
    unlocated = peak_study([25, 50, 75], [2.0, 3.0, 4.0], located=[True, False, True])
    assert shared_lengths({"base": base[0], "s": scenario[0]}) == [25.0, 50.0, 75.0]
    assert shared_lengths({"base": base[0], "s": unlocated[0]}) == [25.0, 75.0]

    every = critical_width_at_infinity(*base)
    shared = critical_width_at_infinity(*base, lengths=[25.0, 50.0, 75.0])
    assert every["lengths_used"] == lengths and shared["lengths_used"] == [25.0, 50.0, 75.0]
    assert shared["w_c_inf"] == pytest.approx(5.0, abs=1e-9)  # exactly on its line
    assert every["w_c_inf"] > 5.5  # the two off-line sizes pull the extrapolation up
    assert shared["w_c_inf_lo"] < 5.0 < shared["w_c_inf_hi"]
    # the same sizes give the same number, whichever study they come from
    assert critical_width_at_infinity(*scenario)["w_c_inf"] == pytest.approx(shared["w_c_inf"], abs=1e-9)
    assert not critical_width_at_infinity(*base, lengths=[25.0])["ok"]  # one size extrapolates nothing
