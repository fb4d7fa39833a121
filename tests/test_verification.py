"""The verification tables check what they claim (small sizes; the workflow runs them in full)."""

import numpy as np
import pandas as pd
import pytest

from pilesim import DischargeProtocol, Floor, Params
from pilesim import verification as v
from pilesim.discharge import DISCHARGE_EQUILIBRIUM
from pilesim.io import fixture_path, read_pile
from pilesim.verification.compare import holm_rejections, verdict


def test_every_extreme_case_meets_its_expectation():
    table = v.extreme_cases(length=12.0)
    failed = table[~table["pass"]]
    assert failed.empty, failed.to_string()
    assert len(table) == 13


@pytest.mark.parametrize("zeta", [0.5, 1.0])
def test_derived_bound_is_safe_and_tight_for_the_groove(zeta):
    p = Params(damping_ratio=zeta)
    derived = p.stability_bound()
    measured = v.measured_bound(p, "groove")
    # the groove is the mode the bound is derived from: it must hold, and not be loose by much (the
    # scan's first unstable step is 1.005-1.025 of it over the stability study's 8 cases; 1.1 while the
    # measure was a bisection, which landed anywhere in the band of interleaved steps up to 1.08)
    assert derived <= measured <= 1.05 * derived
    assert v.measured_bound(p, "heap") >= derived


def test_work_precision_errors_fall_with_dt():
    t = v.work_precision(fractions=(1 / 10, 1 / 100), skins=(0.3,))
    for obs in ("restitution", "gas_energy"):
        e = t[(t["knob"] == "dt") & (t["observable"] == obs)].sort_values("dt_over_tc")["error"].to_numpy()
        assert e[0] < e[1]  # finer step (smaller dt_over_tc) first: smaller error


LEAVES_OUT_STEPS, LEAVES_OUT_WIDTH = 3000, 5.0
# the fixed run the equilibrium stop is set against: the discharge's time cap, which a run without
# the stop would have to take to be sure of reaching rest (not a multiple of the stopped run)
FIXED_DURATION = DISCHARGE_EQUILIBRIUM.max_time


@pytest.fixture(scope="module")
def leaves_out_table():
    pile = read_pile(fixture_path())
    return v.leaves_out(
        pile, LEAVES_OUT_WIDTH, steps=LEAVES_OUT_STEPS, length_free_fall=10.0, seeds=8, fixed_duration=FIXED_DURATION
    )


def test_skipping_work_changes_no_result(leaves_out_table):
    t = leaves_out_table.set_index("work_skipped")
    assert t["agrees"].all(), t.to_string()
    # the tangential skips are exact: bit-identical trajectories
    assert t.loc["tangential springs when mu = 0", "agrees"] and t.loc["tangential springs when kt = 0", "agrees"]


def test_lattice_floor_equilibrium_stop_and_skipped_fall_save_work(leaves_out_table):
    # the work is counted, not timed: on a shared machine a wall time can come out either way
    # (it once did in CI), while these counts follow from the scenes alone
    t = leaves_out_table.set_index("work_skipped")
    lattice = [k for k in t.index if k.startswith("floor by lattice")][0]
    # the explicit floor carries every floor grain left beside the hole through each step
    floor_grains = int(Floor(read_pile(fixture_path()).length, LEAVES_OUT_WIDTH).present().sum())
    assert t.loc[lattice, "work_doing_it"] - t.loc[lattice, "work_skipping"] == floor_grains * LEAVES_OUT_STEPS
    # a fixed run of a duration chosen here takes exactly its steps; the run stopped at equilibrium
    # must take fewer, and the saving is what the two counts say (the answers agree, above)
    stop = t.loc["stop at equilibrium"]
    params = Params().at_dt_safety(DischargeProtocol().dt_safety)
    lightest = min(params.mass(params.diameter_min), float(np.min(params.mass(read_pile(fixture_path()).grains["d"]))))
    steps_fixed = round(FIXED_DURATION / params.time_step(lightest))
    assert abs(stop["work_doing_it"] - steps_fixed) <= 1
    assert 0 < stop["work_skipping"] < stop["work_doing_it"]
    assert stop["work_saving"] == pytest.approx(1 - stop["work_skipping"] / stop["work_doing_it"])
    assert 0 < t.loc["free fall not simulated", "work_saving"] < 1


def test_critical_width_error_shrinks_with_piles():
    rng = np.random.default_rng(0)
    import pandas as pd

    rows = []
    for length, wc in ((20.0, 3.0), (40.0, 4.0)):
        for pile in range(80):
            for w in np.arange(1.0, 6.01, 0.25):
                p_clog = 1.0 / (1.0 + np.exp((w - wc) / 0.5))
                h = rng.normal(0.2, 0.02) if rng.random() < p_clog else 0.0
                rows.append({"L": length, "w": w, "pile_id": pile, "centre_height_over_L": h})
    d = pd.DataFrame(rows)
    discharge_times = d[["L", "w", "pile_id"]].assign(wall_s=0.1)
    deposit_times = pd.DataFrame([{"L": L, "pile_id": k, "wall_s": 1.0} for L in (20.0, 40.0) for k in range(80)])
    t = v.critical_width_vs_piles(d, deposit_times, discharge_times, fractions=(0.25, 1.0), replicates=100)
    cpu = t.loc[t["quantity"] == "w_c(inf)"].set_index("fraction")["cpu_s"]
    assert cpu[1.0] == pytest.approx(2 * (80 * 1.0 + 80 * 21 * 0.1))  # every pile of both L, all 21 widths
    se = t[t["quantity"] == "w_c(L)"].pivot(index="L", columns="fraction", values="se")
    assert (se[1.0] < se[0.25]).all()


def test_dt_observables_compares_every_observable_with_the_finest_step():
    import warnings

    from pilesim.verification.time_step import dt_observables

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the unstable step leaves piles short of equilibrium first
        t = dt_observables({10.0: 4}, [1.0, 3.0, 5.0], (0.04, 0.16, 0.95), seed=2, replicates=50)
    ref = t[t["dt_safety"] == 0.04]
    assert set(ref["observable"]) == {"N", "mean_h_over_L", "sigma_h_over_L", "F(s)", "w_c"}
    coarse = t[(t["dt_safety"] == 0.16) & (t["observable"] == "F(s)")]
    assert len(coarse) == 3 and coarse["ks_p"].between(0, 1).all()
    # far beyond the bound of the stiffest many-contact modes the pile blows up: recorded, not hidden
    v = verdict(t).set_index("dt_safety")
    assert bool(v.loc[0.95, "unstable"]) and not bool(v.loc[0.04, "unstable"])
    assert "overlaps" in t[t["observable"] == "stable"]["unstable"].iloc[0]


def test_a_discharge_step_study_discharges_one_bank_at_every_step_paired():
    from pilesim.verification.time_step import discharge_dt_observables

    t = discharge_dt_observables({10.0: 4}, [1.0, 3.0, 5.0], (0.04, 0.16), seed=2, replicates=50)
    ref = t[t["dt_safety"] == 0.04]
    assert set(ref["observable"]) == {"mean_h_over_L", "sigma_h_over_L", "F(s)", "w_c"}
    fs = t[t["observable"] == "F(s)"]
    # w = 1 is below every grain: nothing flows at any step, so s is the same everywhere
    assert (fs[fs["w"] == 1.0]["identical_s"] == 1.0).all()
    # (no CPU time is asserted: on a shared machine a wall time can come out either way)
    assert set(verdict(t)["dt_safety"]) == {0.04, 0.16}


def test_a_relaxation_step_study_relaxes_the_same_rain_at_every_step():
    from pilesim.verification.time_step import relaxation_dt_observables

    t = relaxation_dt_observables({10.0: 4}, (0.08, 0.16), seed=2, replicates=50)
    assert set(t["observable"]) == {"N", "mean_h_over_L", "sigma_h_over_L", "F(N)"}
    ref = t[t["dt_safety"] == 0.08]
    assert ref["indistinguishable"].all()
    assert (t["cpu_s_per_pile"] > 0).all()
    assert len(verdict(t, "cpu_s_per_pile")) == 2


def test_the_relaxation_keeps_the_rain_bit_identical():
    # the rain ends in the same state whatever the relaxation's step: only what follows differs
    from pilesim.deposition import DepositionProtocol, deposit

    base = deposit(10.0, 3, protocol=DepositionProtocol(min_layers=3, max_layers=4, relax_dt_safety=None))
    other = deposit(10.0, 3, protocol=DepositionProtocol(min_layers=3, max_layers=4, relax_dt_safety=0.16))
    assert base.meta["rain_steps"] == other.meta["rain_steps"] and base.meta["rain_dt"] == other.meta["rain_dt"]
    assert base.meta["heap_counts"] == other.meta["heap_counts"]
    assert other.meta["dt"] == pytest.approx(2 * base.meta["dt"])
    assert base.meta["equilibrium"] and other.meta["equilibrium"]


def test_the_rain_takes_its_own_step_and_the_relaxation_keeps_its_own():
    from pilesim.deposition import DepositionProtocol, deposit

    short = dict(min_layers=3, max_layers=4)
    base = deposit(10.0, 3, protocol=DepositionProtocol(**short, rain_dt_safety=0.08))
    rain = deposit(10.0, 3, protocol=DepositionProtocol(**short, rain_dt_safety=0.16))
    assert rain.meta["rain_dt"] == pytest.approx(2 * base.meta["rain_dt"])
    assert rain.meta["dt"] == base.meta["dt"]  # the relaxation's 0.24, whatever the rain's step
    assert rain.meta["rain_steps"] < base.meta["rain_steps"]
    assert rain.meta["equilibrium"] and base.meta["equilibrium"]


def test_a_rain_step_study_compares_independent_rains():
    from pilesim.verification.time_step import rain_dt_observables

    t = rain_dt_observables({10.0: 4}, (0.08, 0.16), seed=2, replicates=50)
    assert set(t["observable"]) == {"N", "mean_h_over_L", "sigma_h_over_L", "F(N)"}
    assert t[t["dt_safety"] == 0.08]["indistinguishable"].all()
    assert len(verdict(t, "cpu_s_per_pile")) == 2


def test_a_relaxation_step_study_discharges_its_banks_at_every_width():
    # N and h of a bank can agree while its packing clogs differently, so the discharges are compared too
    from pilesim.verification.time_step import relaxation_dt_observables

    widths = [1.0, 2.0, 3.0]
    t = relaxation_dt_observables({10.0: 4}, (0.08, 0.16), seed=2, replicates=50, widths=widths)
    bank = {"N", "F(N)", "bank_mean_h_over_L", "bank_sigma_h_over_L"}
    assert bank | {"mean_h_over_L", "sigma_h_over_L", "F(s)", "w_c"} == set(t["observable"])
    assert set(t[t["observable"] == "F(s)"]["w"]) == set(widths)
    ref = t[t["dt_safety"] == 0.08]
    assert (t["cpu_s_per_discharge"] > 0).all() and (t["cpu_s_per_pile"] > 0).all()
    v = verdict(t, "cpu_s_per_pile").set_index("dt_safety")
    assert v.loc[0.08, "consistent"] and v.loc[0.16, "observables"] == len(ref)


def test_a_rain_stop_study_pairs_each_window_with_the_longest():
    from pilesim.deposition import DepositionProtocol
    from pilesim.verification.rain_stop import rain_stop_observables, rain_stop_summary

    widths = [1.0, 2.0, 3.0]
    t = rain_stop_observables({10.0: 4}, widths, (5, 10), seed=2, replicates=50)
    assert list(dict.fromkeys(t["stationary_window"])) == [10, 5]  # the longest is the reference
    ref = t[t["stationary_window"] == 10]
    bank = {"N", "F(N)", "bank_mean_h_over_L", "bank_sigma_h_over_L"}
    assert bank | {"mean_h_over_L", "sigma_h_over_L", "F(s)", "w_c"} == set(t["observable"])
    assert set(t[t["observable"] == "F(s)"]["w"]) == set(widths)
    assert (t["cpu_s_per_pile"] > 0).all() and (t["layers"] >= DepositionProtocol().min_layers).all()
    summary = rain_stop_summary(t)
    assert list(summary["L"]) == [10.0, "all", 10.0, "all"]
    assert summary["differ"].iloc[0] == 0 and summary["observables"].iloc[0] == len(ref)
    # the reference window against itself: every p is 1, so nothing family-wise, and consistent
    assert summary["differ_familywise_95"].iloc[0] == 0 and summary["consistent"].iloc[0]
    assert (summary["differ_by_chance_95"] >= 0).all()


def test_a_window_that_changes_no_pile_changes_no_observable():
    # a tolerance every heap count meets: both windows stop the rain at the minimum, the same
    # piles, so every paired difference is exactly zero and nothing may be flagged
    from pilesim.deposition import DepositionProtocol
    from pilesim.verification.rain_stop import rain_stop_observables, rain_stop_summary

    at_once = DepositionProtocol(min_layers=25, stationary_tolerance=10.0)
    t = rain_stop_observables({10.0: 4}, [1.0, 3.0], (10, 5), seed=2, replicates=50, deposition=at_once)
    assert (t["layers"] == 25).all()
    short = t[t["stationary_window"] == 5]
    assert short["indistinguishable"].all()
    assert (short["value"].fillna(-1.0) == short["reference"].fillna(-1.0)).all()
    assert (short.dropna(subset=["identical_s"])["identical_s"] == 1.0).all()
    summary = rain_stop_summary(t)
    assert summary["consistent"].all() and (summary["differ_familywise_95"] == 0).all()


def test_a_refined_grid_finds_the_fine_grids_peak_with_fewer_discharges():
    from pilesim.verification.refinement import refinement_markdown, refinement_study

    grids = {
        "uniform_0.5": {"min": 1.0, "max": 4.0, "step": 0.5},
        "refined": {"min": 1.0, "max": 4.0, "step": 1.0, "refine": {"step": 0.5, "half_width": 1.0}},
    }
    # L = 25: its sigma_h has a peak inside 1 ... 4 (w_c near 2). At L = 15 sigma_h can be a plain
    # step, the bank's own spread on the clogged side, with no peak for either grid to find
    t = refinement_study({25.0: 8}, grids, seed=3, replicates=50).set_index("grid")
    fine, refined = t.loc["uniform_0.5"], t.loc["refined"]
    assert np.isfinite(fine["w_c"]), fine["flag"]
    assert refined["widths"] < fine["widths"]
    # the refined widths are a subset of the fine grid: the same discharges, the same peak
    assert fine["w_c_lo"] <= refined["w_c"] <= fine["w_c_hi"]
    assert "| 25 | refined |" in refinement_markdown(t.reset_index())


def test_bank_shifts_set_each_grid_against_the_reference_on_the_same_bank():
    from pilesim.verification.refinement import bank_shifts, bank_shifts_markdown

    # three banks whose w_c scatters by 0.3 between banks; grid "moved" sits 0.1 above the
    # reference on every bank, grid "noisy" +-0.05 about it: a shift, and a scatter with no shift
    ref = [3.0, 3.3, 3.6]
    rows = []
    for seed, w in zip((1, 2, 3), ref):
        for grid, wc, cpu in (("uniform_0.2", w, 2.0), ("moved", w + 0.1, 1.0), ("noisy", w + 0.05 * (seed - 2), 1.0)):
            rows.append(
                {"L": 50.0, "piles": 8, "grid": grid, "seed": seed, "widths": 9, "cpu_s_per_pile": cpu, "w_c": wc}
                | {"interval": 0.2, "chi2_per_dof": 1.0}
            )
    t = bank_shifts(pd.DataFrame(rows)).set_index("grid")
    assert t.loc["uniform_0.2", "shift_mean"] == 0.0 and t.loc["uniform_0.2", "cpu_over_reference"] == 1.0
    assert t.loc["moved", "shift_mean"] == pytest.approx(0.1) and t.loc["moved", "shift_sd"] == pytest.approx(
        0.0, abs=1e-12
    )
    assert t.loc["noisy", "shift_mean"] == pytest.approx(0.0, abs=1e-12)
    assert t.loc["noisy", "shift_se"] == pytest.approx(0.05 / np.sqrt(3))
    # the banks' own scatter is w_c's, not the shift's
    assert t.loc["moved", "w_c_sd_over_banks"] == pytest.approx(0.3)
    assert t.loc["moved", "cpu_over_reference"] == 0.5 and (t["banks"] == 3).all()
    assert "| 50 (8), 3 | moved | 9 | 0.50 | +0.100 ± 0.000" in bank_shifts_markdown(t.reset_index(), "uniform_0.2")


def test_the_defaults_are_compared_with_every_stage_at_the_finest_step():
    from pilesim.verification.time_step import defaults_dt_observables

    t = defaults_dt_observables({10.0: 4}, [1.0, 2.0, 3.0], seed=2, replicates=50)
    ref, dflt = t[t["setting"] == "reference"], t[t["setting"] == "defaults"]
    assert ref["indistinguishable"].all() and set(ref["rain_dt_safety"]) == {0.04}
    # each stage at its own default step: the rain 0.12, the relaxation 0.24, the discharges 0.32
    assert set(dflt["rain_dt_safety"]) == {0.12} and set(dflt["relax_dt_safety"]) == {0.24}
    assert set(dflt["discharge_dt_safety"]) == {0.32}
    assert set(dflt["observable"]) == set(ref["observable"])
    v = verdict(t, by="setting")
    assert list(v["setting"]) == ["reference", "defaults"]


def test_holm_rejects_in_step_down_order():
    # m = 4: 0.001 <= 0.05/4 and 0.01 <= 0.05/3 are rejected; 0.03 > 0.05/2 stops the procedure
    assert holm_rejections(np.array([0.5, 0.03, 0.001, 0.01])) == 2
    assert holm_rejections(np.array([0.2, 0.3])) == 0
    assert holm_rejections(np.array([1e-6, 1e-6])) == 2
    assert holm_rejections(np.array([])) == 0


def _step_rows(zs, dt_safety=0.32):
    return pd.DataFrame(
        {
            "dt_safety": dt_safety,
            "dt": 1e-3,
            "L": 25.0,
            "cpu_s_per_discharge": 0.1,
            "unstable": "",
            "observable": "mean_h_over_L",
            "w": np.arange(len(zs), dtype=float),
            "z": zs,
            "ks_p": np.nan,
            "indistinguishable": np.abs(zs) < 1.959964,
        }
    )


def test_a_step_is_consistent_with_its_reference_only_within_chance_and_family_wise():
    calm = np.zeros(40)
    two_flags = calm.copy()
    two_flags[[3, 17]] = 2.2  # what an exact copy of the reference shows by chance
    one_far = calm.copy()
    one_far[5] = 4.0  # p = 6e-5 < 0.05/40: a real difference
    many = calm.copy()
    many[:8] = 2.2  # eight of 40 flagged: more than chance's 95 % bound of four
    rows = [_step_rows(z, s) for z, s in ((two_flags, 0.08), (one_far, 0.16), (many, 0.24))]
    v_ = verdict(pd.concat(rows, ignore_index=True)).set_index("dt_safety")
    assert v_.loc[0.08, "differ"] == 2 and v_.loc[0.08, "differ_by_chance_95"] == 4
    assert v_.loc[0.08, "differ_familywise_95"] == 0 and v_.loc[0.08, "consistent"]
    assert v_.loc[0.16, "differ_familywise_95"] == 1 and not v_.loc[0.16, "consistent"]
    assert v_.loc[0.24, "differ"] == 8 and v_.loc[0.24, "differ_familywise_95"] == 0
    assert not v_.loc[0.24, "consistent"]


def test_the_scatter_of_independent_banks_is_set_against_their_bootstrap_errors():
    from pilesim.verification.critical_width_scatter import bank_discharges, critical_width_of_bank, scatter_summary

    # by hand: two banks 0.2 apart, each with se 0.1: sd = 0.1414, chi^2/dof = (1 + 1) / 1 = 2
    banks = pd.DataFrame(
        {"L": [50.0, 50.0, 50.0], "w_c": [3.0, 3.2, np.nan], "se": [0.1, 0.1, np.nan], "seed": [1, 2, 3]}
    )
    s = scatter_summary(banks).iloc[0]
    assert s["banks"] == 3 and s["banks_with_w_c"] == 2
    assert s["mean_w_c"] == pytest.approx(3.1) and s["sd_w_c"] == pytest.approx(0.2 / np.sqrt(2))
    assert s["chi2_per_dof"] == pytest.approx(2.0) and s["sd_over_median_se"] == pytest.approx(np.sqrt(2))
    # the same errors widened by sqrt(2) account for that scatter exactly: chi^2/dof = 1
    widened = scatter_summary(banks, error_scale=np.sqrt(2)).iloc[0]
    assert widened["chi2_per_dof_widened"] == pytest.approx(1.0) and widened["p_widened"] == pytest.approx(
        0.3173, abs=1e-4
    )
    assert widened["chi2_per_dof"] == pytest.approx(2.0)  # the bootstrap's own errors, unchanged
    # one scale per L: L = 50 takes the nearest listed L's (75 here, 2.0), so chi^2/dof = 2 / 4
    per_l = scatter_summary(banks, error_scale={25: 1.0, 75: 2.0}).iloc[0]
    assert per_l["error_scale"] == 2.0 and per_l["chi2_per_dof_widened"] == pytest.approx(0.5)
    # banks that agree exactly have no scatter, whatever their errors
    same = scatter_summary(banks.assign(w_c=[3.0, 3.0, 3.0], se=[0.1, 0.2, 0.3])).iloc[0]
    assert same["chi2_per_dof"] == 0.0 and same["p"] == pytest.approx(1.0)
    # one bank of the study: its w_c (L = 25 has a sigma_h peak inside the grid) and its interval
    # refined as the workflow refines a study's bank: the 0.25 widths within 0.5 of its own coarse
    # sigma_h maximum, after the coarse grid (whose rows are those of the bank without refinement)
    coarse = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0]
    grid = {"min": 1.0, "max": 4.0, "step": 0.5, "refine": {"step": 0.25, "half_width": 0.5}}
    d = bank_discharges(25.0, 8, 6, coarse, refinement=grid)
    assert set(d["seed"]) == {6}
    on_grid = d[d["w"].isin(coarse)]
    assert len(on_grid) == 8 * 7
    top = on_grid.groupby("w")["centre_height"].std().idxmax()
    added = sorted(set(d["w"]) - set(coarse))
    assert added == [w for w in (top - 0.25, top + 0.25) if 1.0 <= w <= 4.0] and len(d) == 8 * (7 + len(added))
    row = critical_width_of_bank(d, replicates=50)
    assert row["L"] == 25.0 and row["seed"] == 6 and row["piles"] == 8
    # this bank's fit (8 piles) is a peak narrower than the 0.25 grid (FWHM 0.149): flagged "peak not
    # resolved", and a flagged bank gives the scatter study no w_c (nor an interval). (Up to 0.5.0 the
    # seed-3 bank with 0.3.0's lattice hole played this part; on the corrected rain of 0.6.0 its peak is
    # resolved, and of seeds 1-15 with either hole only seed 6 with the exact hole is not.)
    from pilesim.analysis.fits import NOT_RESOLVED

    assert row["flag"].startswith(NOT_RESOLVED) and "full width at half maximum" in row["flag"]
    assert all(np.isnan(row[k]) for k in ("w_c", "lo", "hi", "se"))
    # another bank (seed 5), whose fit is resolved: its w_c inside its own interval
    resolved = critical_width_of_bank(bank_discharges(25.0, 8, 5, coarse, refinement=grid), replicates=50)
    assert resolved["flag"] == "" and resolved["lo"] <= resolved["w_c"] <= resolved["hi"] and resolved["se"] > 0


def test_a_complete_triangular_stack_on_a_base_of_l_grains_holds_l_l_plus_1_over_2():
    # counted row by row here, not by the formula: L touching disks, L - 1 in their grooves, ... 1
    from pilesim.params import stack_grains
    from pilesim.verification.pile_count import CHOICES, READINGS

    for base in (1, 2, 25, 125):
        rows, width = 0, base
        while width > 0:
            rows, width = rows + width, width - 1
        assert stack_grains(base) == rows
    assert stack_grains(25) == 325 and stack_grains(125) == 7875
    physics, _ = CHOICES["stack_units"][1](50.0)
    assert physics == {"force_unit": "stack"}
    assert set(READINGS) <= set(CHOICES)


def test_a_combination_of_two_readings_joins_their_overrides_and_refuses_a_clash():
    from pilesim.verification.pile_count import overrides_of

    physics, protocol = overrides_of("clip_tensile+dispersion_sd", 25.0)
    assert physics["clip_tensile"] is True and physics["diameter_max"] == pytest.approx(1 + 0.05 * 3**0.5)
    assert protocol == {}
    with pytest.raises(ValueError, match="sets a value"):
        overrides_of("damping_lightest+damping_heaviest", 25.0)
