"""Discharge (docs/model.md, "Discharge"): open the hole in a copy of a bank pile,
run to static equilibrium, measure what the figures need."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from .arch import blocking_arch
from .equilibrium import (
    EquilibriumCriteria,
    at_rest_near_centre,
    equilibrium_figures,
    is_static,
    protocol_from_dict,
    relax,
)
from .params import HOLE_EDGES, Floor, Params, check_stage_dt_safety
from .pile import Pile, restore

#: Discharges stop on looser thresholds than the bank piles: a grain in flight
#: feels its whole weight (>= 0.8), far above 1e-3, so the flow has stopped;
#: measured on L = 50 and 75 piles for w = 1..7, s is identical and h agrees
#: to 1e-3 with thresholds ten to a hundred times stricter, at 25 % less cost.
DISCHARGE_EQUILIBRIUM = EquilibriumCriteria(
    force_tolerance=1e-3,
    kinetic_tolerance=1e-8,
    weight_tolerance=1e-3,
    check_interval=0.5,
    confirmations=2,
    max_time=1500.0,
)


@dataclass(frozen=True)
class DischargeProtocol:
    """How a discharge is run and judged: ``equilibrium`` thresholds and cap;
    ``detect_arch``: look for the blocking arch in the final state (its grains
    and span go into every discharge row).  On by default, in the library as in
    the workflow: it costs one graph search on the final contacts, within the
    noise of a discharge's run time (README, "Arch statistics")."""

    equilibrium: EquilibriumCriteria = field(default_factory=lambda: DISCHARGE_EQUILIBRIUM)
    detect_arch: bool = True
    #: "static": stop when the whole heap is at static equilibrium; "answer": when the grains within
    #: w/2 + ``answer_margin`` of the centre are at rest (results/verification/stop_rule.csv: on 390
    #: discharges at L = 25 ... 125, a margin of 5 keeps every s and every h within 1e-3 for 1.8 % of
    #: the steps; 3 let one late flank avalanche at L = 125 through unseen)
    stop: str = "static"
    answer_margin: float = 5.0
    #: the discharge's own time step as a fraction of the stability bound (None: the step of the
    #: Params in use, i.e. the bank's). The bank's rain sets the piles' structure (the spread of
    #: their heights moves with its step: results/verification/dt_observables.csv); a discharge
    #: only needs its own observables right. One bank discharged at 0.04 ... 0.32 (32/32/6 piles
    #: at L = 25/50/75, results/verification/dt_discharge.csv), and two more samples (seed 1:
    #: 32/32/8; seed 7: 32/48/12): 0.32 is the largest step measured, and in all three it is
    #: consistent with the 0.04 reference (paired; no more single 95 % flags than chance gives,
    #: none at family-wise 95 %), 3.4-3.5x cheaper than 0.08. Above it the margin is thin: at 0.48
    #: 5 of 32 discharges at L = 100 and 125 never came to rest; at 0.40 all did
    dt_safety: float | None = 0.32
    #: how the hole is cut (:class:`Floor`): "exact", its border disks moved so that the free gap is
    #: w; "lattice", whole floor sites removed only (0.3.0 and before: a gap within 0.1 of w)
    hole_edges: str = "exact"

    def __post_init__(self) -> None:
        if self.stop not in ("static", "answer"):
            raise ValueError(f"DischargeProtocol.stop must be 'static' or 'answer', got {self.stop!r}")
        if not (math.isfinite(self.answer_margin) and self.answer_margin >= 0):
            raise ValueError(
                f"DischargeProtocol.answer_margin must be a finite number >= 0, got {self.answer_margin!r}"
            )
        check_stage_dt_safety("DischargeProtocol.dt_safety", self.dt_safety)
        if self.hole_edges not in HOLE_EDGES:
            raise ValueError(f"DischargeProtocol.hole_edges must be one of {HOLE_EDGES}, got {self.hole_edges!r}")

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: dict) -> DischargeProtocol:
        return protocol_from_dict(cls, values)


@dataclass
class DischargeResult:
    """One realisation.  ``avalanche_size`` s: grains out through the hole;
    ``side_losses``: grains out over the open sides; ``centre_height`` h: top
    of the highest grain crossing the line x = 0 (0 if none);
    ``stopped_by``: 'equilibrium' or 'cap'; ``arch``: pile grain indices of
    the blocking arch (left to right) or None; ``grains``: the final grains
    (``grain`` is the index in the bank pile); ``wall_s``: its wall time (not
    part of :meth:`row`); ``hole_gap``: the hole as built (:attr:`Floor.gap`)."""

    length: float
    hole_width: float
    pile_id: int
    avalanche_size: int
    side_losses: int
    centre_height: float
    steps: int
    duration: float
    stopped_by: str
    arch: np.ndarray | None
    grains: pd.DataFrame
    wall_s: float
    hole_gap: float = float("nan")

    @property
    def arch_span(self) -> float:
        """Horizontal extent of the blocking arch, outer edge to outer edge (NaN without one)."""
        if self.arch is None or len(self.arch) == 0:
            return float("nan")
        g = self.grains.set_index("grain").loc[np.asarray(self.arch)]
        r = 0.5 * g["d"].to_numpy()
        return float(np.max(g["x"].to_numpy() + r) - np.min(g["x"].to_numpy() - r))

    @property
    def centre_height_over_length(self) -> float:
        return self.centre_height / self.length

    def row(self) -> dict:
        """The tidy table row of this realisation."""
        return {
            "pile_id": self.pile_id,
            "L": self.length,
            "w": self.hole_width,
            "hole_gap": self.hole_gap,
            "avalanche_size": self.avalanche_size,
            "side_losses": self.side_losses,
            "centre_height": self.centre_height,
            "centre_height_over_L": self.centre_height_over_length,
            "remaining": len(self.grains),
            "arch_size": 0 if self.arch is None else len(self.arch),
            "arch_span": self.arch_span,
            "steps": self.steps,
            "duration": self.duration,
            "stopped_by": self.stopped_by,
        }

    def timing_row(self) -> dict:
        """What this realisation cost: kept apart from :meth:`row`, so that the
        scientific tables are the same bytes on every run."""
        return {
            "pile_id": self.pile_id,
            "L": self.length,
            "w": self.hole_width,
            "steps": self.steps,
            "wall_s": self.wall_s,
        }


def centre_height(x, y, d) -> float:
    """Height of the heap on the line x = 0: the highest point where a grain crosses it."""
    x, y, r = np.asarray(x), np.asarray(y), 0.5 * np.asarray(d)
    on_line = np.abs(x) < r
    if not on_line.any():
        return 0.0
    return float(np.max(y[on_line] + np.sqrt(r[on_line] ** 2 - x[on_line] ** 2)))


def grain_steps_at(checks) -> np.ndarray:
    """The work done by each of a run's checks ``(steps_done, grains)`` (the start first): the grain-steps
    (steps times the grains present over them, which the CPU follows) from the start to each check.
    Grains leave between two checks; the count at the earlier one is charged, as an upper bound."""
    steps = np.array([c[0] for c in checks], float)
    grains = np.array([c[1] for c in checks], float)
    return np.concatenate(([0.0], np.cumsum(np.diff(steps) * grains[:-1])))


def _check_width(w) -> float:
    if isinstance(w, bool) or not isinstance(w, (int, float, np.floating, np.integer)) or not math.isfinite(w) or w < 0:
        raise ValueError(f"outlet width w must be a finite number >= 0, got {w!r}")
    return float(w)


def discharge_params(pile: Pile, params: Params | None, protocol: DischargeProtocol) -> Params:
    """The Params a discharge runs with: ``params`` (None: the pile's own), with the protocol's
    dt_safety if it sets one (an explicit ``Params.dt`` still wins, as everywhere)."""
    return (pile.params if params is None else params).at_dt_safety(protocol.dt_safety)


def discharge(
    pile: Pile,
    w: float,
    params: Params | None = None,
    protocol: DischargeProtocol | None = None,
    *,
    on_check: Callable | None = None,
) -> DischargeResult:
    """Open a hole of width ``w`` at x = 0 under a fresh copy of ``pile`` and run to equilibrium.

    ``on_check(sim, floor)`` is called at the start and at every equilibrium check (frames for
    a movie); without it nothing is recorded and nothing costs more."""
    if not isinstance(pile, Pile):
        raise TypeError(f"pile must be a pilesim.Pile (from deposit or a bank file), got {type(pile).__name__}")
    w = _check_width(w)
    protocol = protocol or DischargeProtocol()
    wall0 = time.perf_counter()
    floor = Floor(pile.length, hole_width=w, hole_edges=protocol.hole_edges)
    params = discharge_params(pile, params, protocol)
    sim = restore(pile, params, floor, name=f"discharge L={pile.length:g} pile={pile.pile_id} w={w:g}")
    hook = None
    if on_check is not None:
        on_check(sim, floor)

        def hook(s):
            on_check(s, floor)

    test = None
    if protocol.stop == "answer":
        half, crit = 0.5 * w + protocol.answer_margin, protocol.equilibrium

        def test(s):
            # the neighbourhood's per-grain test can be stricter than the heap's mean one: whichever
            # holds first, so the answer rule never runs longer than the strict rule
            return at_rest_near_centre(s, half, crit) or is_static(equilibrium_figures(s), crit)

    reached, _ = relax(sim, protocol.equilibrium, hook, test)
    pos = sim.positions
    d = sim.diameters
    ids = sim.ids
    arch = None
    if protocol.detect_arch and w > 0 and sim.n:
        c = sim.contacts()
        local = blocking_arch(
            pos[:, 0], pos[:, 1], c["pair_i"], c["pair_j"], c["floor_i"], floor.site_x()[c["floor_site"]], w
        )
        arch = None if local is None else ids[local]
    grains = pd.DataFrame({"grain": ids, "x": pos[:, 0], "y": pos[:, 1], "d": d})
    return DischargeResult(
        length=pile.length,
        hole_width=w,
        pile_id=pile.pile_id,
        avalanche_size=sim.left_through_hole,
        side_losses=sim.left_over_sides,
        centre_height=centre_height(pos[:, 0], pos[:, 1], d),
        steps=sim.steps_done,
        duration=sim.time,
        stopped_by="equilibrium" if reached else "cap",
        arch=arch,
        grains=grains,
        wall_s=time.perf_counter() - wall0,
        hole_gap=floor.gap,
    )
