"""Pile files: exact round trip, banks of many piles, clear errors, springs travel with the pile."""

import os
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from pilesim import PileFileError
from pilesim.deposition import deposit
from pilesim.io import read_bank, read_pile, write_bank, write_table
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
    from pathlib import Path

    def boom(self, data):
        with open(self, "wb") as fh:
            fh.write(data[:100])  # half written, then the disk fills
        raise OSError("disk full")

    monkeypatch.setattr(Path, "write_bytes", boom)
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


def test_a_pile_converted_once_is_restored_the_same_and_a_replaced_copy_converts_afresh(piles):
    import dataclasses

    pile = piles[1]
    first, again = restore(pile), restore(pile)  # the second restore reuses the arrays of the first
    assert np.array_equal(first.positions, again.positions)
    assert all(np.array_equal(a, b) for a, b in zip(first.contacts().values(), again.contacts().values()))
    # a copy with other springs does not inherit the cached arrays of the original
    stripped = dataclasses.replace(pile, contacts=pile.contacts.iloc[0:0])
    assert len(stripped.arrays()["pair_i"]) == 0 and len(pile.arrays()["pair_i"]) == len(pile.pair_contacts())


def test_outputs_respect_the_umask(tmp_path, piles):
    # a group reading results on a shared file system needs more than the 0600 of a temporary file
    import os

    old = os.umask(0o022)
    try:
        write_bank([piles[0]], tmp_path / "a.parquet")
        assert (tmp_path / "a.parquet").stat().st_mode & 0o777 == 0o644
        os.umask(0o002)
        write_bank([piles[0]], tmp_path / "b.parquet")
        assert (tmp_path / "b.parquet").stat().st_mode & 0o777 == 0o664
    finally:
        os.umask(old)


def _flips(data: bytes, rng, count: int):
    """``count`` copies of ``data``, each with one byte changed (XOR with a random non-zero mask)."""
    positions = rng.choice(len(data), size=min(count, len(data)), replace=False)
    for pos in positions:
        damaged = bytearray(data)
        damaged[pos] ^= int(rng.integers(1, 256))
        yield int(pos), bytes(damaged)


def test_every_single_byte_flip_in_a_bank_or_a_table_is_detected_on_read(tmp_path, piles):
    # about half of the single-bit flips in a bank's x/y pages used to read back as moved grains
    from pilesim.errors import DamagedFileError
    from pilesim.io import read_table, write_table

    rng = np.random.default_rng(2024)
    bank, table = tmp_path / "bank.parquet", tmp_path / "table.parquet"
    write_bank(piles[:2], bank)
    write_table(pd.DataFrame({"pile_id": [0, 1, 2], "centre_height": [0.1, 0.2, 0.0]}), table)
    for path, read in ((bank, read_bank), (table, read_table)):
        good = path.read_bytes()
        damaged_path = tmp_path / f"damaged_{path.name}"
        tried = 0
        # a random sample of the whole file, and every byte of the footer
        footer = range(max(len(good) - 400, 0), len(good))
        for _pos, data in list(_flips(good, rng, 300)) + [
            (p, good[:p] + bytes([good[p] ^ 0x5A]) + good[p + 1 :]) for p in footer
        ]:
            damaged_path.write_bytes(data)
            with pytest.raises(DamagedFileError, match=f"damaged_{path.name}.*[Dd]elete it and rerun"):
                read(damaged_path)
            tried += 1
        assert tried > 600
        damaged_path.write_bytes(good)
        read(damaged_path)  # the intact bytes read as before


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads through Linux's /proc")
def test_reading_a_table_or_a_bank_starts_no_native_thread(tmp_path, piles):
    """A worker thread still joinable when a short job exits aborts it (SIGABRT, "terminate called
    without an active exception"): the readers must decode on the calling thread only. Arrow's dataset
    scanner (``pq.read_table``, ``pd.read_parquet``) starts one even with ``use_threads=False``."""
    write_bank(piles, tmp_path / "bank.parquet")
    write_table(pd.DataFrame({"w": [1.0, 2.0], "name": ["a", "b"]}), tmp_path / "t.parquet")
    code = (
        "import os\n"
        "from pilesim.io import read_bank, read_table\n"
        "n = len(os.listdir('/proc/self/task'))\n"
        f"read_bank({str(tmp_path / 'bank.parquet')!r}); read_table({str(tmp_path / 't.parquet')!r})\n"
        "print(len(os.listdir('/proc/self/task')) - n)\n"
    )
    started = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert started.stdout.strip() == "0"
