"""Preparing a pile (docs/model.md, "Preparing a pile"): layered rain, its stop rule,
relaxation to static equilibrium.

Grains in free fall touch nothing and their motion is exact, so a released
grain is only inserted into the simulation when it comes within reach of the
heap, at its exact free-fall position and velocity (``simulate_free_fall``
switches this off, for the test that it changes nothing).
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from .equilibrium import EquilibriumCriteria, protocol_from_dict, relax
from .params import Floor, Params, check_stage_dt_safety
from .pile import Pile
from .simulation import Simulation


@dataclass(frozen=True)
class DepositionProtocol:
    """The rain and its stop rule.

    ``grains_per_layer`` None: ceil(L / 2), the fewest grains of mean diameter 1 that cover half
    the floor (:func:`layer_grains`); ``layer_interval`` None: 1/f = sqrt(2 d_max / g), one d_max
    of fall from rest; ``release_height`` None: L (docs/model.md).  A layer is never released less
    than one d_max above the top of the heap (every grain not in free fall), nor lower than the layer
    before it, so that the layers in flight are spaced by 1/f itself: only a floor a few grains long
    ever meets the rule, and there the release rises with the heap.
    Raining stops when the mean heap count of the last ``stationary_window`` layers differs from
    that of the window before by at most ``stationary_tolerance`` (relative), after at least
    ``min_layers``; ``max_layers`` caps the rain (None: 4 L layers).  The rain's step runs on
    until every released grain has landed, so that every impact of the rain happens at it.
    ``insert_margin``: a falling grain is inserted when its bottom comes within
    this distance of the heap top; the simulation runs from event to event
    (a release, a grain coming within reach) in slices of at most
    ``insert_interval``, so that the heap top it is judged against stays fresh.
    ``relax_dt_safety``: the time step of the relaxation after the rain, as a fraction of the
    stability bound (None: ``Params.dt_safety``). The relaxation is a slow drain over the sides and
    a settling, like a discharge. The same rains relaxed at 0.04 ... 0.32 (results/verification/dt_relaxation.csv,
    and a second sample with seed 1): at L = 25 and 50 (32 piles) N, <h>/L and sigma_h/L of the
    bank agree with the 0.04 reference at every step; the few piles of L = 75 flag one height
    observable at every step, 0.08 included (a fluctuation of the reference), and N too at 0.32.
    Hence 0.24: 1.6x cheaper piles than at 0.08. Not 0.32, though the bank study passes it: with
    the rain at 0.16 the pair moved w_c(50) by z = +5.2 against every stage at 0.04 (seed 2010,
    32 piles), and the relaxation at 0.32 alone by z = +2.8 (docs/performance.md): a bank whose
    N and h agree can clog differently, so the study now discharges its banks as well.
    ``rain_dt_safety``: the rain's own step, likewise (None: ``Params.dt_safety``). Its study rains
    independent piles at 0.04 ... 0.32, each relaxed at 0.24 (results/verification/dt_rain.csv; 32,
    32 and 6 piles at L = 25, 50, 75): N, <h>/L and sigma_h/L agree with the 0.04 reference at 0.08
    and 0.12; at 0.16 N at L = 75 is flagged (z = -2.8; the reference's 582 against 547-560 at every
    coarser step), at 0.24 three observables. Hence 0.12, the largest step with every observable
    clean at it and below: 12-17 % cheaper piles than at 0.08 (0.16 with the relaxation at 0.32
    was tried and failed; see ``relax_dt_safety``).
    """

    grains_per_layer: int | None = None
    layer_interval: float | None = None
    release_height: float | None = None
    stationary_window: int = 10
    stationary_tolerance: float = 0.02
    min_layers: int = 20
    max_layers: int | None = None
    insert_margin: float = 2.0
    insert_interval: float = 0.25
    simulate_free_fall: bool = False
    relax_dt_safety: float | None = 0.24
    rain_dt_safety: float | None = 0.12
    equilibrium: EquilibriumCriteria = field(default_factory=EquilibriumCriteria)

    def __post_init__(self) -> None:
        if self.stationary_window < 1 or self.min_layers < 1:
            raise ValueError("DepositionProtocol.stationary_window and min_layers must be >= 1")
        if not (self.stationary_tolerance >= 0 and math.isfinite(self.stationary_tolerance)):
            raise ValueError("DepositionProtocol.stationary_tolerance must be a finite number >= 0")
        for name in ("layer_interval", "release_height"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise ValueError(f"DepositionProtocol.{name} must be > 0")
        if self.grains_per_layer is not None and self.grains_per_layer < 1:
            raise ValueError("DepositionProtocol.grains_per_layer must be >= 1")
        if not (self.insert_margin >= 0 and self.insert_interval > 0):
            raise ValueError("DepositionProtocol.insert_margin must be >= 0 and insert_interval > 0")
        check_stage_dt_safety("DepositionProtocol.relax_dt_safety", self.relax_dt_safety)
        check_stage_dt_safety("DepositionProtocol.rain_dt_safety", self.rain_dt_safety)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    @classmethod
    def from_dict(cls, values: dict) -> DepositionProtocol:
        return protocol_from_dict(cls, values)


def default_layer_interval(params: Params) -> float:
    """1/f = sqrt(2 d_max / g): the time a grain needs to fall one d_max from rest (docs/model.md)."""
    return math.sqrt(2.0 * params.diameter_max / params.gravity)


def layer_grains(length: float) -> int:
    """Grains per layer: ceil(L / 2), the fewest grains of mean diameter 1 that cover half the floor
    (the paper: "cover half of the substrate length"); one rule at odd and even L alike."""
    return max(1, int(math.ceil(0.5 * float(length) - 1e-9)))


def check_index(name: str, value) -> int:
    """A seed or pile id: an integer >= 0 (1.5, True, None and -1 are refused, not rounded)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{name} must be an integer >= 0, got {value!r}")
    return int(value)


def pile_rng(seed: int, length: float, pile_id: int) -> np.random.Generator:
    """The random stream of pile ``pile_id`` at length L: a function of (seed, L, id) only."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(round(length * 1000)), int(pile_id)]))


def draw_layer(
    rng: np.random.Generator, length: float, count: int, d_min: float, d_max: float
) -> tuple[np.ndarray, np.ndarray]:
    """``count`` diameters uniform in [d_min, d_max] at random non-overlapping x in [-L/2, L/2]."""
    xs: list[float] = []
    ds: list[float] = []
    tries = 0
    while len(xs) < count and tries < 1000 * count:
        tries += 1
        d = rng.uniform(d_min, d_max)
        x = rng.uniform(-0.5 * length, 0.5 * length)
        if all(abs(x - xo) >= 0.5 * (d + do) for xo, do in zip(xs, ds)):
            xs.append(x)
            ds.append(d)
    return np.asarray(xs), np.asarray(ds)


def heap_count(sim: Simulation) -> int:
    """Grains of the heap: every grain not in exact free fall (nothing ever pushed it sideways or spun it)."""
    return sim.landed_figures()[0]


def deposit(
    length: float,
    seed: int,
    params: Params | None = None,
    protocol: DepositionProtocol | None = None,
    *,
    pile_id: int = 0,
) -> Pile:
    """Rain a pile on a floor of length L and relax it to static equilibrium."""
    if isinstance(length, bool) or not isinstance(length, (int, float)) or not math.isfinite(length) or length <= 0:
        raise ValueError(f"L must be a finite number > 0, got {length!r}")
    seed = check_index("seed", seed)
    pile_id = check_index("pile_id", pile_id)
    params = params or Params()
    protocol = protocol or DepositionProtocol()
    if params.gravity <= 0:
        raise ValueError(
            f"deposit needs gravity > 0 to rain grains onto the floor, got Params.gravity = {params.gravity!r}"
        )
    wall0 = time.perf_counter()
    per_layer = protocol.grains_per_layer or layer_grains(length)
    sim = Simulation(
        np.zeros((0, 2)),
        np.zeros(0),
        params=params.for_length(length),  # stack force units made absolute for this L
        floor=Floor(length),
        name=f"deposit L={length:g} seed={seed} pile={pile_id}",
        capacity=4 * per_layer,
    )
    base = sim.dt  # Params.dt_safety of the bound, or the explicit Params.dt (which every stage keeps)
    _stage_step(sim, params, base, protocol.rain_dt_safety)
    rained = rain(sim, pile_rng(seed, length, pile_id), float(length), per_layer, params, protocol)
    rain_steps, rain_time, rain_dt = sim.steps_done, sim.time, sim.dt
    _stage_step(sim, params, base, protocol.relax_dt_safety)
    reached, figures = relax(sim, protocol.equilibrium)
    if not reached:
        warnings.warn(
            f"deposit L={length:g} seed={seed} pile={pile_id}: no static equilibrium within "
            f"{protocol.equilibrium.max_time:g} time units; recorded with equilibrium=false",
            RuntimeWarning,
            stacklevel=2,
        )
    meta = {
        "L": float(length),
        "seed": int(seed),
        "pile_id": int(pile_id),
        "params": params.to_dict(),
        "protocol": protocol.to_dict(),
        "layers": rained["layers"],
        "rain_layers": rained["rain_layers"],
        "grains_per_layer": per_layer,
        "rain_stop": rained["stop_reason"],
        "heap_counts": rained["counts"],
        "rain_steps": int(rain_steps),
        "rain_time": float(rain_time),
        "steps": int(sim.steps_done),
        "time": float(sim.time),
        "dt": float(sim.dt),
        "rain_dt": float(rain_dt),
        "equilibrium": bool(reached),
        "equilibrium_figures": figures,
        "left_over_sides": sim.left_over_sides,
        "n": sim.n,
        "free_fall_steps_skipped": float(rained["skipped"]),
        "peak_overlap": sim.peak_overlap,
        "grain_steps": sim.grain_steps,
    }
    pile = Pile.from_simulation(sim, meta)
    pile.timing["wall_s"] = time.perf_counter() - wall0
    return pile


def rain(sim: Simulation, rng, length: float, per_layer: int, params: Params, protocol: DepositionProtocol) -> dict:
    """The rain on ``sim``: a layer of ``per_layer`` grains every layer interval, released at the
    release height (never less than d_max above the heap, nor above the centres of the layer before
    while it is in flight) and inserted when its free fall reaches the
    heap, until the heap's count is stationary (or ``max_layers``) and every released grain has
    landed.  Returns the layers, the record of each (``rain_layers``: release time, release height,
    grains), the heap counts, why it stopped and the grain-steps of free fall not simulated."""
    g = params.gravity
    interval = protocol.layer_interval or default_layer_interval(params)
    height = protocol.release_height or float(length)
    max_layers = protocol.max_layers or int(math.ceil(4 * length))
    pending = _Pending()
    skipped = [0.0]  # grain-steps of free fall not simulated
    counts: list[int] = []
    record: dict[str, list] = {"time": [], "release_height": [], "grains": []}
    layers = 0
    raining = True
    stop_reason = "max_layers"
    while raining or pending.size:
        if raining and layers * interval <= sim.time + 1e-12:
            if layers > 0:
                counts.append(heap_count(sim))
                if layers >= protocol.min_layers and _stationary(counts, protocol):
                    raining, stop_reason = False, "stationary"
                    continue
            if layers >= max_layers:
                raining = False
                continue
            x, d = draw_layer(rng, length, per_layer, params.diameter_min, params.diameter_max)
            # layers in flight released no lower than the one before are spaced by 1/f; only the heap
            # can reach up to the release height (on a floor a few grains long)
            release = max(height, _heap_top(sim) + params.diameter_max, *record["release_height"][-1:])
            if record["time"]:
                # a rain faster than 1/f (the pile-count study's rain_double_rate) would release a
                # layer onto the one before, still in flight: clear its centres by d_max.  At 1/f it
                # has fallen exactly d_max, so this never binds (the tolerance absorbs the rounding)
                fallen = 0.5 * g * (layers * interval - record["time"][-1]) ** 2
                in_flight = record["release_height"][-1] - fallen + params.diameter_max
                if in_flight > release + 1e-9 * params.diameter_max:
                    release = in_flight
            pending.add(np.full(x.size, layers * interval), x, d, np.full(x.size, release))
            for key, value in zip(record, (layers * interval, release, int(x.size))):
                record[key].append(value)
            layers += 1
            continue
        _insert_due(sim, pending, g, protocol, skipped)
        horizon = sim.time + protocol.insert_interval
        if raining:
            horizon = min(horizon, layers * interval)
        horizon = min(horizon, _next_due(sim, pending, g, protocol))
        sim.run(max(horizon - sim.time, sim.dt))
    _land_everything(sim, height, g, protocol.insert_interval)
    return {
        "layers": layers,
        "rain_layers": record,
        "counts": counts,
        "stop_reason": stop_reason,
        "skipped": skipped[0],
    }


def _land_everything(sim: Simulation, height: float, g: float, interval: float) -> None:
    """Run the rain's step until no grain is in free fall: the last layers' impacts belong to the rain.
    A grain in free fall lands or leaves below the floor within the time of a fall from the top."""
    bound = sim.time + 2.0 * math.sqrt(2.0 * (max(height, _heap_top(sim)) + 10.0) / g) + interval
    while heap_count(sim) < sim.n and sim.time < bound:
        sim.run(interval)


def _stage_step(sim: Simulation, params: Params, base: float, dt_safety: float | None) -> None:
    """Give the stage its own step, ``dt_safety`` of the bound (None, or an explicit Params.dt: the base step)."""
    step = base if dt_safety is None or params.dt is not None else base * dt_safety / params.dt_safety
    if step != sim.dt:
        sim.set_time_step(step)


def _stationary(counts: list[int], protocol: DepositionProtocol) -> bool:
    w = protocol.stationary_window
    if len(counts) < 2 * w:
        return False
    last = float(np.mean(counts[-w:]))
    before = float(np.mean(counts[-2 * w : -w]))
    return abs(last - before) <= protocol.stationary_tolerance * max(last, 1.0)


class _Pending:
    """Released grains not yet inserted: release time, x, diameter, release height."""

    def __init__(self) -> None:
        self.t = np.zeros(0)
        self.x = np.zeros(0)
        self.d = np.zeros(0)
        self.h = np.zeros(0)

    @property
    def size(self) -> int:
        return self.t.size

    def add(self, t, x, d, h) -> None:
        self.t, self.x = np.concatenate([self.t, t]), np.concatenate([self.x, x])
        self.d, self.h = np.concatenate([self.d, d]), np.concatenate([self.h, h])

    def take(self, mask):
        out = self.x[mask], self.d[mask]
        keep = ~mask
        self.t, self.x, self.d, self.h = self.t[keep], self.x[keep], self.d[keep], self.h[keep]
        return out


def _heap_top(sim: Simulation) -> float:
    """Top of the highest grain that is not in free fall (the floor's top if none)."""
    count, top = sim.landed_figures()
    return top if count else 0.05


def _reach_times(sim: Simulation, pending: _Pending, g: float, protocol: DepositionProtocol) -> np.ndarray:
    """When each pending grain's bottom comes within ``insert_margin`` of the heap top (exact free fall)."""
    if protocol.simulate_free_fall:
        return pending.t.copy()
    drop = pending.h - 0.5 * pending.d - (_heap_top(sim) + protocol.insert_margin)
    return pending.t + np.sqrt(2.0 * np.maximum(drop, 0.0) / g)


def _next_due(sim: Simulation, pending: _Pending, g: float, protocol: DepositionProtocol) -> float:
    return float(np.min(_reach_times(sim, pending, g, protocol))) if pending.size else np.inf


def _insert_due(sim: Simulation, pending: _Pending, g: float, protocol: DepositionProtocol, skipped: list) -> None:
    """Insert the released grains that have come within reach of the heap, at their exact free-fall state."""
    if pending.size == 0:
        return
    now = sim.time + 1e-12
    due = (pending.t <= now) & (_reach_times(sim, pending, g, protocol) <= now)
    if np.any(due):
        tau = sim.time - pending.t[due]
        y, vy = pending.h[due] - 0.5 * g * tau * tau, -g * tau
        skipped[0] += float(np.sum(tau)) / sim.dt
        x, d = pending.take(due)
        sim.add_grains(np.column_stack((x, y)), d, np.column_stack((np.zeros(y.size), vy)))
