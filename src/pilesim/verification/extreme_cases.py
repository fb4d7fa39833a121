"""Extreme cases: each with its expectation, what was observed, and whether it passed."""

from __future__ import annotations

import functools

import numpy as np
import pandas as pd

from ..deposition import DepositionProtocol, deposit
from ..discharge import discharge
from ..equilibrium import EquilibriumCriteria, relax
from ..errors import StabilityError
from ..params import Floor, Params
from ..simulation import Simulation
from .scenes import MASS_D1


class _Scene:
    """What the cases share: a small pile at L (its bank height h0), and the mean N over REPLICAS piles
    with the default physics (made once, when a case first asks)."""

    # a tiny heap's N is one chaotic drain (3 to 18 grains at L = 12 for the same settings): friction's
    # effect on N is judged on the mean of REPLICAS piles, not on one
    REPLICAS = 8

    def __init__(self, length: float, seed: int) -> None:
        self.length, self.seed = length, seed
        self.small = DepositionProtocol(min_layers=8, max_layers=20)
        self.pile = deposit(length, seed, protocol=self.small)
        self.h0 = discharge(self.pile, 0.0).centre_height

    def mean_n(self, params):
        piles = [deposit(self.length, self.seed + k, params, self.small) for k in range(self.REPLICAS)]
        return float(np.mean([p.n for p in piles])), piles[0]

    @functools.cached_property
    def base_n(self) -> float:
        return self.mean_n(Params())[0]


def _w0(c: _Scene) -> tuple[str, bool]:
    r = discharge(c.pile, 0.0)
    return f"s={r.avalanche_size}, h={r.centre_height:.4f} (bank {c.h0:.4f})", r.avalanche_size == 0 and abs(
        r.centre_height - c.h0
    ) < 1e-6


def _wide(c: _Scene) -> tuple[str, bool]:
    r = discharge(c.pile, c.length + 1)
    return (
        f"s+sides={r.avalanche_size + r.side_losses} of {c.pile.n}, h={r.centre_height}",
        r.avalanche_size + r.side_losses == c.pile.n and r.centre_height == 0.0,
    )


def _narrow(c: _Scene) -> tuple[str, bool]:
    r = discharge(c.pile, 0.9)
    return f"s={r.avalanche_size}", r.avalanche_size == 0


def _short_floor(c: _Scene) -> tuple[str, bool]:
    p = deposit(4.0, c.seed, protocol=c.small)
    r = discharge(p, 1.0)
    # every grain is accounted for: out through the hole, over a side, or still on the floor
    kept = len(r.grains)
    return (
        f"N={p.n}, s={r.avalanche_size}, sides={r.side_losses}, kept={kept}, h={r.centre_height:.3f}",
        p.n > 0 and r.avalanche_size + r.side_losses + kept == p.n and r.stopped_by == "equilibrium",
    )


def _empty(c: _Scene) -> tuple[str, bool]:
    p = deposit(0.05, c.seed, protocol=DepositionProtocol(min_layers=3, max_layers=5))
    r = discharge(p, 0.03)
    return f"N={p.n}, s={r.avalanche_size}, h={r.centre_height}", p.n == 0 and r.avalanche_size == 0


def _frictionless(c: _Scene) -> tuple[str, bool]:
    n, p = c.mean_n(Params(mu=0.0))
    r = discharge(p, 2.0, Params(mu=0.0))
    return (
        f"mean N={n:.1f} (with friction {c.base_n:.1f}), s={r.avalanche_size}",
        n < c.base_n and r.stopped_by == "equilibrium",
    )


def _sticky(c: _Scene) -> tuple[str, bool]:
    n, p = c.mean_n(Params(mu=10.0))
    r = discharge(p, 2.0, Params(mu=10.0))
    return (
        f"mean N={n:.1f} (mu=0.9: {c.base_n:.1f}), s={r.avalanche_size}",
        n >= c.base_n * 0.8 and r.stopped_by == "equilibrium",
    )


def _no_tangential_spring(c: _Scene) -> tuple[str, bool]:
    n, _ = c.mean_n(Params(kt=0.0))
    return f"mean N={n:.1f}", n < c.base_n


def _monodisperse(c: _Scene) -> tuple[str, bool]:
    p = deposit(c.length, c.seed, Params(diameter_min=1.0, diameter_max=1.0), c.small)
    return f"N={p.n}, all d=1: {bool(np.all(p.grains['d'] == 1.0))}", bool(np.all(p.grains["d"] == 1.0)) and p.n > 0


def _single(c: _Scene) -> tuple[str, bool]:
    sim = Simulation([[0.3, 3.0]], [1.0], floor=Floor(5.0))
    reached, _ = relax(sim, EquilibriumCriteria())
    return f"rests at y={sim.positions[0, 1]:.4f}, floor Fy={sim.floor_force()[1]:.6f}", reached and abs(
        sim.floor_force()[1] + MASS_D1
    ) < 1e-5


def _overlapped(c: _Scene) -> tuple[str, bool]:
    try:
        Simulation([[0.0, 0.6], [0.4, 0.6]], [1.0, 1.0], floor=Floor(5.0), name="overlapped start")
    except StabilityError as exc:
        return f"StabilityError: {str(exc)[:70]}...", "overlapped start" in str(exc)
    return "accepted", False


def _mild_overlap(c: _Scene) -> tuple[str, bool]:
    sim = Simulation([[0.0, 0.6], [0.9, 0.6]], [1.0, 1.0], floor=Floor(5.0))
    sim.run(20.0)
    return f"pushed apart to gap {sim.positions[1, 0] - sim.positions[0, 0]:.3f}", sim.positions[1, 0] - sim.positions[
        0, 0
    ] >= 0.99


def _bad_inputs(c: _Scene) -> tuple[str, bool]:
    errors = 0
    for bad in (-1.0, float("nan"), float("inf")):
        for fn in (lambda bad=bad: discharge(c.pile, bad), lambda bad=bad: deposit(bad, 1)):
            try:
                fn()
            except ValueError:
                errors += 1
    return f"{errors}/6 ValueError", errors == 6


#: (case, expectation, the case's run: (what was observed, whether it meets the expectation))
CASES = (
    ("w = 0", "s = 0 and h unchanged", _w0),
    ("w >= L", "every grain leaves, h = 0", _wide),
    ("w < d_min (0.9)", "s = 0: no grain fits the gap", _narrow),
    ("L = 4 (<= 5)", "a tiny heap, the discharge ends in equilibrium", _short_floor),
    ("L = 0.05 (one floor grain)", "an empty pile, handled downstream", _empty),
    ("mu = 0", "a smaller pile, nothing fails", _frictionless),
    ("mu = 10", "a pile at least as large, nothing fails", _sticky),
    ("kt = 0", "no tangential spring: a smaller pile", _no_tangential_spring),
    ("monodisperse d = 1", "runs, all diameters 1", _monodisperse),
    ("single grain", "rests in a groove, floor carries its weight", _single),
    ("heavy initial overlap (0.6 d)", "StabilityError naming the scene", _overlapped),
    ("mild initial overlap (0.1 d)", "pushed apart, no error", _mild_overlap),
    ("negative / non-finite w, L", "ValueError", _bad_inputs),
)


def extreme_cases(length: float = 15.0, seed: int = 3) -> pd.DataFrame:
    """Every case of :data:`CASES` on one small pile at L: an unexpected exception is a failed case,
    reported as such."""
    scene = _Scene(length, seed)
    rows = []
    for name, expectation, run in CASES:
        try:
            observed, ok = run(scene)
        except Exception as exc:
            observed, ok = f"{type(exc).__name__}: {exc}"[:160], False
        rows.append({"case": name, "expectation": expectation, "observed": observed, "pass": bool(ok)})
    return pd.DataFrame(rows)
