"""How much of a deposition sleeping grains could skip: the bound, measured before anything is built.

A DEM code that sleeps grains (Box2D's islands, the "freezing" of LIGGGHTS and MercuryDPM-style
codes) stops integrating a grain that has been still for a while and stops recomputing its
contacts with other sleeping grains, and wakes it when something touches it or its load changes.
What that can save is bounded by the share of the grain-steps spent on grains that are still: a
grain whose speed and spin (as a surface speed, |omega| d/2) are below ``speed`` and whose net force
and torque have changed by less than ``force`` (in units of its weight, and of its weight times
its radius) since the last sample, at every sample of the last ``rest_samples`` (the time it must
be still before it may sleep).

The piles are the study's own (the same seeds and protocol as the bank): the deposition runs
unchanged, and the sampler reads the state every ``sample_steps`` steps without touching it, so a
pile's N is the bank's. The grain-steps of an interval between two samples count as asleep for
the grains still over that whole interval; a stage's bound on the speed-up is total / (total -
asleep) (the force kernel's cost is about proportional to the grain-steps it integrates, and the
contacts of a sleeping grain with an awake one are still computed, so the true saving is below it).
"""

from __future__ import annotations

import itertools
import time
from contextlib import contextmanager

import numpy as np
import pandas as pd

from .. import deposition
from ..deposition import DepositionProtocol, deposit
from ..params import Params
from ..simulation import Simulation


class _Sampler:
    """Still-grain counts of one pile, per stage (the rain, then the relaxation: told apart by their
    own time steps) and per (speed, force) threshold."""

    def __init__(self, speeds, forces, rest_samples: int, sample_steps: int):
        self.thresholds = list(itertools.product(speeds, forces))
        self.rest_samples, self.sample_steps = rest_samples, sample_steps
        self.previous = None  # (ids, fx, fy, tq, still-streak per threshold) at the last sample
        self.stage_dt: list[float] = []
        self.totals: dict[int, float] = {}
        self.asleep: dict[tuple[int, int], float] = {}

    def sample(self, sim: Simulation, steps: int) -> None:
        grains = sim.kernel_state[0]
        n = sim.n
        ids = grains.ids[:n].copy()
        fx, fy, tq = grains.fx[:n].copy(), grains.fy[:n].copy(), grains.tq[:n].copy()
        m, d = grains.m[:n], grains.d[:n]
        speed = np.hypot(grains.vx[:n], grains.vy[:n])
        spin = np.abs(grains.om[:n]) * 0.5 * d
        if not self.stage_dt or sim.dt != self.stage_dt[-1]:
            self.stage_dt.append(sim.dt)
        stage = len(self.stage_dt) - 1
        self.totals[stage] = self.totals.get(stage, 0.0) + float(n) * steps
        streaks = np.zeros((len(self.thresholds), n), dtype=np.int64)
        if self.previous is not None and self.previous[0].size and n:
            p_ids, p_fx, p_fy, p_tq, p_streaks = self.previous
            # each grain's row at the last sample (grains leave and arrive: match them by id)
            known, k = np.zeros(n, dtype=bool), np.zeros(n, dtype=np.int64)
            if p_ids.size:
                order = np.argsort(p_ids)
                where = np.minimum(np.searchsorted(p_ids[order], ids), p_ids.size - 1)
                k = order[where]
                known = p_ids[k] == ids
            weight = m * sim.params.gravity
            df = np.where(known, np.hypot(fx - p_fx[k], fy - p_fy[k]) / weight, np.inf)
            dtq = np.where(known, np.abs(tq - p_tq[k]) / (weight * 0.5 * d), np.inf)
            for t, (v_max, f_max) in enumerate(self.thresholds):
                still = (speed < v_max) & (spin < v_max) & (df < f_max) & (dtq < f_max)
                streaks[t] = np.where(still, np.where(known, p_streaks[t][k], 0) + 1, 0)
                asleep = int(np.count_nonzero(streaks[t] > self.rest_samples))
                self.asleep[(stage, t)] = self.asleep.get((stage, t), 0.0) + float(asleep) * steps
        self.previous = (ids, fx, fy, tq, streaks)


@contextmanager
def _sampled(sampler: _Sampler):
    """The deposition's Simulation, stepping in slices of ``sample_steps`` with a sample after each:
    the same steps (Simulation.step advances step by step however it is sliced), so the same pile."""

    class SampledSimulation(Simulation):
        def step(self, n: int = 1) -> None:
            while n > 0:
                left = sampler.sample_steps - self._since_sample
                k = min(n, left)
                Simulation.step(self, k)
                n -= k
                self._since_sample += k
                if self._since_sample == sampler.sample_steps:
                    sampler.sample(self, sampler.sample_steps)
                    self._since_sample = 0

    SampledSimulation._since_sample = 0
    original = deposition.Simulation
    deposition.Simulation = SampledSimulation
    try:
        yield
    finally:
        deposition.Simulation = original


def sleep_bound(
    params: Params | dict | None = None,
    protocol: DepositionProtocol | dict | None = None,
    *,
    lengths=(25.0, 50.0, 75.0, 100.0, 125.0),
    piles=(2, 2, 1, 1, 1),
    speeds=(1e-2, 1e-3, 1e-4),
    forces=(1e-2, 1e-3),
    rest_samples: int = 2,
    sample_steps: int = 200,
    seed: int = 2010,
) -> pd.DataFrame:
    """One row per (L, stage, speed, force): grain-steps in all and still, the still share, the
    stage's bound on the speed-up, and the whole deposition's (both stages) on the same row."""
    params = Params.from_dict(params) if isinstance(params, dict) else (params or Params())
    protocol = DepositionProtocol.from_dict(protocol) if isinstance(protocol, dict) else protocol
    if len(piles) != len(lengths) or any(int(count) < 1 for count in piles):
        raise ValueError(f"sleep_bound needs one pile count of at least 1 per L, got piles={piles!r} for L={lengths!r}")
    rows = []
    for length, count in zip(lengths, piles):
        totals, asleep, names, walls, grains = {}, {}, None, [], []
        for pile_id in range(int(count)):
            sampler = _Sampler(speeds, forces, rest_samples, sample_steps)
            t0 = time.perf_counter()
            with _sampled(sampler):
                pile = deposit(float(length), seed, params, protocol, pile_id=pile_id)
            walls.append(time.perf_counter() - t0)
            grains.append(pile.n)
            names = ["rain", "relaxation"][: len(sampler.stage_dt)]
            for stage in range(len(names)):
                totals[stage] = totals.get(stage, 0.0) + sampler.totals.get(stage, 0.0)
                for t in range(len(sampler.thresholds)):
                    asleep[(stage, t)] = asleep.get((stage, t), 0.0) + sampler.asleep.get((stage, t), 0.0)
        all_steps = sum(totals.values())
        for t, (v_max, f_max) in enumerate(sampler.thresholds):
            all_asleep = sum(asleep.get((s, t), 0.0) for s in range(len(names)))
            for stage, name in enumerate(names):
                share = asleep.get((stage, t), 0.0) / totals[stage] if totals[stage] else 0.0
                rows.append(
                    {
                        "L": float(length),
                        "piles": int(count),
                        "N": float(np.mean(grains)),
                        "stage": name,
                        "speed": v_max,
                        "force": f_max,
                        "rest_samples": rest_samples,
                        "grain_steps": totals[stage],
                        "still_grain_steps": asleep.get((stage, t), 0.0),
                        "still_share": share,
                        "stage_bound": 1.0 / (1.0 - share) if share < 1 else np.inf,
                        "stage_share_of_deposition": totals[stage] / all_steps,
                        "deposition_bound": all_steps / (all_steps - all_asleep) if all_asleep < all_steps else np.inf,
                        "wall_s_per_pile": float(np.mean(walls)),
                    }
                )
    return pd.DataFrame(rows)
