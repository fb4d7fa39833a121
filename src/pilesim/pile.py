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
