"""The Snakemake workflow on config/test.yaml: a full run, the partial-rerun rules
(judged by dry-run job lists), validation before any job, lint and format."""

import os
import re
import shutil
import subprocess

import pytest
import yaml
from conftest import REPO, copy_workflow, snakemake

import pilesim


def planned_jobs(workdir, configfile):
    """{rule: count} of a dry run: {} only where Snakemake says there is nothing to be done; a plan it
    cannot read fails the test (an unreadable plan must never pass as an empty one)."""
    proc = snakemake(workdir, "-n", "--configfile", configfile, "--cores", "1")
    out = proc.stdout + proc.stderr
    if "Nothing to be done" in out:
        assert "Job stats:" not in out, out[-3000:]
        return {}
    assert "Job stats:" in out, f"no plan in the dry run's output:\n{out[-3000:]}"
    jobs = {}
    for line in out.split("Job stats:")[-1].splitlines():
        m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if m and m.group(1) != "total":
            jobs[m.group(1)] = int(m.group(2))
    assert sum(jobs.values()) > 0, out[-3000:]
    return jobs


@pytest.fixture(scope="module")
def project(test_study, tmp_path_factory):
    """A copy of the workflow with config/test.yaml run to completion, these tests' to change.

    (Copied with its .snakemake records and its files' times, so it is as finished as the run.)"""
    work = tmp_path_factory.mktemp("workflow") / "project"
    shutil.copytree(test_study, work, symlinks=True)
    return work


def variant(project, name, edit):
    cfg = yaml.safe_load((project / "config" / "test.yaml").read_text())
    edit(cfg)
    path = project / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path.name


def test_full_run_makes_all_five_figures_and_the_summary(project):
    for n in ("1", "1_forces", "2", "3", "4", "5"):
        for ext in ("pdf", "png"):
            assert (project / "figures" / f"fig{n}.{ext}").stat().st_size > 1000
    summary = (project / "results" / "summary.csv").read_text()
    assert "N_mean" in summary and "w_c" in summary
    for rule_log in ("deposit", "discharge"):
        assert any("piles done" in p.read_text() for p in (project / "logs" / rule_log).glob("*.log"))
    assert list((project / "benchmarks").rglob("*.tsv"))
    import numpy as np
    import pandas as pd

    # every w_c(L) interval widened by statistics.w_c_error_scale (the package default) about its
    # estimate; the bootstrap's own error kept beside it, and the summary says so
    peaks = pd.read_parquet(project / "results" / "statistics" / "peaks.parquet")
    assert (peaks["error_scale"] == 1.4).all() and (peaks["weights"] == "delta").all()
    fitted = peaks[np.isfinite(peaks["w_c"]) & np.isfinite(peaks["w_c_se"])]
    assert np.allclose(fitted["w_c_se"], 1.4 * fitted["w_c_bootstrap_se"])
    assert "widened 1.4x" in (project / "results" / "summary.md").read_text()


def test_the_run_compares_itself_with_the_paper(project):
    import pandas as pd

    from pilesim.analysis.comparison import tally
    from pilesim.io import paper_values_path, read_yaml

    table = pd.read_csv(project / "results" / "paper_comparison.csv", keep_default_na=False, na_values=[""])
    # L = 10 and 15 are not the paper's sizes: every per-size row of N_L says so, none invents a verdict
    n_rows = table[table["claim"] == "grains_per_pile"]
    assert list(n_rows["L"]) == [25, 50, 75, 100, 125]
    assert set(n_rows["verdict"]) == {"not run at this configuration"}
    # one verdict per claim of the paper, in its order; F(s) is judged at L = 75 only, which is not run
    claims = [c["name"] for c in read_yaml(paper_values_path())["claims"]]
    verdicts = tally(table).set_index("claim")["verdict"]
    assert list(verdicts.index) == claims and table["verdict"].notna().all()
    assert verdicts["exponential_below_w1"] == "not run at this configuration"
    md = (project / "results" / "paper_comparison.md").read_text()
    assert md.count("not run at this configuration") >= 7 and "predictions:" in md
    regimes = pd.read_parquet(project / "results" / "statistics" / "regimes.parquet")
    assert set(regimes["regime"]) <= {"one exponential", "two scales", "one large scale"}
    assert (project / "figures" / "collapse_probability.pdf").stat().st_size > 1000


def test_fig1_shows_a_pile_chosen_by_its_stated_rule(project):
    import json

    choice = json.loads((project / "results" / "L15" / "fig1" / "pile.json").read_text())
    assert choice["candidates"] == 4 and choice["wanted"] == ["clog", "collapse"]
    assert set(map(str, range(4))) == set(choice["outcomes"])
    matching = [int(k) for k, v in choice["outcomes"].items() if v == choice["wanted"]]
    assert choice["matches"] == len(matching)
    if matching:  # the first match is shown
        assert choice["matched"] and choice["pile_id"] == min(matching)
    else:
        assert not choice["matched"] and "none did" in choice["rule"]


def test_pilesim_readme_rewrites_every_generated_block_from_the_run(project, tmp_path):
    from pilesim.generated import BANK, RESULTS, block_of

    repo = tmp_path / "repo"
    (repo / "docs").mkdir(parents=True)
    shutil.copy(REPO / "README.md", repo / "README.md")
    for page in ("reproduction.md", "beyond.md"):
        shutil.copy(REPO / "docs" / page, repo / "docs" / page)
    cmd = ["pilesim", "readme", "--run", str(project), "--repo", str(repo), "--commit", "abc1234"]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    block = block_of((repo / "README.md").read_text(), RESULTS)
    assert block.startswith(f"pilesim {pilesim.__version__} at commit abc1234; ") and "numerics portable" in block
    assert "from the first job to the last" in block and "The paper, claim by claim:" in block
    assert (project / "results" / "summary.md").read_text().strip() in block
    for name in ("fig5.png", "fig4.png"):
        assert (repo / "docs" / "img" / name).read_bytes() == (project / "figures" / name).read_bytes()
    bank = block_of((repo / "docs" / "reproduction.md").read_text(), BANK)
    lengths = yaml.safe_load((project / "config" / "test.yaml").read_text())["lengths"]
    rows = [line for line in bank.splitlines() if line.startswith("|") and "---" not in line][1:]  # no header
    assert [line.split("|")[1].strip() for line in rows] == [str(v) for v in lengths]
    # the tracked README's block has the structure the command writes: provenance, then the same tables
    tracked = block_of((REPO / "README.md").read_text(), RESULTS)
    assert tracked.startswith("pilesim ") and " at commit " in tracked.splitlines()[0]
    lines = block.splitlines()
    headers = [a for a, b in zip(lines, lines[1:]) if a.startswith("| ") and b.startswith("|---")]
    assert len(headers) == 2  # the summary's table and the paper side by side
    for header in headers:
        assert header.split("|")[1:3] in [h.split("|")[1:3] for h in tracked.splitlines() if h.startswith("| ")]


def planned_target_jobs(workdir, configfile, target):
    out = snakemake(workdir, "-n", target, "--configfile", configfile, "--cores", "1").stdout
    block = out.split("Job stats:")[-1] if "Job stats:" in out else ""
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", block, re.M) if m.group(1) != "total"}


def test_adding_a_scenario_adds_only_its_own_jobs(project):
    cfg = variant(project, "scenario", lambda c: c.setdefault("scenarios", {}).update(slippery={"params": {"mu": 0.5}}))
    assert planned_jobs(project, cfg) == {}  # the default target: nothing reruns
    before = planned_target_jobs(project, "config/test.yaml", "beyond")
    after = planned_target_jobs(project, cfg, "beyond")
    added = {rule: n for rule, n in after.items() if before.get(rule) != n}
    assert added and set(added) - {"beyond_analysis", "beyond"} == {r for r in added if r.startswith("slippery_")}
    assert after["slippery_deposit_chunk"] == 4 and after["slippery_discharge_chunk"] == 24
    # the study's own jobs and the other scenarios' are the same as before
    assert {r: n for r, n in after.items() if not r.startswith("slippery_")} == before


def test_nothing_to_do_after_a_run(project):
    assert planned_jobs(project, "config/test.yaml") == {}


def test_adding_widths_adds_only_discharge_jobs_and_what_depends_on_them(project):
    cfg = variant(project, "wider", lambda c: c["widths"].update(max=7.0))
    jobs = planned_jobs(project, cfg)
    assert jobs.get("discharge_chunk") == 4  # one new width x 2 lengths x 2 chunks
    assert not any(rule.startswith("deposit") for rule in jobs)
    assert "figures_fig1" not in jobs  # Fig. 1's widths did not change


def test_adding_piles_adds_only_the_new_chunks(project):
    cfg = variant(project, "more", lambda c: c["piles"].update({10: 6}))
    jobs = planned_jobs(project, cfg)
    assert jobs.get("deposit_chunk") == 1  # chunk 2 of L = 10 only
    assert jobs.get("discharge_chunk") == 6  # its discharges at the 6 widths
    assert "deposit_compile_kernels" not in jobs


def test_changing_physics_reruns_everything_downstream(project):
    cfg = variant(project, "slippery", lambda c: c.setdefault("params", {}).update(mu=0.5))
    jobs = planned_jobs(project, cfg)
    assert jobs.get("deposit_chunk") == 4 and jobs.get("discharge_chunk") == 24
    assert all(jobs.get(f"figures_fig{n}") == 1 for n in range(1, 6))


def test_a_figure_style_reruns_only_that_figure(project):
    cfg = variant(project, "styled", lambda c: c["figures"].update(fig3={"style": {"font.size": 10}}))
    jobs = planned_jobs(project, cfg)
    assert set(jobs) - {"all", "report_config"} == {"figures_fig3"}


def test_reruns_are_byte_identical(project):
    before = (project / "figures" / "fig4.pdf").read_bytes(), (project / "results" / "summary.csv").read_bytes()
    snakemake(project, "--cores", "1", "--configfile", "config/test.yaml", "--forcerun", "statistics_heights")
    after = (project / "figures" / "fig4.pdf").read_bytes(), (project / "results" / "summary.csv").read_bytes()
    assert before == after


def test_bad_config_stops_before_any_job_naming_the_key(project):
    for name, edit, key in [
        ("typo", lambda c: c.update(lenghts=[10]), "lenghts"),
        ("negative", lambda c: c.setdefault("params", {}).update(kn=-5), "kn"),
        ("ragged", lambda c: c["piles"].update({10: 3}), "piles"),
        ("weightless", lambda c: c.setdefault("params", {}).update(gravity=0), "gravity"),
        ("too_wide", lambda c: c["widths"].update(max=1.0e7), "limits.max_widths"),
        ("too_long", lambda c: c.update(lengths=[1000000], piles={1000000: 2}), "limits.max_length"),
        ("unstable", lambda c: c.setdefault("params", {}).update(dt=0.05), "params.dt"),
    ]:
        proc = snakemake(project, "-n", "--configfile", variant(project, name, edit), check=False)
        assert proc.returncode != 0
        assert key in proc.stdout + proc.stderr
        assert "deposit_chunk" not in proc.stdout


def test_verification_target_writes_its_tables_and_figures(project):
    snakemake(project, "--cores", "2", "verification", "--configfile", "config/test.yaml")
    out = project / "results" / "verification"
    for name in (
        "work_precision",
        "statistical_accuracy",
        "critical_width_vs_piles",
        "stability",
        "extreme_cases",
        "leaves_out",
        "stop_rule",
        "dt_observables",
        "dt_discharge",
        "dt_relaxation",
        "rain_stop",
    ):
        assert (out / f"{name}.csv").stat().st_size > 100
    for name in ("work_precision", "statistical_accuracy", "critical_width_vs_piles"):
        assert (project / "figures" / "verification" / f"{name}.pdf").exists()
    extreme = (out / "extreme_cases.csv").read_text().splitlines()
    assert len(extreme) == 14 and all(line.rstrip().endswith("True") for line in extreme[1:])
    # the stop-rule study ran every width of the grid, each discharge to the strict criteria
    import pandas as pd

    assert "step_saving" in (out / "stop_rule_summary.csv").read_text()
    assert "differ_by_chance_95" in (out / "dt_observables_verdict.csv").read_text()
    for name in ("dt_observables", "dt_discharge", "dt_relaxation", "rain_stop"):
        assert (project / "figures" / "verification" / f"{name}.png").stat().st_size > 1000
    # the rain's stop rule: each window of config/test.yaml against the longest, at every L
    rain = pd.read_csv(out / "rain_stop_summary.csv")
    assert set(rain["stationary_window"]) == {10, 5} and (rain["observables"] > 0).all()
    # each stage's own step: the finest is the reference, every step has its verdict
    for stage in ("discharge", "relaxation", "rain"):
        v = pd.read_csv(out / f"dt_{stage}_verdict.csv")
        assert list(v["dt_safety"]) == [0.04, 0.16] and (v["observables"] > 0).all()
    # the banks of the rain and relaxation studies are discharged: their figures' observables too
    for stage in ("relaxation", "rain"):
        assert {"bank_mean_h_over_L", "F(s)", "w_c"} <= set(pd.read_csv(out / f"dt_{stage}.csv")["observable"])
    # w_c's bootstrap error against the scatter of independent banks: one bank per seed
    scatter = pd.read_csv(out / "critical_width_scatter_summary.csv")
    assert list(scatter["banks"]) == [2] and list(scatter["L"]) == [15.0]
    # (their chi^2 needs two banks with a w_c, which four piles at L = 15 need not give)
    assert list(scatter["error_scale"]) == [1.4] and "chi2_per_dof_widened" in scatter
    # batch means of the study's own bank: two batches of two piles at each L, and the pooled row
    batches = pd.read_csv(out / "critical_width_batches.csv")
    assert list(batches["L"]) == [10.0, 10.0, 15.0, 15.0] and list(batches["first_pile"]) == [0, 2, 0, 2]
    pooled = pd.read_csv(out / "critical_width_batches_summary.csv").iloc[-1]
    assert pd.isna(pooled["L"]) and pooled["batches"] == 4 and "error_scale" in pooled
    widenings = pd.read_csv(out / "critical_width_batches_extrapolation.csv")
    assert list(widenings["widening"]) == [
        "configured",
        "pile bootstrap alone",
        "batch means, pooled",
        "batch means, each L its own",
    ]
    stop = pd.read_csv(out / "stop_rule.csv")
    assert len(stop) == 12 and set(stop["w"]) == {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}
    assert set(zip(stop["rule"], stop["threshold"])) == {("near_centre", 3.0), ("creep", 0.001)}
    assert (stop["steps_early"] <= stop["steps_strict"]).all()
    assert (stop["steps_known"] <= stop["steps_strict"]).all()
    assert "known_grain_step_saving" in (out / "stop_rule_bound.csv").read_text()


def test_report_has_the_figures_the_summary_and_the_configuration(project):
    snakemake(project, "--configfile", "config/test.yaml", "--report", "report.html")
    html = (project / "report.html").read_text(errors="replace")
    items = ("fig1.pdf", "fig1_forces.pdf", "fig5.pdf", "summary.md", "config_used.yaml", "paper_comparison.md")
    for item in (*items, "paper_comparison.csv"):  # the csv: the side-by-side table rendered as a table
        assert item in html
    # in the order of the lengths, not of their keys (the text sits JSON-escaped in the page)
    assert re.search(r"piles per L:(\\n|\s)+10: 4, 15: 4;", html)
    # captions and the workflow description take their numbers from the configuration run
    assert "w = 1.0, 4.0" in html and "L = 15" in html and "95.0 %" in html and "pilesim" in html


def cost_prediction(project, name: str, *options: str) -> dict:
    """``python -m pilesim.cost`` for config/<name>, calibrated on the project's finished test run."""
    import json

    proc = subprocess.run(
        ["python", "-m", "pilesim.cost", "--configfile", str(REPO / "config" / name)]
        + ["--results", "results", "--benchmarks", "benchmarks", *options],
        cwd=project,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_cost_model_predicts_the_refined_paper_grid_cheaper_with_its_refined_widths(project):
    refined, uniform = cost_prediction(project, "paper.yaml"), cost_prediction(project, "paper_uniform.yaml")
    # the 13 widths of the 0.5 grid and the two of the 0.25 grid beside each L's peak, as predicted
    # from the run's peaks (a peak at the grid's edge adds one)
    per = refined["per_length"]
    assert all(13 <= p["widths"] <= 15 for p in per) and any(p["widths"] > 13 for p in per)
    assert refined["discharges"] == sum(p["piles"] * p["widths"] for p in per)
    assert refined["core_hours"] < uniform["core_hours"]


def test_cost_model_predicts_the_paper_scale_from_this_run(project):
    out = cost_prediction(project, "paper_uniform.yaml", "--cores", "128")
    assert out["discharges"] == (10000 * 2 + 5000 * 2 + 1000) * 31
    assert out["core_hours"] > 0 and out["wall_hours_on_cores"] >= out["core_hours"] / 128
    assert [p["L"] for p in out["per_length"]] == [25.0, 50.0, 75.0, 100.0, 125.0]
    # costs grow with L (calibrated on L = 10, 15 here)
    per = out["per_length"]
    assert per[-1]["deposit_core_h"] / per[-1]["piles"] > per[0]["deposit_core_h"] / per[0]["piles"]
    # the default study's piles per job, one number per L: its jobs as the workflow plans them
    default = cost_prediction(project, "config.yaml")
    assert [p["chunks"] for p in default["per_length"]] == [1, 1, 1, 1, 1]
    # its 13 coarse widths and the refinement's (two beside the calibration's peak, one at an end of the grid)
    assert all(p["widths"] in (14, 15) for p in default["per_length"])
    assert default["jobs"] == 1 + sum(p["chunks"] * (1 + p["widths"]) for p in default["per_length"])


def test_cost_model_reads_a_width_of_one_length_in_the_light_of_the_others():
    """A refined calibration run has widths at some L only; such a width must not set the cost at every L."""
    import pandas as pd

    from pilesim.cost import discharge_wall_model

    rows = [
        {"L": length, "w": w, "wall_s": (1.0 + w) * (length / 10.0) ** 2}
        for length in (10.0, 20.0)
        for w in (1.0, 2.0, 3.0)
    ]
    rows.append({"L": 10.0, "w": 2.5, "wall_s": 3.5 * 1.1})  # refined at L = 10 alone, 10 % above the line
    wall = discharge_wall_model(pd.DataFrame(rows))
    # on the calibrated widths: the power law L^2 of the rows, at any L
    for w in (1.0, 2.0, 3.0):
        assert wall(40.0, w) == pytest.approx((1.0 + w) * 16.0)
    # the refined width at L = 40 grows with L as its neighbours do (a fit of its one point was flat: 3.85)
    assert 3.0 * 16.0 < wall(40.0, 2.5) < 4.0 * 16.0
    assert wall(10.0, 2.5) == pytest.approx(3.85)
    # beyond the calibrated widths: the end values
    assert wall(20.0, 0.5) == pytest.approx(wall(20.0, 1.0)) and wall(20.0, 9.0) == pytest.approx(wall(20.0, 3.0))


def test_two_clean_copies_give_byte_identical_results_and_figures_whatever_the_cpu_target(project, tmp_path_factory):
    # wall times live in benchmarks/timing/, never in results/: every result file is the same bytes.
    # The twin's kernels are compiled for this host's CPU by name, the project's for LLVM's generic
    # one (the portable default): both without contraction, so the bits must not depend on it.
    import llvmlite.binding as ll

    host = ll.get_host_cpu_name()
    assert host != "generic"
    twin = copy_workflow(tmp_path_factory.mktemp("twin"))
    env = {**os.environ, "NUMBA_CPU_NAME": host}
    env.pop("PILESIM_NUMERICS", None)
    snakemake(twin, "--cores", "2", "--configfile", "config/test.yaml", env=env)
    assert "compiled for " + host in (twin / "logs" / "deposit_compile_kernels.log").read_text()
    files = sorted(p.relative_to(twin) for d in ("results", "figures") for p in (twin / d).rglob("*") if p.is_file())
    assert len(files) > 40
    different = [str(f) for f in files if (twin / f).read_bytes() != (project / f).read_bytes()]
    assert different == []
    ours = {
        p.relative_to(project)
        for d in ("results", "figures")
        for p in (project / d).rglob("*")
        if p.is_file() and "verification" not in p.parts
    }
    assert ours == set(files)


def test_damaged_files_are_detected_and_a_rerun_after_deleting_them_restores_them(project):
    import numpy as np

    from pilesim.errors import DamagedFileError
    from pilesim.io import read_bank, read_table

    bank = project / "results" / "L10" / "piles" / "chunk0.parquet"
    table = project / "results" / "L10" / "discharge" / "w2.0" / "chunk0.parquet"
    summary = project / "results" / "summary.csv"
    before = {p: p.read_bytes() for p in (bank, table, summary)}
    everything = {p: p.read_bytes() for p in (project / "results").rglob("*.parquet")}
    rng = np.random.default_rng(7)
    for path, read in ((bank, read_bank), (table, read_table)):
        good = before[path]
        for pos in rng.choice(len(good), size=60, replace=False):
            damaged = bytearray(good)
            damaged[pos] ^= int(rng.integers(1, 256))
            path.write_bytes(bytes(damaged))
            with pytest.raises(DamagedFileError, match="Delete it and rerun"):
                read(path)
    table.write_bytes(before[table])
    # the jobs that read the damaged bank fail, and say why in their own log
    damaged = bytearray(before[bank])
    damaged[len(damaged) // 2] ^= 0x10
    bank.write_bytes(bytes(damaged))
    proc = snakemake(project, "--cores", "1", "--configfile", "config/test.yaml", check=False)
    assert proc.returncode != 0
    logs = [p.read_text() for p in (project / "logs").rglob("*.log") if "DamagedFileError" in p.read_text()]
    assert logs and all("Traceback" in text and "chunk0.parquet" in text for text in logs)
    # delete it and rerun: the same bytes come back, and so does everything downstream.  Snakemake
    # rebuilds a missing file when a job needs it, so it is named as a target to rebuild it at once.
    bank.unlink()
    snakemake(project, "--cores", "2", str(bank.relative_to(project)), "--configfile", "config/test.yaml")
    assert bank.read_bytes() == before[bank]
    snakemake(project, "--cores", "2", "--configfile", "config/test.yaml")  # what read the damaged bank reruns
    assert {p: p.read_bytes() for p in before} == before
    assert {p: p.read_bytes() for p in everything} == everything


def partial_configfile(project) -> str:
    (project / "partial.yaml").write_text("lengths: [25]\n")
    return "partial.yaml"


def test_a_partial_configfile_updates_the_default_configuration(project):
    # Snakemake's documented behaviour: --configfile and --config update config/config.yaml key by key
    partial_configfile(project)
    jobs = planned_jobs(project, "partial.yaml")
    from pilesim.config import length_chunks, width_grid

    default = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    chunks = len(length_chunks(default, 25))  # the default study's jobs at L = 25
    assert jobs.get("deposit_chunk") == chunks
    assert jobs.get("discharge_chunk") == chunks * len(width_grid(default["widths"]))  # at its widths
    # items of a --config list arrive as text ('15'): read as numbers
    proc = snakemake(project, "-n", "--configfile", "config/test.yaml", "--config", "seed=3", "lengths=[15]")
    assert "deposit_chunk" in proc.stdout and "L15" in proc.stdout and "L10/" not in proc.stdout


def test_replace_workflow_config_replaces_it(project):
    partial = partial_configfile(project)  # each test writes what it reads: independent of order
    proc = snakemake(project, "-n", "--replace-workflow-config", "--configfile", partial, check=False)
    assert proc.returncode != 0 and "widths" in proc.stdout + proc.stderr  # a required key the file lacks


def test_reruns_follow_values_not_spelling(project):
    # the same values with the keys in another order: nothing to do
    cfg = yaml.safe_load((project / "config" / "test.yaml").read_text())

    def reverse(value):
        return {k: reverse(value[k]) for k in reversed(list(value))} if isinstance(value, dict) else value

    (project / "sorted.yaml").write_text(yaml.safe_dump(cfg, sort_keys=True))
    (project / "reversed.yaml").write_text(yaml.safe_dump(reverse(cfg), sort_keys=False))
    assert planned_jobs(project, "sorted.yaml") == {}
    assert planned_jobs(project, "reversed.yaml") == {}


def test_a_movie_of_one_discharge_leaves_the_study_alone(project):
    from PIL import Image

    tables = sorted((project / "results").rglob("*.parquet"))
    before = {p: p.read_bytes() for p in tables}
    snakemake(project, "--cores", "2", "movies/L15_w3.0_pile0.gif", "--configfile", "config/test.yaml")
    gif = Image.open(project / "movies" / "L15_w3.0_pile0.gif")
    assert gif.n_frames > 5 and gif.size[0] >= 400
    assert {p: p.read_bytes() for p in tables} == before  # frames are recorded in the movie rule only
    assert planned_jobs(project, "config/test.yaml") == {}


def test_lint_is_clean():
    # One lint is expected and accepted: "Specify a conda environment or container for each rule".
    # environment.txt is the deployment; a conda or container path could not be tested from the project's
    # machines (no conda channel, no container registry), and an untested deployment path is worse
    # than none. Every other lint fails the test.
    proc = snakemake(REPO, "--lint", "--configfile", "config/test.yaml", check=False)
    text = proc.stdout + proc.stderr
    titles = set(re.findall(r"^\s+\* (.+?):?$", text, flags=re.M))
    assert titles <= {"Specify a conda environment or container for each rule."}, text
    assert "Lints for snakefile" not in text, text


def test_snakefmt_is_clean():
    files = [REPO / "Snakefile", *sorted((REPO / "workflow").rglob("*.smk"))]
    proc = subprocess.run(["snakefmt", "--check", *map(str, files)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_cheap_rules_are_local_and_the_slurm_profile_leaves_account_and_partition_to_the_plugin():
    # `localrule: True` in the rule itself, beside what it does
    local, rules = set(), set()
    for path in [REPO / "Snakefile", *(REPO / "workflow").rglob("*.smk")]:
        for name, body in re.findall(r"^(?:rule|checkpoint) (\w+):\n((?:[ #].*\n|\n)*)", path.read_text(), re.M):
            rules.add(name)
            if re.search(r"^    localrule: True$", body, re.M):
                local.add(name)
    assert "localrules:" not in (REPO / "Snakefile").read_text()
    assert len(rules) > 40 and local < rules
    cheap = {"all", "deposit_bank_table", "discharge_table", "report_config", "verification", "verification_figures"}
    for stage in ("statistics", "figures"):
        cheap |= set(re.findall(r"^rule (\w+):", (REPO / "workflow" / "rules" / f"{stage}.smk").read_text(), re.M))
    assert cheap <= local, cheap - local
    assert not local & {"deposit_chunk", "discharge_chunk"}  # the work itself goes to the cluster
    profile = (REPO / "profiles" / "slurm" / "config.yaml").read_text()
    assert not re.search(r"^\s*slurm_(account|partition):", profile, re.M)  # commented out
    assert not (REPO / "workflow" / "envs").exists() and "conda:" not in "".join(
        p.read_text() for p in (REPO / "workflow").rglob("*.smk")
    )


def test_the_refinement_adds_widths_inside_each_peak_window(project):
    import json

    from pilesim.config import width_grid
    from pilesim.io import read_table

    cfg = yaml.safe_load((project / "config" / "test.yaml").read_text())
    coarse = width_grid(cfg["widths"])
    heights = read_table(project / "results" / "statistics" / "heights.parquet")
    for length in cfg["lengths"]:
        choice = json.loads((project / "results" / f"L{length}" / "refined_widths.json").read_text())
        run = sorted(heights[heights["L"] == length]["w"])
        assert run == sorted(coarse + choice["added"])  # every added width is discharged and analysed
        if choice["peak_w"] is not None:
            assert all(
                abs(w - choice["peak_w"]) <= cfg["widths"]["refine"]["half_width"] + 1e-9 for w in choice["added"]
            )
    assert any(json.loads(p.read_text())["added"] for p in (project / "results").glob("L*/refined_widths.json"))


def test_switching_the_refinement_on_in_a_finished_coarse_run_refines_it(project, tmp_path):
    """A run without widths.refine still runs the checkpoint (adding nothing): Snakemake reruns a
    checkpoint whose settings changed, never one that did not run, and the switch would be lost."""
    import json

    coarse = tmp_path / "coarse"
    shutil.copytree(project, coarse, symlinks=True)
    # refine: null, not left out: the default configuration's refinement would merge in
    cfg = variant(coarse, "coarse", lambda c: c["widths"].update(refine=None))
    targets = [f"results/L{length}/refined_widths.json" for length in (10, 15)]
    snakemake(coarse, *targets, "--cores", "1", "--configfile", cfg)  # (--configfile takes every name after it)
    assert all(json.loads((coarse / t).read_text())["added"] == [] for t in targets)
    # back to the refined grid: the checkpoint and all that reads the widths rerun, no deposition
    jobs = planned_jobs(coarse, "config/test.yaml")
    assert jobs.get("discharge_refine_widths") == 1 and jobs.get("discharge_table") == 2
    assert jobs.get("statistics_peaks") == 1 and jobs.get("figures_fig4") == 1
    assert not any(rule.startswith("deposit") for rule in jobs)


def test_a_real_partial_rerun_equals_a_clean_run_of_the_final_configuration(project, tmp_path_factory):
    # the finished test study gains two piles at L = 10 and one width; Snakemake reruns what that
    # touches, and every file must then be the bytes a clean run of the final configuration writes
    work = tmp_path_factory.mktemp("partial") / "project"
    shutil.copytree(project, work, symlinks=True)

    def grow(cfg):
        cfg["piles"] = {10: 6, 15: 4}
        cfg["widths"]["max"] = 7.0

    final = variant(work, "grown", grow)
    done = snakemake(work, "--cores", "2", "--configfile", final)
    ran = set(re.findall(r"rule (\w+):", done.stdout + done.stderr))
    assert {"deposit_chunk", "discharge_chunk"} <= ran and "deposit_compile_kernels" not in ran
    clean = copy_workflow(tmp_path_factory.mktemp("grown_clean"))
    shutil.copy(work / final, clean / final)
    snakemake(clean, "--cores", "2", "--configfile", final)
    files = {p.relative_to(clean) for d in ("results", "figures") for p in (clean / d).rglob("*") if p.is_file()}
    grown = {p.relative_to(work) for d in ("results", "figures") for p in (work / d).rglob("*") if p.is_file()}
    # the partial run keeps the first run's files of the widths the grown grid still has, and no others
    assert files <= grown and len(files) > 40
    assert sorted(str(f) for f in grown - files if "verification" not in f.parts) == []
    assert [str(f) for f in sorted(files) if (clean / f).read_bytes() != (work / f).read_bytes()] == []
    again = snakemake(work, "--cores", "2", "--configfile", final)
    assert "Nothing to be done" in again.stdout + again.stderr


@pytest.mark.parametrize("name, profile", [("large.yaml", None), ("large.yaml", "slurm")])
def test_the_larger_sizes_discharge_only_their_own_widths(tmp_path, name, profile):
    """config/large.yaml, locally and through profiles/slurm: each size's coarse discharges are its
    chunks times its own widths (widths.per_length), nothing else."""
    from pilesim.config import length_chunks, width_grid, widths_at_length

    copy_workflow(tmp_path)
    shutil.copytree(REPO / "profiles", tmp_path / "profiles")
    from snakemake.utils import update_config

    cfg = yaml.safe_load((REPO / "config" / "config.yaml").read_text())
    update_config(cfg, yaml.safe_load((REPO / "config" / name).read_text()))  # as Snakemake merges them
    args = ["-n", "--configfile", f"config/{name}", "--cores", "1"]
    if profile:
        args = ["--workflow-profile", f"profiles/{profile}", *args]
    out = snakemake(tmp_path, *args).stdout
    jobs = {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", out.split("Job stats:")[-1], re.M)}
    expected = sum(
        len(length_chunks(cfg, L)) * len(width_grid(widths_at_length(cfg["widths"], L))) for L in cfg["lengths"]
    )
    assert jobs["discharge_chunk"] == expected
    assert jobs["deposit_chunk"] == sum(len(length_chunks(cfg, L)) for L in cfg["lengths"])
    assert cfg["lengths"] == [125, 175] and len(width_grid(widths_at_length(cfg["widths"], 175))) == 17
