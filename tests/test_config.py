"""Configuration helpers: one spelling per width, whole chunks, errors naming the key."""

from pathlib import Path

import pytest

from pilesim.checks import check_config
from pilesim.config import format_width, make_discharge, pile_chunks, width_grid, widths_at_length


def test_width_has_one_spelling():
    assert format_width(3) == format_width(3.0) == format_width(3.00000001) == "3.0"
    assert format_width(2.2) == "2.2" and format_width(4.25) == "4.25"


def test_width_grid_is_exact_and_includes_max():
    grid = width_grid({"min": 1.0, "max": 7.0, "step": 0.2})
    assert len(grid) == 31 and grid[0] == 1.0 and grid[-1] == 7.0 and grid[11] == 3.2


def test_chunks_are_whole_and_stable():
    assert pile_chunks(6, 2) == [[0, 1], [2, 3], [4, 5]]
    assert pile_chunks(8, 2)[:3] == pile_chunks(6, 2)  # adding piles adds chunks, changes none


def test_chunk_size_is_one_number_or_one_per_length():
    from pilesim.config import chunk_size_for, length_chunks

    one = _config(lengths=[10, 20], piles={10: 4, 20: 4})
    per = _config(lengths=[10, 20], piles={10: 4, 20: 4}, chunk_size={"10": 4, 20: 1})
    assert [chunk_size_for(one, x) for x in (10, 20)] == [2, 2]
    assert length_chunks(per, 10.0) == [[0, 1, 2, 3]] and length_chunks(per, 20) == [[0], [1], [2], [3]]
    check_config(per)
    # every L needs its size, and its piles in whole chunks of it
    with pytest.raises(ValueError, match="'chunk_size'.*L = 20"):
        check_config(_config(lengths=[10, 20], piles={10: 4, 20: 4}, chunk_size={10: 2}))
    with pytest.raises(ValueError, match="'piles': 4 piles for L = 20 is not a multiple of chunk_size = 3"):
        check_config(_config(lengths=[10, 20], piles={10: 4, 20: 4}, chunk_size={10: 2, 20: 3}))


def test_the_default_study_gives_every_job_comparable_work():
    # per L, so that the small sizes do not run a job (1.3 s of start-up) per eight 0.03-s discharges:
    # every size runs all its piles in one job per width, the refinement's jobs included
    from pathlib import Path

    import yaml

    from pilesim.config import chunk_size_for, length_chunks

    study = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml").read_text())
    assert [len(length_chunks(study, x)) for x in study["lengths"]] == [1] * len(study["lengths"])
    assert all(chunk_size_for(study, x) == study["piles"][x] for x in study["lengths"])


def _config(**changes):
    base = {
        "lengths": [10],
        "widths": {"min": 1.0, "max": 3.0, "step": 1.0},
        "piles": {10: 4},
        "chunk_size": 2,
        "seed": 1,
    }
    base.update(changes)
    return base


@pytest.mark.parametrize(
    "changes,key",
    [
        ({"piles": {10: 3}}, "piles"),
        ({"piles": {20: 4}}, "piles"),
        ({"params": {"kn": -1}}, "params"),
        ({"params": {"mu": "lots"}}, "params"),
        ({"deposition": {"min_layers": 0}}, "deposition"),
        ({"widths": {"min": 5, "max": 1, "step": 1}}, "widths"),
        ({"lengths": [-5]}, "lengths"),
    ],
)
def test_bad_values_name_their_key(changes, key):
    with pytest.raises(ValueError, match=f"'{key}'"):
        check_config(_config(**changes))


def test_a_size_may_discharge_only_part_of_the_grid():
    widths = {"min": 1.0, "max": 7.0, "step": 0.5, "refine": {"step": 0.25, "half_width": 0.5}}
    widths["per_length"] = {250: {"min": 3.5, "max": 6.0, "anchors": [8.0, 2.0]}, "175": {"min": 3.0, "max": 5.5}}
    at_250 = widths_at_length(widths, 250.0)
    assert width_grid(at_250) == [2.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 8.0] and at_250["refine"] == widths["refine"]
    assert width_grid(widths_at_length(widths, 175))[0] == 3.0  # a key spelt as text
    assert width_grid(widths_at_length(widths, 125.0)) == width_grid(widths)  # a size not listed: the grid
    assert "per_length" not in widths_at_length(widths, 125.0)
    # like piles, an entry for a size not run is not used: a scenario of fewer sizes inherits the study's
    per_length = {20: {"min": 2, "max": 4}, 500: {"min": 3, "max": 11}}
    config = _config(lengths=[10, 20], piles={10: 2, 20: 2}, widths=dict(widths, per_length=per_length))
    check_config(config)


@pytest.mark.parametrize(
    "per_length, message",
    [
        ({20: {"min": 2.25, "max": 4.0}}, "not on the grid"),
        ({20: {"min": 2.0, "max": 4.0, "anchors": [5.5]}}, "anchors': 5.5 is not on the grid"),
        ({20: {"min": 4.0, "max": 2.0}}, "min <= max"),
        ({"twenty": {"min": 2.0, "max": 4.0}}, "a length L"),
    ],
)
def test_a_part_of_the_grid_off_its_points_or_for_a_size_not_run_is_refused(per_length, message):
    config = _config(lengths=[10, 20], piles={10: 2, 20: 2})
    config["widths"] = dict(config["widths"], per_length=per_length)
    with pytest.raises(ValueError, match=message):
        check_config(config)


def test_discharge_equilibrium_overrides_merge_with_its_defaults():
    p = make_discharge({"equilibrium": {"max_time": 10.0}})
    assert p.equilibrium.max_time == 10.0 and p.equilibrium.force_tolerance == 1e-3
    # the protocol itself merges onto its own (discharge) criteria, not the bank's
    from pilesim import DepositionProtocol, DischargeProtocol

    assert DischargeProtocol.from_dict({"equilibrium": {"max_time": 10.0}}) == p
    assert DepositionProtocol.from_dict({"equilibrium": {"max_time": 10.0}}).equilibrium.force_tolerance == 1e-5


def test_scaled_criteria_scale_the_three_thresholds_only():
    from pilesim import EquilibriumCriteria

    c = EquilibriumCriteria().scaled(10.0)
    assert (c.force_tolerance, c.kinetic_tolerance, c.weight_tolerance) == pytest.approx((1e-4, 1e-13, 1e-4))
    assert c.max_time == EquilibriumCriteria().max_time and c.confirmations == EquilibriumCriteria().confirmations


def test_every_default_has_one_source():
    # a configuration naming nothing resolves to the dataclasses' own defaults
    import dataclasses

    from pilesim import DepositionProtocol, DischargeProtocol, Params
    from pilesim.config import FIGURES, StatisticsSettings, _plain, resolve
    from pilesim.verification.settings import VerificationSettings

    r = resolve(_config())
    assert r["params"] == dict(sorted(Params().to_dict().items()))
    assert r["deposition"]["equilibrium"] == dict(sorted(dataclasses.asdict(DepositionProtocol().equilibrium).items()))
    assert r["discharge"]["detect_arch"] is DischargeProtocol().detect_arch is True
    # the resolved spelling writes a mapping's keys as text (w_c_error_scale per L)
    assert r["statistics"] == _plain(dataclasses.asdict(StatisticsSettings()))
    assert r["verification"]["widths"] == list(VerificationSettings().widths)
    assert set(r["figures"]) == set(FIGURES)


def test_rules_read_no_fallback_defaults():
    # defaults live in the package: a rule file that writes `.get(key, literal)` would be a second source
    # (a checkpoint's `.get(L=...)` names wildcards, not a fallback)
    import re
    from pathlib import Path

    rules = Path(__file__).resolve().parents[1] / "workflow"
    for path in rules.rglob("*.smk"):
        assert not re.search(r"\.get\([^()=]*,", path.read_text()), path.name


def test_the_default_study_states_only_its_own_choices():
    # config/config.yaml must not restate a package default (that would be a second, drifting copy)
    from pathlib import Path

    import yaml

    from pilesim.config import resolve

    repo = Path(__file__).resolve().parents[1]
    study = yaml.safe_load((repo / "config" / "config.yaml").read_text())
    bare = {k: study[k] for k in ("lengths", "widths", "piles", "chunk_size", "seed")}
    defaults = resolve(bare)

    def restated(section, values, base):
        for key, value in values.items():
            if isinstance(value, dict):
                yield from restated(f"{section}.{key}", value, base[key])
            elif base.get(key) == (list(value) if isinstance(value, tuple) else value):
                yield f"{section}.{key}"

    extra = {k: v for k, v in study.items() if k not in bare and k != "scenarios"}
    assert list(restated("config", extra, defaults)) == []
    # a scenario states only what it changes in the study it is merged into
    resolved_study = resolve({k: v for k, v in study.items() if k != "scenarios"})
    for name, changes in study.get("scenarios", {}).items():
        physics = {k: v for k, v in changes.items() if k not in bare}
        assert list(restated(f"scenarios.{name}", physics, resolved_study)) == []


def test_a_scenario_is_the_study_with_its_overrides_merged_key_by_key():
    from pilesim.config import scenario_config, scenario_names

    cfg = _config(params={"kn": 2000.0}, scenarios={"wide": {"params": {"diameter_min": 0.8}, "piles": {10: 2}}})
    s = scenario_config(cfg, "wide")
    assert s["params"] == {"kn": 2000.0, "diameter_min": 0.8}  # merged, not replaced
    assert s["piles"] == {"10": 2} and s["lengths"] == [10] and s["scenarios"] == {}  # no nesting
    # the study's resolved keys are spelt as text: a scenario's number keys still replace them
    resolved = {**cfg, "piles": {"10": 4}}
    assert scenario_config(resolved, "wide")["piles"] == {"10": 2}
    assert cfg["params"] == {"kn": 2000.0}  # the study's own configuration is untouched
    assert scenario_names(cfg) == ["wide"]
    with pytest.raises(ValueError, match="scenarios.bad/name"):
        scenario_names(_config(scenarios={"bad/name": {}}))


def test_the_same_values_in_another_key_order_resolve_to_the_same_spelling():
    from pilesim.config import resolve

    a = _config(params={"kn": 2000.0, "mu": 0.5}, statistics={"peak": "lorentzian", "bootstrap": 50})
    b = _config(statistics={"bootstrap": 50, "peak": "lorentzian"}, params={"mu": 0.5, "kn": 2000.0})
    assert repr(resolve(a)) == repr(resolve(b))


@pytest.mark.parametrize(
    "changes,key,admissible",
    [
        # values the schema let through that no job can run (issue: each failed only inside a job, or hung)
        ({"params": {"gravity": 0}}, "params.gravity", "> 0"),
        ({"params": {"dt": 0.02}}, "params.dt", "choose dt <"),
        ({"lengths": [1000000]}, "lengths", "limits.max_length"),
        ({"widths": {"min": 1.0, "max": 1.0e7, "step": 0.2}}, "widths", "limits.max_widths"),
        ({"piles": {10: 200000}, "chunk_size": 2}, "piles", "limits.max_piles"),
        # unclear messages before a job
        ({"widths": {"min": 1.0, "max": float("inf"), "step": 1.0}}, "widths.max", "finite"),
        ({"widths": {"min": float("nan"), "max": 3.0, "step": 1.0}}, "widths.min", "finite"),
        ({"figures": {"fig1": {"pile": 9}}}, "figures.fig1.pile", "0 .. 3"),
        ({"figures": {"fig1": {"candidates": 0}}}, "figures.fig1.candidates", ">= 1"),
        ({"figures": {"fig1": {"outcomes": ["clog"]}}}, "figures.fig1.outcomes", "one outcome"),
        ({"figures": {"fig1": {"outcomes": ["clog", "jam", "collapse"]}}}, "figures.fig1.outcomes", "not among"),
        ({"figures": {"fig1": {"length": 75}}}, "figures.fig1.length", "not among the lengths run"),
        ({"lengths": [10, 10.00001], "piles": {10: 4, 10.00001: 4}}, "lengths", "L10"),
        ({"statistics": {"peak_weights": "equal"}}, "statistics", "'bootstrap' or 'delta'"),
        ({"statistics": {"w_c_error_scale": {25: 0.9}}}, "statistics", "one per L"),
        ({"statistics": {"w_c_error_scale": {"big": 2.0}}}, "statistics", "positive number"),
        # a refinement off the coarse grid's points, or no finer than it
        (
            {"widths": {"min": 1.0, "max": 6.0, "step": 1.0, "refine": {"step": 0.3, "half_width": 1}}},
            "widths.refine",
            "whole number",
        ),
        (
            {"widths": {"min": 1.0, "max": 6.0, "step": 1.0, "refine": {"step": 1.0, "half_width": 1}}},
            "widths.refine",
            "in (0",
        ),
        # a configfile's own grid under the default study's refinement, which it inherits: the way out
        (
            {"widths": {"min": 1.0, "max": 7.0, "step": 0.2, "refine": {"step": 0.25, "half_width": 0.5}}},
            "widths.refine",
            "widths.refine: null",
        ),
        (
            {"widths": {"min": 1.0, "max": 6.0, "step": 1.0, "refine": {"step": 0.5, "half_width": 0.2}}},
            "widths.refine",
            ">= widths.refine.step",
        ),
        (
            {"widths": {"min": 1.0, "max": 6.0, "step": 1.0, "refine": {"step": 1e-5, "half_width": 1}}},
            "widths.refine",
            "limits.max_widths",
        ),
    ],
)
def test_unrunnable_values_are_refused_naming_the_key_and_the_range(changes, key, admissible):
    with pytest.raises(ValueError, match=f"'{key}'") as err:
        check_config(_config(**changes))
    assert admissible in str(err.value)


def test_dt_safety_of_one_is_refused():
    # the engine refuses a step equal to the bound: 1 is not admissible
    with pytest.raises(ValueError, match=r"dt_safety must be in \(0, 1\)"):
        check_config(_config(params={"dt_safety": 1.0}))


def test_limits_can_be_lifted():
    check_config(_config(lengths=[1200], piles={1200: 4}, limits={"max_length": 2000}))


def test_numbers_given_as_text_on_the_command_line_are_numbers():
    from pilesim.config import numbers_from_text

    # snakemake --config lengths=[10] 'widths={min: 1.0, max: 3.0, step: 1.0}' hands these over
    given = {"lengths": ["10"], "widths": {"min": "1.0", "max": "3.0", "step": "1"}, "statistics": {"peak": "gaussian"}}
    cfg = numbers_from_text(given)
    assert cfg["lengths"] == [10] and cfg["widths"] == {"min": 1.0, "max": 3.0, "step": 1}
    assert cfg["statistics"]["peak"] == "gaussian"
    check_config(_config(**{k: cfg[k] for k in ("lengths", "widths")}))


def test_the_default_study_reordered_resolves_to_the_same_spelling():
    # what the rules receive as params: the same values in another key order must not rerun anything
    from pathlib import Path

    import yaml

    from pilesim.config import resolve

    study = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "config.yaml").read_text())

    def reverse(value):
        return {k: reverse(value[k]) for k in reversed(list(value))} if isinstance(value, dict) else value

    resorted = yaml.safe_load(yaml.safe_dump(study, sort_keys=True))
    assert repr(resolve(study)) == repr(resolve(resorted)) == repr(resolve(reverse(study)))


def test_config_readme_describes_every_key_with_the_package_default():
    import re
    from pathlib import Path

    import yaml

    from pilesim.config import _plain, resolve

    text = (Path(__file__).resolve().parents[1] / "config" / "README.md").read_text()
    rows = {}
    for line in text.splitlines():
        m = re.match(r"\| `([\w.]+)`[^|]* \| ([^|]*) \|", line)
        if m:
            rows[m.group(1)] = m.group(2).strip()
    resolved = resolve(_config())

    def leaves(d, prefix=""):
        for k, v in d.items():
            if isinstance(v, dict) and k not in ("style", "piles", "refine_grids", "w_c_error_scale"):
                yield from leaves(v, f"{prefix}{k}.")
            else:
                yield f"{prefix}{k}", v

    for key, value in leaves(resolved):
        if key.endswith(".style") or key in (
            "lengths",
            "widths.min",
            "widths.max",
            "widths.step",
            "piles",
            "chunk_size",
            "seed",
        ):
            continue
        assert key in rows, f"config/README.md does not describe {key}"
        # _plain: a mapping's keys as the resolved configuration spells them (text)
        assert _plain(yaml.safe_load(rows[key])) == value, f"{key}: README says {rows[key]}, the package {value!r}"


def test_the_time_step_study_needs_one_pile_count_per_length():
    with pytest.raises(ValueError, match="'verification.dt_piles'"):
        check_config(_config(verification={"dt_lengths": [10, 20], "dt_piles": [4]}))


def test_figs_1_and_2_show_the_papers_size_when_it_is_run_else_the_largest():
    from pilesim.config import figure_length

    assert figure_length(None, [25, 50, 75, 100, 125]) == 75.0
    assert figure_length(None, ["25", "50"]) == 50.0
    assert figure_length(100, [25, 75, 100]) == 100.0


@pytest.mark.parametrize(
    "name",
    [
        "config.yaml",
        "test.yaml",
        "midsize.yaml",
        "paper.yaml",
        "refined.yaml",
        "paper_uniform.yaml",
        "precision.yaml",
        "large.yaml",
    ],
)
def test_every_shipped_configuration_is_valid(name):
    # as Snakemake reads them: the file updates the default configuration key by key
    from pathlib import Path

    import yaml
    from snakemake.utils import update_config, validate

    folder = Path(__file__).resolve().parents[1] / "config"
    config = yaml.safe_load((folder / "config.yaml").read_text())
    update_config(config, yaml.safe_load((folder / name).read_text()))
    validate(config, str(folder / "schema.yaml"))
    check_config(config)


def test_config_readme_verification_table_is_the_one_generated_from_the_schema():
    # each verification key's meaning is written once, in config/schema.yaml; `pilesim readme
    # --settings-only` writes the table
    from pilesim.generated import VERIFICATION_SETTINGS, block_of, verification_settings_table

    repo = Path(__file__).resolve().parents[1]
    tracked = block_of((repo / "config" / "README.md").read_text(), VERIFICATION_SETTINGS)
    generated = verification_settings_table(repo / "config" / "schema.yaml")
    assert tracked == generated, "run: pilesim readme --settings-only"


def test_a_verification_setting_the_schema_does_not_describe_stops_the_table(tmp_path):
    import yaml

    from pilesim.generated import verification_settings_table

    repo = Path(__file__).resolve().parents[1]
    schema = yaml.safe_load((repo / "config" / "schema.yaml").read_text())
    del schema["properties"]["verification"]["properties"]["rain_stop_windows"]
    (tmp_path / "schema.yaml").write_text(yaml.safe_dump(schema))
    with pytest.raises(ValueError, match="verification.rain_stop_windows"):
        verification_settings_table(tmp_path / "schema.yaml")


def _null_keys(node, path=""):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from ([f"{path}/{key}"] if value is None else _null_keys(value, f"{path}/{key}"))


def test_the_schema_has_no_key_without_a_value():
    # a comma inside a flow mapping's unquoted text makes a key of the rest with no value (a
    # description "below, near and above" did): jsonschema ignores it, so only this sees it
    import yaml

    assert list(_null_keys(yaml.safe_load("w: {type: array, description: below, near and above}"))) == [
        "/w/near and above"
    ]
    schema = yaml.safe_load((Path(__file__).resolve().parents[1] / "config" / "schema.yaml").read_text())
    assert list(_null_keys(schema)) == []


def test_a_rule_hands_a_study_its_own_settings_by_their_prefix():
    from pilesim.config import resolve
    from pilesim.verification.settings import of_study

    verification = resolve(_config())["verification"]
    assert of_study(verification, "rain_stop") == {"windows": verification["rain_stop_windows"]}
    assert set(of_study(verification, "stop_rule")) == {"lengths", "piles", "margins", "creep"}
    with pytest.raises(ValueError, match="'nothing_'"):
        of_study(verification, "nothing")


def test_an_unknown_pile_count_choice_is_named_before_any_job():
    with pytest.raises(ValueError, match="'verification.pile_count_choices'.*'clip'"):
        check_config(_config(verification={"pile_count_choices": ["default", "clip"]}))
    check_config(_config(verification={"pile_count_choices": ["default", "clip_tensile+dispersion_sd"]}))


def test_every_study_setting_named_in_the_table_is_a_verification_key():
    import inspect

    from pilesim import verification
    from pilesim.config import resolve
    from pilesim.verification.settings import DEFAULTS, STUDY_SETTINGS, of_study

    keys = set(DEFAULTS.__dataclass_fields__)
    for study, table in STUDY_SETTINGS.items():
        assert set(table.values()) <= keys, study
        # the arguments are the study function's own
        assert set(table) <= set(inspect.signature(getattr(verification, study)).parameters), study
    assert of_study(resolve(_config())["verification"], "stability") == {
        "kns": list(DEFAULTS.stiff_kn),
        "ratios": list(DEFAULTS.kt_over_kn),
    }
