"""The calibration rule of docs/reproduction.md on synthetic piles: every branch of its verdict."""

import pandas as pd
import pytest

from pilesim.verification.calibration import MAX_STUDY_S, summary, verdict

PAPER = {25.0: (30.0, 10.0), 50.0: (190.0, 30.0)}


def records(means: dict[str, tuple[float, float]], unrelaxed=(), wall=None):
    """Four piles per (choice, L) around the given N25, N50 (+-1), each relaxed unless named."""
    rows = []
    for choice, (n25, n50) in means.items():
        for length, n in ((25.0, n25), (50.0, n50)):
            for k, dn in enumerate((-1, 1, -1, 1)):
                rows.append(
                    {
                        "choice": choice,
                        "L": length,
                        "pile": k,
                        "N": n + dn,
                        "equilibrium": choice not in unrelaxed,
                        "wall_s": (wall or {}).get(choice, 1.0),
                    }
                )
    return pd.DataFrame(rows)


def decide(means, **kwargs):
    return verdict(summary(records(means, **kwargs)), PAPER, default_study_s=1000.0).set_index("choice")


def test_the_summary_pairs_each_candidate_with_the_default_piles():
    t = summary(records({"default": (49, 235), "clip_tensile": (36, 212)})).set_index(["choice", "L"])
    assert t.at[("clip_tensile", 25.0), "N_mean"] == 36 and t.at[("clip_tensile", 25.0), "shift"] == -13
    assert t.at[("clip_tensile", 25.0), "shift_se"] == 0.0  # the same pile-to-pile pattern: exact pairing
    assert t.at[("default", 50.0), "N_se"] == pytest.approx((4 / 3) ** 0.5 / 2)  # sd of -1, 1, -1, 1 over sqrt 4


def test_outside_the_spread_at_one_size_fails_and_says_where():
    d = decide({"default": (49, 235), "clip_tensile": (36, 212)})
    assert not d.at["default", "passes"] and "L = 25, 50" in d.at["default", "why_not"]
    assert d.at["clip_tensile", "passes"] and d.at["clip_tensile", "chosen"]


def test_an_unrelaxed_pile_fails_a_candidate_whose_n_is_right():
    d = decide({"default": (49, 235), "tangential_printed": (30, 190)}, unrelaxed=("tangential_printed",))
    assert not d.at["tangential_printed", "passes"] and "not at rest" in d.at["tangential_printed", "why_not"]
    assert not d["chosen"].any()  # nothing passes: the default stays


def test_the_nearest_wins_and_a_tie_goes_to_the_more_literal_reading():
    d = decide({"default": (49, 235), "clip_tensile": (31, 191), "damping_lightest": (38, 200)})
    assert d.at["clip_tensile", "chosen"]  # Z 0.10 against 0.57
    d = decide({"default": (49, 235), "clip_tensile": (31, 191), "damping_lightest": (32, 192)})
    assert d.at["damping_lightest", "chosen"]  # Z within 0.1 of the best: the more literal reading
    assert d.at["damping_lightest", "Z"] - d.at["clip_tensile", "Z"] < 0.1


def test_a_candidate_too_costly_for_the_study_is_taken_only_if_nothing_cheaper_passes():
    slow = {"stack_units": 100.0}
    d = decide({"default": (49, 235), "stack_units": (30, 190), "clip_tensile": (36, 212)}, wall=slow)
    assert d.at["stack_units", "study_s"] > MAX_STUDY_S and d.at["clip_tensile", "chosen"]
    d = decide({"default": (49, 235), "stack_units": (30, 190), "clip_tensile": (45, 212)}, wall=slow)
    assert d.at["stack_units", "chosen"]


def test_the_pages_calibration_tables_are_the_ones_its_piles_give():
    # docs/reproduction.md's tables are written from docs/calibration_piles.csv, never by hand
    from pathlib import Path

    from pilesim.generated import CALIBRATION, block_of, calibration_tables

    docs = Path(__file__).resolve().parents[1] / "docs"
    tracked = block_of((docs / "reproduction.md").read_text(), CALIBRATION)
    assert tracked == calibration_tables(docs / "calibration_piles.csv").strip(), "run: pilesim readme --settings-only"


def test_the_rain_effect_pairs_piles_and_reads_the_shift_from_the_differences():
    from pilesim.verification.calibration_runs import rain_effect

    before = pd.DataFrame(
        {"rain": "before", "L": 50.0, "pile": range(4), "N": [100, 110, 120, 130], "equilibrium": True}
    )
    before["centre_height"], before["release_max"], before["peak_overlap"] = 5.0, float("nan"), 0.2
    after = before.assign(rain="after", N=before["N"] + [2, 4, 2, 4], release_max=50.0, peak_overlap=0.1)
    after = pd.concat([after, after.iloc[:1].assign(pile=9, N=999)])  # a pile without a pair is left out
    row = rain_effect(pd.concat([before, after])).iloc[0]
    assert row["piles"] == 4 and row["N_after"] == pytest.approx(118.0)
    # the paired differences 2, 4, 2, 4: mean 3, sd 2/sqrt(3), se 1/sqrt(3): far below the unpaired 6.5
    assert row["N_shift"] == pytest.approx(3.0) and row["N_shift_se"] == pytest.approx(3**-0.5)
    assert row["overlap_max_before"] == 0.2 and row["overlap_max_after"] == 0.1 and row["at_rest"]


def test_the_cost_is_read_from_cpu_seconds_where_they_are_recorded():
    rows = pd.DataFrame(
        {"choice": ["default"] * 2, "L": 25.0, "pile": [0, 1], "N": [30, 32], "equilibrium": True}
    ).assign(wall_s=[9.0, 9.0], cpu_s=[1.0, 3.0])
    assert summary(rows)["cost_s_per_pile"].iloc[0] == pytest.approx(2.0)


def test_a_candidate_within_the_spread_at_fewer_sizes_than_the_papers_is_not_judged():
    paper = {25.0: (30.0, 10.0), 50.0: (190.0, 30.0)}
    rows = pd.DataFrame(
        {"choice": ["default", "default", "short"], "L": [25.0, 50.0, 25.0], "pile": 0, "N": [30, 190, 30]}
    ).assign(equilibrium=True, wall_s=1.0)
    rows = pd.concat([rows, rows.assign(pile=1)])
    v = verdict(summary(rows), paper, 60.0).set_index("choice")
    assert v.at["default", "chosen"] and not v.at["short", "passes"]
    assert v.at["short", "why_not"] == "not judged: run at L = 25 only"
