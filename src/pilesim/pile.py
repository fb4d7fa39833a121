"""Pile: a recorded heap at static equilibrium -- grains, contact springs, metadata.

Parquet is the currency between workflow rules.  A bank file holds many piles,
one row per pile with list columns (exact float64 round trip), and carries a
format tag in its schema metadata so that a foreign file is recognised.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .errors import PileFileError

FORMAT_KEY = b"pilesim.format"
FORMAT_VALUE = b"pile-bank/1"

_SCHEMA = pa.schema(
    [
        ("pile_id", pa.int64()),
        ("meta", pa.string()),
        ("x", pa.list_(pa.float64())),
        ("y", pa.list_(pa.float64())),
        ("d", pa.list_(pa.float64())),
        ("pair_i", pa.list_(pa.int32())),
        ("pair_j", pa.list_(pa.int32())),
        ("pair_spring", pa.list_(pa.float64())),
        ("floor_i", pa.list_(pa.int32())),
        ("floor_site", pa.list_(pa.int32())),
        ("floor_spring", pa.list_(pa.float64())),
    ],
    metadata={FORMAT_KEY: FORMAT_VALUE},
)


@dataclass
class Pile:
    """A heap: ``grains`` (x, y, d), ``contacts`` (kind 'pair' i<j or 'floor' i with
    lattice site j, and the stored tangential ``spring``), ``meta`` (L, seed,
    parameters, protocol, steps, times, equilibrium figures)."""

    grains: pd.DataFrame
    contacts: pd.DataFrame
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def n(self) -> int:
        return len(self.grains)

    @property
    def length(self) -> float:
        return float(self.meta["L"])

    @property
    def pile_id(self) -> int:
        return int(self.meta.get("pile_id", 0))

    @classmethod
    def from_simulation(cls, sim, meta: dict[str, Any]) -> "Pile":
        pos = sim.positions
        grains = pd.DataFrame({"x": pos[:, 0], "y": pos[:, 1], "d": sim.diameters})
        c = sim.contacts()
        contacts = pd.DataFrame(
            {
                "kind": ["pair"] * len(c["pair_i"]) + ["floor"] * len(c["floor_i"]),
                "i": np.concatenate([c["pair_i"], c["floor_i"]]).astype(np.int64),
                "j": np.concatenate([c["pair_j"], c["floor_site"]]).astype(np.int64),
                "spring": np.concatenate([c["pair_spring"], c["floor_spring"]]),
            }
        )
        return cls(grains=grains, contacts=contacts, meta=dict(meta))

    def pair_contacts(self) -> pd.DataFrame:
        return self.contacts[self.contacts["kind"] == "pair"]

    def floor_contacts(self) -> pd.DataFrame:
        return self.contacts[self.contacts["kind"] == "floor"]

    # ---------------------------------------------------------------- parquet
    def _row(self) -> dict[str, Any]:
        pc, fc = self.pair_contacts(), self.floor_contacts()
        return {
            "pile_id": self.pile_id,
            "meta": json.dumps(self.meta, sort_keys=True),
            "x": self.grains["x"].to_numpy(np.float64),
            "y": self.grains["y"].to_numpy(np.float64),
            "d": self.grains["d"].to_numpy(np.float64),
            "pair_i": pc["i"].to_numpy(np.int32),
            "pair_j": pc["j"].to_numpy(np.int32),
            "pair_spring": pc["spring"].to_numpy(np.float64),
            "floor_i": fc["i"].to_numpy(np.int32),
            "floor_site": fc["j"].to_numpy(np.int32),
            "floor_spring": fc["spring"].to_numpy(np.float64),
        }

    @classmethod
    def _from_row(cls, row: dict[str, Any]) -> "Pile":
        grains = pd.DataFrame({k: np.asarray(row[k], dtype=np.float64) for k in ("x", "y", "d")})
        npair, nfloor = len(row["pair_i"]), len(row["floor_i"])
        contacts = pd.DataFrame(
            {
                "kind": ["pair"] * npair + ["floor"] * nfloor,
                "i": np.concatenate([np.asarray(row["pair_i"], np.int64), np.asarray(row["floor_i"], np.int64)]),
                "j": np.concatenate([np.asarray(row["pair_j"], np.int64), np.asarray(row["floor_site"], np.int64)]),
                "spring": np.concatenate([np.asarray(row["pair_spring"], np.float64), np.asarray(row["floor_spring"], np.float64)]),
            }
        )
        return cls(grains=grains, contacts=contacts, meta=json.loads(row["meta"]))

    def to_parquet(self, path: str | os.PathLike) -> None:
        write_bank([self], path)

    @classmethod
    def read_parquet(cls, path: str | os.PathLike, pile_id: int | None = None) -> "Pile":
        piles = read_bank(path)
        if pile_id is None:
            if len(piles) != 1:
                raise PileFileError(f"{path}: holds {len(piles)} piles; name one with pile_id")
            return piles[0]
        for p in piles:
            if p.pile_id == pile_id:
                return p
        raise PileFileError(f"{path}: no pile with id {pile_id}")


def atomic_write(path: str | os.PathLike, write) -> None:
    """Call ``write(tmp_path)`` then move the result into place: no half-written outputs."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_bank(piles: Iterable[Pile], path: str | os.PathLike) -> None:
    rows = [p._row() for p in piles]
    columns = {name: [r[name] for r in rows] for name in _SCHEMA.names}
    table = pa.Table.from_pydict(columns, schema=_SCHEMA)
    atomic_write(path, lambda tmp: pq.write_table(table, tmp, compression="zstd"))


def read_bank(path: str | os.PathLike) -> list[Pile]:
    try:
        table = pq.read_table(path)
    except FileNotFoundError:
        raise
    except Exception as exc:  # pyarrow raises several types for damaged files
        raise PileFileError(f"{path}: not a readable parquet file ({exc})") from exc
    metadata = table.schema.metadata or {}
    if metadata.get(FORMAT_KEY) != FORMAT_VALUE or set(_SCHEMA.names) - set(table.column_names):
        raise PileFileError(f"{path}: not a pilesim pile bank (format tag missing or columns differ)")
    return [Pile._from_row(row) for row in table.to_pylist()]


def restore(pile: Pile, params=None, floor=None, *, name: str | None = None):
    """A Simulation holding ``pile`` at rest, with its contact springs loaded.

    ``params`` default to the pile's own; ``floor`` defaults to the intact floor
    of length L.  The bank pile itself is never modified.
    """
    from .params import Floor, Params
    from .simulation import Simulation

    if params is None:
        params = Params.from_dict(pile.meta["params"]) if "params" in pile.meta else Params()
    if floor is None:
        floor = Floor(pile.length)
    g = pile.grains
    sim = Simulation(
        np.column_stack((g["x"].to_numpy(), g["y"].to_numpy())),
        g["d"].to_numpy(),
        params=params,
        floor=floor,
        name=name or f"pile L={pile.length:g} id={pile.pile_id}",
    )
    if not params.friction:
        return sim  # without friction the springs are meaningless: none are loaded
    pc, fc = pile.pair_contacts(), pile.floor_contacts()
    present = floor.present()
    keep = present[fc["j"].to_numpy(np.int64)] == 1 if len(fc) else np.zeros(0, dtype=bool)
    fc = fc[keep]  # springs on floor grains removed by the hole are gone with them
    sim.set_springs(pc["i"], pc["j"], pc["spring"], fc["i"], fc["j"], fc["spring"])
    return sim
