"""Pile files: exact round trip, banks of many piles, clear errors, springs travel with the pile."""

import numpy as np
import pandas as pd
import pytest

from pilesim import PileFileError
from pilesim.deposition import deposit
from pilesim.io import read_bank, read_pile, write_bank
from pilesim.pile import Pile, restore


@pytest.fixture(scope="module")
def piles():
    return [deposit(15.0, seed=4, pile_id=k) for k in range(3)]


def test_round_trip_is_exact(piles, tmp_path):
    path = tmp_path / "one.parquet"
    write_bank([piles[0]], path)
    back = read_pile(path)
    assert back.grains.equals(piles[0].grains)
    assert back.contacts.reset_index(drop=True).equals(piles[0].contacts.reset_index(drop=True))
    assert back.meta == piles[0].meta


def test_a_bank_holds_many_piles(piles, tmp_path):
    path = tmp_path / "bank.parquet"
    write_bank(piles, path)
    back = read_bank(path)
    assert [p.pile_id for p in back] == [0, 1, 2]
    assert read_pile(path, pile_id=2).grains.equals(piles[2].grains)
    with pytest.raises(PileFileError, match="holds 3 piles"):
        read_pile(path)


def test_damaged_and_foreign_files_are_named(tmp_path, piles):
    bad = tmp_path / "damaged.parquet"
    good = tmp_path / "good.parquet"
    write_bank([piles[0]], good)
    bad.write_bytes(good.read_bytes()[:200])
    with pytest.raises(PileFileError, match="damaged.parquet"):
        read_bank(bad)
    foreign = tmp_path / "foreign.parquet"
    pd.DataFrame({"x": [1.0]}).to_parquet(foreign)
    with pytest.raises(PileFileError, match="foreign.parquet.*not a pilesim"):
        read_bank(foreign)


def test_writes_are_atomic(tmp_path, piles, monkeypatch):
    path = tmp_path / "bank.parquet"
    import pyarrow.parquet as pq

    def boom(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(pq, "write_table", boom)
    with pytest.raises(OSError):
        write_bank(piles, path)
    assert list(tmp_path.iterdir()) == []  # neither the file nor a temporary is left


def test_restored_pile_stays_at_rest_because_the_springs_travel_with_it(piles, tmp_path):
    path = tmp_path / "p.parquet"
    write_bank([piles[1]], path)
    pile = read_pile(path)
    sim = restore(pile)
    before = sim.positions
    sim.run(10.0)
    assert sim.n == pile.n
    assert np.max(np.abs(sim.positions - before)) < 1e-6
    # without its springs the same heap is not in equilibrium: it moves
    bare = Pile(pile.grains, pile.contacts.iloc[0:0], pile.meta)
    sim = restore(bare)
    sim.run(10.0)
    assert np.max(np.abs(sim.positions[: pile.n] - before[: sim.n]) if sim.n == pile.n else 1.0) > 1e-4
