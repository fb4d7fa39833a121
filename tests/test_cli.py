"""The command line speaks plainly: a user's mistake is one line naming the flag, exit 2; the
top-level API writes and reads a pile."""

import subprocess
import sys

import pytest

import pilesim
from pilesim import cli
from pilesim.deposition import deposit
from pilesim.io import write_bank


@pytest.fixture(scope="module")
def bank(tmp_path_factory):
    path = tmp_path_factory.mktemp("bank") / "chunk0.parquet"
    write_bank([deposit(10.0, seed=3, pile_id=k) for k in (4, 7)], path)
    return path


def one_line_error(capsys, argv) -> str:
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    return err


def test_a_bank_of_several_piles_without_pile_names_the_flag_and_the_ids(bank, capsys, tmp_path):
    err = one_line_error(capsys, ["export", str(bank), "-o", str(tmp_path / "x.dump")])
    assert "--pile" in err and "ids 4, 7" in err and not (tmp_path / "x.dump").exists()


def test_a_pile_that_is_not_there_names_the_flag_and_the_ids(bank, capsys, tmp_path):
    err = one_line_error(capsys, ["export", str(bank), "--pile", "5", "-o", str(tmp_path / "x.dump")])
    assert "--pile 5" in err and "4, 7" in err


def test_a_missing_file_is_one_line(capsys, tmp_path):
    err = one_line_error(capsys, ["export", str(tmp_path / "none.parquet"), "--pile", "0", "-o", "x.dump"])
    assert "none.parquet" in err


def test_a_named_pile_is_exported(bank, capsys, tmp_path):
    assert cli.main(["export", str(bank), "--pile", "7", "-o", str(tmp_path / "p.dump")]) == 0
    assert (tmp_path / "p.dump").stat().st_size > 0


def test_the_version_is_printed():
    out = subprocess.run([sys.executable, "-m", "pilesim", "--version"], capture_output=True, text=True, check=True)
    assert out.stdout == f"pilesim {pilesim.__version__}\n"


def test_a_pile_written_from_the_top_level_reads_back_the_same(tmp_path):
    pile = deposit(10.0, seed=5, pile_id=2)
    pilesim.write_pile(pile, tmp_path / "pile.parquet")
    back = pilesim.read_pile(tmp_path / "pile.parquet")
    assert back.pile_id == 2 and back.n == pile.n
    assert back.grains.equals(pile.grains) and back.contacts.equals(pile.contacts)
