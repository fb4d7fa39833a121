"""Pile: a recorded heap at static equilibrium -- grains, contact springs, metadata --
and its restoration as a Simulation.  The bank file format is in :mod:`pilesim.io`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from .params import Floor, Params
from .simulation import Simulation


@dataclass
class Pile:
    """A heap: ``grains`` (x, y, d), ``contacts`` (kind 'pair' i<j or 'floor' i with
    lattice site j, and the stored tangential ``spring``), ``meta`` (L, seed,
    parameters, protocol, steps, times, equilibrium figures)."""

    grains: pd.DataFrame
    contacts: pd.DataFrame
    meta: dict[str, Any] = field(default_factory=dict)
    #: what preparing it cost (wall time): not written into the bank, whose bytes stay the same on every run
    timing: dict[str, float] = field(default_factory=dict, compare=False)
    #: the arrays restore() needs, made once: a discharge restores its pile once per width
    _arrays: dict[str, np.ndarray] = field(default_factory=dict, init=False, compare=False, repr=False)

    @property
    def n(self) -> int:
        return len(self.grains)

    @property
    def length(self) -> float:
        return float(self.meta["L"])

    @property
    def pile_id(self) -> int:
        return int(self.meta.get("pile_id", 0))

    @property
    def params(self) -> Params:
        """The Params the pile was made with (the package defaults for a pile that does not say)."""
        return Params.from_dict(self.meta["params"]) if "params" in self.meta else Params()

    @classmethod
    def from_simulation(cls, sim, meta: dict[str, Any]) -> Pile:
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

    def arrays(self) -> dict[str, np.ndarray]:
        """Positions, diameters and the springs by kind as plain arrays (a pile is a record: its
        tables are never modified, so they are converted once)."""
        if not self._arrays:
            g, c = self.grains, self.contacts
            pair = (c["kind"] == "pair").to_numpy()
            floor = (c["kind"] == "floor").to_numpy()
            i, j, spring = c["i"].to_numpy(np.int64), c["j"].to_numpy(np.int64), c["spring"].to_numpy(np.float64)
            self._arrays.update(
                positions=np.column_stack((g["x"].to_numpy(np.float64), g["y"].to_numpy(np.float64))),
                diameters=g["d"].to_numpy(np.float64),
                pair_i=i[pair],
                pair_j=j[pair],
                pair_spring=spring[pair],
                floor_i=i[floor],
                floor_site=j[floor],
                floor_spring=spring[floor],
            )
        return self._arrays

    def pair_contacts(self) -> pd.DataFrame:
        return self.contacts[self.contacts["kind"] == "pair"]

    def floor_contacts(self) -> pd.DataFrame:
        return self.contacts[self.contacts["kind"] == "floor"]


def restore(pile: Pile, params=None, floor=None, *, name: str | None = None):
    """A Simulation holding ``pile`` at rest, with its contact springs loaded.

    ``params`` default to the pile's own; ``floor`` defaults to the intact floor
    of length L.  The bank pile itself is never modified.
    """
    if params is None:
        params = pile.params
    params = params.for_length(pile.length)  # stack force units made absolute for this L
    if floor is None:
        floor = Floor(pile.length)
    a = pile.arrays()
    sim = Simulation(
        a["positions"],
        a["diameters"],
        params=params,
        floor=floor,
        name=name or f"pile L={pile.length:g} id={pile.pile_id}",
    )
    if not params.friction:
        return sim  # without friction the springs are meaningless: none are loaded
    # springs on floor grains removed by the hole are gone with them
    keep = floor.present()[a["floor_site"]] == 1
    sim.set_springs(
        a["pair_i"], a["pair_j"], a["pair_spring"], a["floor_i"][keep], a["floor_site"][keep], a["floor_spring"][keep]
    )
    return sim
