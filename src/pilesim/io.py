"""Every file pilesim reads or writes: atomic writes, tables, JSON, text, and
the bank format.

Writes are atomic: a file appears complete under its final name or not at
all (a temporary file beside it is moved into place).  Parquet tables are the
currency between workflow rules.  A bank file holds many piles, one row per
pile with list columns (an exact float64 round trip), and carries a format tag
in its schema metadata so that a foreign file is recognised.

Every parquet file pilesim writes is sealed: the SHA-256 of its bytes is
stored in its own footer (key ``pilesim.sha256``, computed with that value
zeroed), and every read checks it first.  A change to any byte -- data, page
header, footer, the digest itself -- is refused with :class:`DamagedFileError`
before anything is parsed, so damaged data is never read as data.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from collections.abc import Callable, Iterable
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from .errors import DamagedFileError, PileFileError
from .pile import Pile

PathLike = str | os.PathLike

BANK_FORMAT_KEY = b"pilesim.format"
BANK_FORMAT = b"pile-bank/1"

_BANK_SCHEMA = pa.schema(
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
    metadata={BANK_FORMAT_KEY: BANK_FORMAT},
)


BENCH_FIXTURE = "bench_pile_L75.parquet"


def fixture_path() -> str:
    """The standard benchmark scene's pile (package data): an L = 75 bank pile, ``deposit(75, seed=1)``
    with every stage at ``Params.dt_safety`` (the steps of commit 6d577fb; kept so that benchmarks
    compare across commits on the same 588 grains)."""
    return str(resources.files("pilesim") / "data" / BENCH_FIXTURE)


def paper_values_path() -> str:
    """What the paper reports, with its citation (package data): the reference of the comparison."""
    return str(resources.files("pilesim") / "data" / "paper_values.yaml")


def read_yaml(path: str) -> dict:
    import yaml

    with open(path, encoding="utf-8") as fh:
        return yaml.safe_load(fh)


# ---------------------------------------------------------------------- atomic writes
def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: PathLike, write: Callable[[str], Any], suffix: str = ".tmp") -> None:
    """Call ``write(tmp_path)``, then move the result into place: no half-written outputs.

    The file gets the permissions a plain ``open(path, "w")`` would give
    (0666 less the umask), not the 0600 of a temporary file."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # ``suffix``: for writers that choose the format by the file name (Pillow, ffmpeg)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_text(text: str, path: PathLike) -> None:
    atomic_write(path, lambda tmp: Path(tmp).write_text(text))


def write_json(obj, path: PathLike) -> None:
    write_text(json.dumps(obj, indent=2, sort_keys=True) + "\n", path)


def read_json(path: PathLike):
    with open(path) as fh:
        return json.load(fh)


def write_csv(df: pd.DataFrame, path: PathLike) -> None:
    """A CSV with six significant digits: what the verification and summary tables show."""
    atomic_write(path, lambda tmp: df.to_csv(tmp, index=False, float_format="%.6g"))


# ---------------------------------------------------------------------- sealed parquet
CHECKSUM_KEY = b"pilesim.sha256"
_UNSEALED = b"0" * 64


def _digest_at(data: bytes) -> int:
    """Offset of the 64 hex digits stored under CHECKSUM_KEY (-1: none).

    In the footer's Thrift compact encoding the key is followed by the value's
    field header and its length (one byte each for a 64-byte value)."""
    k = data.rfind(CHECKSUM_KEY)
    return -1 if k < 0 else k + len(CHECKSUM_KEY) + 2


def _digest(data: bytes, at: int) -> bytes:
    return hashlib.sha256(data[:at] + _UNSEALED + data[at + 64 :]).hexdigest().encode()


def sealed_parquet(table: pa.Table) -> bytes:
    """The parquet bytes of ``table`` (zstd) with their own checksum in the footer."""
    sink = pa.BufferOutputStream()
    with pq.ParquetWriter(sink, table.schema, compression="zstd") as writer:
        writer.write_table(table)
        writer.add_key_value_metadata({CHECKSUM_KEY: _UNSEALED})
    data = sink.getvalue().to_pybytes()
    at = _digest_at(data)
    if at < 0 or data[at : at + 64] != _UNSEALED:  # the encoding assumed by _digest_at
        raise RuntimeError("pilesim could not place the checksum in the parquet footer")
    return data[:at] + _digest(data, at) + data[at + 64 :]


def verified_bytes(path: PathLike) -> bytes:
    """The bytes of a sealed parquet file, after checking them against their checksum."""
    data = Path(path).read_bytes()
    at = _digest_at(data)
    if at < 0 or at + 64 > len(data):
        why = "no pilesim checksum: damaged, or not a pilesim file"
    elif data[at : at + 64] != _digest(data, at):
        why = "its bytes do not match the checksum written with it"
    else:
        return data
    raise DamagedFileError(f"{path}: {why}. Delete it and rerun the workflow, which rebuilds it.")


def _write_sealed(table: pa.Table, path: PathLike) -> None:
    data = sealed_parquet(table)
    atomic_write(path, lambda tmp: Path(tmp).write_bytes(data))


# ---------------------------------------------------------------------- tables
def write_table(df: pd.DataFrame, path: PathLike) -> None:
    """A DataFrame as a sealed parquet table (index dropped)."""
    _write_sealed(pa.Table.from_pandas(df, preserve_index=False, nthreads=1), path)


#: ``pq.read_table`` and ``pd.read_parquet`` go through Arrow's dataset scanner, which starts a
#: native worker thread even with ``use_threads=False``; a short job's interpreter can exit while it is
#: still joinable and abort with "terminate called without an active exception" (apache/arrow#34314,
#: #39862; seen in the workflow tests even after the scanner's own threads were turned off). A sealed
#: file is already in memory: the plain single-file reader decodes it on the calling thread only.
def _arrow_table(data: bytes) -> pa.Table:
    return pq.ParquetFile(pa.BufferReader(data)).read(use_threads=False)


def read_table(path: PathLike) -> pd.DataFrame:
    """A table written by :func:`write_table`, checked against its checksum first."""
    return _arrow_table(verified_bytes(path)).to_pandas(use_threads=False)


def read_tables(paths: Iterable[PathLike]) -> pd.DataFrame:
    """The parquet tables at ``paths``, one after the other."""
    return pd.concat([read_table(p) for p in paths], ignore_index=True)


def read_csv_tables(paths: Iterable[PathLike], text_column: str) -> pd.DataFrame:
    """The CSV tables at ``paths`` (a study's per-L tables), one after the other; ``text_column``'s empty
    strings, which CSV reads back as NaN, are empty strings again."""
    table = pd.concat([pd.read_csv(p, keep_default_na=True) for p in paths], ignore_index=True)
    table[text_column] = table[text_column].fillna("").astype(str)
    return table


# ---------------------------------------------------------------------- the bank format
def _bank_row(pile: Pile) -> dict[str, Any]:
    a = pile.arrays()
    return {
        "pile_id": pile.pile_id,
        "meta": json.dumps(pile.meta, sort_keys=True),
        "x": a["positions"][:, 0].copy(),
        "y": a["positions"][:, 1].copy(),
        "d": a["diameters"],
        "pair_i": a["pair_i"].astype(np.int32),
        "pair_j": a["pair_j"].astype(np.int32),
        "pair_spring": a["pair_spring"],
        "floor_i": a["floor_i"].astype(np.int32),
        "floor_site": a["floor_site"].astype(np.int32),
        "floor_spring": a["floor_spring"],
    }


def _pile_of_row(row: dict[str, Any]) -> Pile:
    grains = pd.DataFrame({k: np.asarray(row[k], dtype=np.float64) for k in ("x", "y", "d")})
    npair, nfloor = len(row["pair_i"]), len(row["floor_i"])
    contacts = pd.DataFrame(
        {
            "kind": ["pair"] * npair + ["floor"] * nfloor,
            "i": np.concatenate([np.asarray(row["pair_i"], np.int64), np.asarray(row["floor_i"], np.int64)]),
            "j": np.concatenate([np.asarray(row["pair_j"], np.int64), np.asarray(row["floor_site"], np.int64)]),
            "spring": np.concatenate(
                [np.asarray(row["pair_spring"], np.float64), np.asarray(row["floor_spring"], np.float64)]
            ),
        }
    )
    return Pile(grains=grains, contacts=contacts, meta=json.loads(row["meta"]))


def write_bank(piles: Iterable[Pile], path: PathLike) -> None:
    """A bank file: one row per pile."""
    rows = [_bank_row(p) for p in piles]
    columns = {name: [r[name] for r in rows] for name in _BANK_SCHEMA.names}
    _write_sealed(pa.Table.from_pydict(columns, schema=_BANK_SCHEMA), path)


def read_bank(path: PathLike) -> list[Pile]:
    """Every pile of a bank file; DamagedFileError for a damaged file, PileFileError for a foreign one."""
    data = verified_bytes(path)
    try:
        table = _arrow_table(data)
    except Exception as exc:  # pyarrow raises several types for damaged files
        raise PileFileError(f"{path}: not a readable parquet file ({exc})") from exc
    metadata = table.schema.metadata or {}
    if metadata.get(BANK_FORMAT_KEY) != BANK_FORMAT or set(_BANK_SCHEMA.names) - set(table.column_names):
        raise PileFileError(f"{path}: not a pilesim pile bank (format tag missing or columns differ)")
    return [_pile_of_row(row) for row in table.to_pylist()]


def write_pile(pile: Pile, path: PathLike) -> None:
    """One pile as a bank file of its own (checksummed, written atomically); :func:`read_pile` reads it."""
    write_bank([pile], path)


def read_pile(path: PathLike, pile_id: int | None = None, name: str = "pile_id") -> Pile:
    """The pile ``pile_id`` of a bank file (None: the file must hold exactly one).  ``name`` is what
    the caller calls the choice (the command line's ``--pile``), for the message that asks for it."""
    piles = read_bank(path)
    shown = [str(p.pile_id) for p in piles[:20]]
    ids = ", ".join(shown) + (f", ... ({len(piles)} in all)" if len(piles) > 20 else "")
    if pile_id is None:
        if len(piles) != 1:
            raise PileFileError(f"{path}: holds {len(piles)} piles (ids {ids}); name one with {name}")
        return piles[0]
    for p in piles:
        if p.pile_id == pile_id:
            return p
    raise PileFileError(f"{path}: no pile with {name} {pile_id} (it holds {ids})")
