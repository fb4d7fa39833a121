"""`pilesim readme`: every generated block of README.md and docs/ from one run, on a synthetic run."""

import json
import os

import pandas as pd
import pytest

from pilesim import cli
from pilesim.generated import BANK, BEYOND, PERFORMANCE, RESULTS, block_of, replace_block, wall_span
from pilesim.io import write_json, write_table


def make_run(root):
    res, fig, bench = root / "results", root / "figures", root / "benchmarks"
    for d in (res / "beyond", res / "L25", res / "L50", fig, bench / "timing" / "deposit"):
        d.mkdir(parents=True)
    (res / "summary.md").write_text("| L | piles | N |\n|---|---|---|\n| 25 | 3 | 40 |\n")
    (res / "paper_comparison.md").write_text("| quantity | paper |\n|---|---|\n| N | 30 |\n")
    _comparison(40.0, 4.9, "agrees").to_csv(res / "paper_comparison.csv", index=False)
    (res / "beyond" / "findings.md").write_text("# Beyond\n\n## w_c\n\n| study | w_c |\n")
    write_json({"kernel_hash": "x", "numerics": "portable"}, res / "kernels.json")
    for length, n in ((25, [40, 44, 48]), (50, [200, 210])):
        write_table(
            pd.DataFrame({"L": float(length), "pile_id": range(len(n)), "N": n}), res / f"L{length}" / "bank.parquet"
        )
        timing = pd.DataFrame({"steps": [1000.0] * len(n), "wall_s": [0.5] * len(n)})
        write_table(timing, bench / "timing" / "deposit" / f"L{length}_chunk0.parquet")
    for name in ("fig5.png", "fig4.png", "fig5.pdf"):
        (fig / name).write_bytes(name.encode())
    write_json(
        {"version": "9.9", "cpu": "Test CPU", "llvm_cpu": "testcpu", "cores": 2, "python": "3.11.7"},
        bench / "machine.json",
    )
    # two jobs: the first 10 s long ending at t = 1000, the last 30 s long ending at t = 1100
    for name, seconds, end in (("a.tsv", 10, 1000.0), ("b.tsv", 30, 1100.0)):
        (bench / name).write_text(f"s\th:m:s\n{seconds}\t0:00:{seconds}\n")
        os.utime(bench / name, (end, end))
    for p in (res / "summary.md", res / "paper_comparison.md", fig / "fig5.pdf"):
        os.utime(p, (1100.0, 1100.0))
    return root


def make_repo(root):
    (root / "docs").mkdir(parents=True)
    (root / "README.md").write_text(f"top\n{RESULTS[0]}\nold\n{RESULTS[1]}\nend\n")
    (root / "docs" / "reproduction.md").write_text(f"# R\n{BANK[0]}\nold\n{BANK[1]}\n")
    (root / "docs" / "beyond.md").write_text(f"# B\n{BEYOND[0]}\nold\n{BEYOND[1]}\n")
    (root / "docs" / "performance.md").write_text(f"# P\n{PERFORMANCE[0]}\nold\n{PERFORMANCE[1]}\n")
    (root / "docs" / "history.csv").write_text(
        "commit,date,cpu,measure,value,interval,command\n"
        "aaa1111,2026-01-01,CPU A,lammps_ratio,3.25,,x\n"
        "bbb2222,2026-01-02,CPU B,lammps_ratio,4.1,4.0-4.2 (22 runs),x\n"
        "bbb2222,2026-01-02,CPU B,default_study_wall_s,700,,x\n"
    )
    return root


def test_the_wall_time_runs_from_the_first_jobs_start_to_the_last_jobs_end(tmp_path):
    run = make_run(tmp_path / "run")
    seconds, end = wall_span(run / "benchmarks")
    assert seconds == pytest.approx(1100.0 - (1000.0 - 10.0))
    assert end.timestamp() == 1100.0
    # a job that ended after the default target's outputs (snakemake beyond, later) is not the run's
    (run / "benchmarks" / "later.tsv").write_text("s\n5\n")
    os.utime(run / "benchmarks" / "later.tsv", (5000.0, 5000.0))
    assert wall_span(run / "benchmarks", until=1100.0)[0] == pytest.approx(110.0)


def test_every_block_is_rewritten_with_one_provenance_line(tmp_path, capsys):
    run, repo = make_run(tmp_path / "run"), make_repo(tmp_path / "repo")
    # snakemake beyond, later in the same folder: one scenario job of 50 s ending at t = 2000
    (run / "scenarios" / "x" / "benchmarks").mkdir(parents=True)
    (run / "scenarios" / "x" / "benchmarks" / "y.tsv").write_text("s\n50\n")
    os.utime(run / "scenarios" / "x" / "benchmarks" / "y.tsv", (2000.0, 2000.0))
    assert cli.main(["readme", "--run", str(run), "--repo", str(repo), "--commit", "abc1234"]) == 0
    assert len(json.loads(capsys.readouterr().out)["written"]) == 6
    readme = (repo / "README.md").read_text()
    assert readme.startswith("top\n") and readme.endswith("end\n") and "old" not in readme
    block = block_of(readme, RESULTS)
    line = block.splitlines()[0]
    assert line == (
        "pilesim 9.9 at commit abc1234; Test CPU (testcpu by LLVM's name), 2 cores, Python 3.11.7; "
        "numerics portable; 1 min 50 s from the first job to the last; 1970-01-01."
    )
    # the README shows one row per claim and the tally; every part stays in results/paper_comparison.md
    assert "| 25 | 3 | 40 |" in block and "| N | 30 |" not in block
    assert "| 1 | N_L, the grains per pile (Sec. III) | **differs** (calibrated) | 25 | N_L | (3 ± 1) × 10 " in block
    assert "| 2 | w_c(∞) = 5.0 ± 0.1 (Sec. III, Fig. 5) | **agrees** |  | w_∞ of the joint fit | (5.0 ± 0.1)d " in block
    assert "| 4.9 [4.6, 5.2] | -0.50 |" in block and "1 predictions: 1 agrees." in block
    assert "`results/paper_comparison.md`" in block
    assert (repo / "docs" / "img" / "fig5.png").read_bytes() == b"fig5.png"
    bank = block_of((repo / "docs" / "reproduction.md").read_text(), BANK)
    assert bank.splitlines()[0] == line
    assert "| 25 | 3 | 44.0 ± 4.0 | 1 000 ± 0 | 0.5 ± 0.0 s |" in bank and "| 50 | 2 | 205.0 ± 7.1 |" in bank
    beyond = block_of((repo / "docs" / "beyond.md").read_text(), BEYOND)
    assert "### w_c" in beyond and "# Beyond" not in beyond
    assert "; 0 min 50 s for the scenarios run after the default study; " in beyond.splitlines()[0]
    # each measure at its most recent row of the history; one never measured says so
    perf = block_of((repo / "docs" / "performance.md").read_text(), PERFORMANCE)
    row = next(r for r in perf.splitlines() if "LAMMPS" in r)
    assert "| 4.1 (4.0-4.2 (22 runs)) | bbb2222, 2026-01-02, CPU B |" in row and "aaa1111" not in perf
    assert "| 700 |" in perf and "| not measured |" in perf


def test_a_run_that_is_not_finished_is_one_line_and_exit_2(tmp_path, capsys):
    repo = make_repo(tmp_path / "repo")
    assert cli.main(["readme", "--run", str(tmp_path / "empty"), "--repo", str(repo)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "summary.md" in err and "snakemake --cores 2" in err


def test_a_file_without_the_markers_is_refused():
    with pytest.raises(ValueError, match="no generated block"):
        replace_block("no markers", RESULTS, ["x"])


def _comparison(value_n, value_wc, verdict_wc):
    """Two claims as the comparison writes them: N_L (calibrated) and w_c(inf) (a prediction)."""
    return pd.DataFrame(
        {
            "claim": ["grains_per_pile", "critical_width_infinity"],
            "title": ["N_L, the grains per pile", "w_c(∞) = 5.0 ± 0.1"],
            "section": ["Sec. III", "Sec. III, Fig. 5"],
            "role": ["calibrated", "prediction"],
            "quantity": ["N_L", "w_∞ of the joint fit"],
            "L": [25.0, float("nan")],
            "paper_reads": ["(3 ± 1) × 10", "(5.0 ± 0.1)d"],
            "pilesim": [value_n, value_wc],
            "pilesim_lo": [value_n - 2, value_wc - 0.3],
            "pilesim_hi": [value_n + 2, value_wc + 0.3],
            "verdict": ["differs", verdict_wc],
            "z": [3.0, -0.5],
        }
    )


def _summary(w_c, ok, flag=None):
    return pd.DataFrame(
        {
            "L": ["25", "50", "inf"],
            "w_c": [2.0, w_c, 5.0],
            "w_c_lo": [1.8, w_c - 0.1, 4.7],
            "w_c_hi": [2.2, w_c + 0.1, 5.3],
            "peak_fit_ok": [True, ok, None],
            "peak_flag": [None, flag, None],
        }
    )


def test_the_two_protocols_stand_side_by_side_row_by_row(tmp_path):
    from pilesim.analysis.side_by_side import side_by_side_markdown

    table = side_by_side_markdown(
        {
            "default": (_comparison(40.0, 4.9, "agrees"), _summary(3.5, True)),
            "literal": (_comparison(49.0, 5.6, "differs").iloc[[1]], _summary(3.4, False, "peak not resolved: narrow")),
        }
    )
    lines = table.splitlines()
    assert (
        lines[0] == "| claim | L | what is measured | paper | default [interval] | part | literal [interval] | part |"
    )
    # a row the second protocol lacks says so; each claim's first row carries its verdict under each
    n_row = next(r for r in lines if "| N_L |" in r)
    assert "N_L, the grains per pile (default: **differs**; literal: **not run at this configuration**)" in n_row
    assert n_row.endswith("| 25 | N_L | (3 ± 1) × 10 | 40 [38, 42] | differs | — | not run |")
    wc = next(r for r in lines if "w_∞ of the joint fit" in r)
    assert (
        "(default: **agrees**; literal: **differs**)" in wc
        and "| 4.9 [4.6, 5.2] | agrees | 5.6 [5.3, 5.9] | differs |" in wc
    )
    # w_c(L) from each summary, as information; a flagged peak gives no value, and its flag is the part
    row = next(r for r in lines if "w_c(L): the centre" in r and "| 50 |" in r)
    assert "| 3.5 [3.4, 3.6] | information | — | peak not resolved: narrow |" in row
    assert not any("| inf |" in r for r in lines)
    # each protocol's tally counts its predictions only
    assert "default: 1 predictions: 1 agrees. N_L is calibrated (not a prediction): 0 of 1 sizes" in table
    assert "literal: 1 predictions: 1 differs. N_L is calibrated (not a prediction): 0 of 0 sizes" in table


def test_the_side_by_side_block_is_written_when_the_literal_scenario_has_run(tmp_path):
    from pilesim.generated import SIDE_BY_SIDE

    run, repo = make_run(tmp_path / "run"), make_repo(tmp_path / "repo")
    page = repo / "docs" / "reproduction.md"
    page.write_text(page.read_text() + f"\n{SIDE_BY_SIDE[0]}\nold\n{SIDE_BY_SIDE[1]}\n")
    _comparison(40.0, 4.9, "agrees").to_csv(run / "results" / "paper_comparison.csv", index=False)
    _summary(3.5, True).to_csv(run / "results" / "summary.csv", index=False)
    assert cli.main(["readme", "--run", str(run), "--repo", str(repo), "--commit", "abc1234"]) == 0
    assert "old" in block_of(page.read_text(), SIDE_BY_SIDE)  # no literal scenario: left as it was
    literal = run / "scenarios" / "literal" / "results"
    literal.mkdir(parents=True)
    _comparison(49.0, 5.6, "differs").to_csv(literal / "paper_comparison.csv", index=False)
    _summary(3.4, True).to_csv(literal / "summary.csv", index=False)
    assert cli.main(["readme", "--run", str(run), "--repo", str(repo), "--commit", "abc1234"]) == 0
    block = block_of(page.read_text(), SIDE_BY_SIDE)
    lines = [r for r in block.splitlines() if r]
    assert lines[0].startswith("pilesim 9.9 at commit abc1234;")
    assert (
        lines[1].startswith("The scenario `literal`, one of `snakemake beyond`'s: pilesim 9.9")
        and "| 25 | N_L | (3 ± 1) × 10 | 40 [38, 42] | differs | 49 [47, 51] | differs |" in block
    )
