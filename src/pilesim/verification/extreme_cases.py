"""Extreme cases: each with its expectation, what was observed, and whether it passed."""

from __future__ import annotations

import numpy as np
import pandas as pd

from ..deposition import DepositionProtocol, deposit
from ..discharge import discharge
from ..equilibrium import EquilibriumCriteria, relax
from ..errors import StabilityError
from ..params import Floor, Params
from ..simulation import Simulation
from .scenes import MASS_D1


def extreme_cases(length: float = 15.0, seed: int = 3) -> pd.DataFrame:
    rows = []

    def case(name, expectation, fn):
        try:
            observed, ok = fn()
        except Exception as exc:  # an unexpected exception is a failed case, reported as such
            observed, ok = f"{type(exc).__name__}: {exc}"[:160], False
        rows.append({"case": name, "expectation": expectation, "observed": observed, "pass": bool(ok)})

    small = DepositionProtocol(min_layers=8, max_layers=20)
    pile = deposit(length, seed, protocol=small)
    h0 = discharge(pile, 0.0).centre_height

    def w0():
        r = discharge(pile, 0.0)
        return f"s={r.avalanche_size}, h={r.centre_height:.4f} (bank {h0:.4f})", r.avalanche_size == 0 and abs(
            r.centre_height - h0
        ) < 1e-6

    def wide():
        r = discharge(pile, length + 1)
        return (
            f"s+sides={r.avalanche_size + r.side_losses} of {pile.n}, h={r.centre_height}",
            r.avalanche_size + r.side_losses == pile.n and r.centre_height == 0.0,
        )

    def narrow():
        r = discharge(pile, 0.9)
        return f"s={r.avalanche_size}", r.avalanche_size == 0

    def short_floor():
        p = deposit(4.0, seed, protocol=small)
        r = discharge(p, 1.0)
        # every grain is accounted for: out through the hole, over a side, or still on the floor
        kept = len(r.grains)
        return (
            f"N={p.n}, s={r.avalanche_size}, sides={r.side_losses}, kept={kept}, h={r.centre_height:.3f}",
            p.n > 0 and r.avalanche_size + r.side_losses + kept == p.n and r.stopped_by == "equilibrium",
        )

    def empty():
        p = deposit(0.05, seed, protocol=DepositionProtocol(min_layers=3, max_layers=5))
        r = discharge(p, 0.03)
        return f"N={p.n}, s={r.avalanche_size}, h={r.centre_height}", p.n == 0 and r.avalanche_size == 0

    # a tiny heap's N is one chaotic drain (3 to 18 grains at L = 12 for the same settings): friction's
    # effect on N is judged on the mean of REPLICAS piles, not on one
    replicas = 8

    def mean_n(params):
        piles = [deposit(length, seed + k, params, small) for k in range(replicas)]
        return float(np.mean([p.n for p in piles])), piles[0]

    base_n, _ = mean_n(Params())

    def frictionless():
        n, p = mean_n(Params(mu=0.0))
        r = discharge(p, 2.0, Params(mu=0.0))
        return (
            f"mean N={n:.1f} (with friction {base_n:.1f}), s={r.avalanche_size}",
            n < base_n and r.stopped_by == "equilibrium",
        )

    def sticky():
        n, p = mean_n(Params(mu=10.0))
        r = discharge(p, 2.0, Params(mu=10.0))
        return (
            f"mean N={n:.1f} (mu=0.9: {base_n:.1f}), s={r.avalanche_size}",
            n >= base_n * 0.8 and r.stopped_by == "equilibrium",
        )

    def no_tangential_spring():
        n, _ = mean_n(Params(kt=0.0))
        return f"mean N={n:.1f}", n < base_n

    def monodisperse():
        p = deposit(length, seed, Params(diameter_min=1.0, diameter_max=1.0), small)
        return f"N={p.n}, all d=1: {bool(np.all(p.grains['d'] == 1.0))}", bool(np.all(p.grains["d"] == 1.0)) and p.n > 0

    def single():
        sim = Simulation([[0.3, 3.0]], [1.0], floor=Floor(5.0))
        reached, _ = relax(sim, EquilibriumCriteria())
        return f"rests at y={sim.positions[0, 1]:.4f}, floor Fy={sim.floor_force()[1]:.6f}", reached and abs(
            sim.floor_force()[1] + MASS_D1
        ) < 1e-5

    def overlapped():
        try:
            Simulation([[0.0, 0.6], [0.4, 0.6]], [1.0, 1.0], floor=Floor(5.0), name="overlapped start")
        except StabilityError as exc:
            return f"StabilityError: {str(exc)[:70]}...", "overlapped start" in str(exc)
        return "accepted", False

    def mild_overlap():
        sim = Simulation([[0.0, 0.6], [0.9, 0.6]], [1.0, 1.0], floor=Floor(5.0))
        sim.run(20.0)
        return f"pushed apart to gap {sim.positions[1, 0] - sim.positions[0, 0]:.3f}", sim.positions[
            1, 0
        ] - sim.positions[0, 0] >= 0.99

    def bad_inputs():
        errors = 0
        for bad in (-1.0, float("nan"), float("inf")):
            for fn in (lambda bad=bad: discharge(pile, bad), lambda bad=bad: deposit(bad, 1)):
                try:
                    fn()
                except ValueError:
                    errors += 1
        return f"{errors}/6 ValueError", errors == 6

    case("w = 0", "s = 0 and h unchanged", w0)
    case("w >= L", "every grain leaves, h = 0", wide)
    case("w < d_min (0.9)", "s = 0: no grain fits the gap", narrow)
    case("L = 4 (<= 5)", "a tiny heap, the discharge ends in equilibrium", short_floor)
    case("L = 0.05 (one floor grain)", "an empty pile, handled downstream", empty)
    case("mu = 0", "a smaller pile, nothing fails", frictionless)
    case("mu = 10", "a pile at least as large, nothing fails", sticky)
    case("kt = 0", "no tangential spring: a smaller pile", no_tangential_spring)
    case("monodisperse d = 1", "runs, all diameters 1", monodisperse)
    case("single grain", "rests in a groove, floor carries its weight", single)
    case("heavy initial overlap (0.6 d)", "StabilityError naming the scene", overlapped)
    case("mild initial overlap (0.1 d)", "pushed apart, no error", mild_overlap)
    case("negative / non-finite w, L", "ValueError", bad_inputs)
    return pd.DataFrame(rows)
