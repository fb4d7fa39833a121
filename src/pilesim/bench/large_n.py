"""The engine at large N: what a grain-step costs as the pile grows past the paper's sizes.

At each L one pile of the default study's protocol is deposited (seed 2010, pile 0) and discharged
at a width near the joint fit's w_c(L), the bench scene's kind of run. Reported per L: the grains,
the discharge's cost per grain-step (wall over the steps times the grains each step moved), the
share of its wall in equilibrium checks, neighbour rebuilds per step, the force and neighbour
kernels' cost per grain on the final state, the cost per grain of writing the pile, the peak memory
of depositing and discharging it (NumPy's allocations, which hold every array of the state) and the
bank bytes per grain; each as a ratio to the first L. A stage whose cost grows faster than the grain
count shows as a ratio per grain that grows with L.

A size whose rain from y = L, under the default protocol, presses a contact past
``Params.max_overlap`` (a :class:`~pilesim.errors.StabilityError`; at L = 500 the first layers
strike at sqrt(2 g L) = 31.6) says so in its row (``default_rain_error``) and is measured on a pile
rained from y = 125, the paper's largest size, where the overlap limit was measured: the engine's
cost at that N, not a pile of the default protocol. If that rain stops too, the row says so and
holds no costs.

``python -m pilesim.bench --large-n [L ...]`` prints the JSON.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
import tracemalloc

from ..deposition import DepositionProtocol
from ..errors import StabilityError
from ..io import fixture_path, read_pile, write_pile
from ..params import Params
from .scene import cpu_model, forces_args, rebuild_args, repeat_forces, repeat_rebuild, timed_run
from .studies import grains_per_step

#: near the joint fit's w_c(L) of the default study of 0.7.0 (form (i): 3.83 at L = 75, 4.51 at 250,
#: 4.66 at 500), on the 0.25 grid
WIDTHS = {75.0: 4.0, 125.0: 4.25, 175.0: 4.5, 250.0: 4.5, 500.0: 4.75}
#: the release height of a size whose default rain stops on the overlap limit: the paper's largest L
FALLBACK_RELEASE = 125.0
#: the default study's protocol (config/config.yaml): the tensile force clipped, d uniform in 1 +- 0.0866
STUDY = {"clip_tensile": True, "diameter_min": 0.9134, "diameter_max": 1.0866}


def _kernel_costs(sim, reps: int = 20) -> tuple[float, float]:
    """(forces, neighbour rebuild) seconds per call on the state ``sim`` holds."""
    repeat_forces(1, *forces_args(sim))
    repeat_rebuild(1, *rebuild_args(sim))
    t0 = time.perf_counter()
    repeat_forces(reps, *forces_args(sim))
    forces = (time.perf_counter() - t0) / reps
    t0 = time.perf_counter()
    repeat_rebuild(reps, *rebuild_args(sim))
    return forces, (time.perf_counter() - t0) / reps


def one_size(length: float, w: float, seed: int = 2010, release_height: float | None = None) -> dict:
    """Deposit and discharge one pile at L (rained from ``release_height``, None: L); its costs and
    memory."""
    from ..deposition import deposit
    from ..discharge import discharge
    from ..equilibrium import equilibrium_figures

    params = Params(**STUDY)
    tracemalloc.start()
    t0 = time.perf_counter()
    protocol = DepositionProtocol(release_height=release_height)
    try:
        pile = deposit(float(length), seed, params, protocol, pile_id=0)
    except StabilityError:
        tracemalloc.stop()
        raise
    deposit_s = time.perf_counter() - t0
    checks, last = [], {}

    def record(sim, floor):
        t = time.perf_counter()
        equilibrium_figures(sim)
        checks.append((sim.steps_done, sim.n, time.perf_counter() - t))
        last["sim"] = sim

    t0 = time.perf_counter()
    result = discharge(pile, float(w), params, on_check=record)
    discharge_s = time.perf_counter() - t0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    sim = last["sim"]
    forces_s, rebuild_s = _kernel_costs(sim)
    moved = grains_per_step([c[0] for c in checks], [c[1] for c in checks])
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "pile.parquet")
        t0 = time.perf_counter()
        write_pile(pile, path)
        write_s = time.perf_counter() - t0
        bank_bytes = os.path.getsize(path)
    check_s = statistics.median(c[2] for c in checks[1:]) * (len(checks) - 1) if len(checks) > 1 else 0.0
    return {
        "L": float(length),
        "w": float(w),
        "grains": int(pile.n),
        "deposit_s": deposit_s,
        "deposit_s_per_grain": deposit_s / pile.n,
        "discharge_steps": int(result.steps),
        "grains_per_step": moved,
        "discharge_s": discharge_s,
        "ns_per_grain_step": 1e9 * discharge_s / (result.steps * moved),
        "check_share": check_s / discharge_s,
        "rebuilds_per_1000_steps": 1000.0 * sim.rebuilds / max(result.steps, 1),
        "forces_ns_per_grain": 1e9 * forces_s / sim.n,
        "rebuild_ns_per_grain": 1e9 * rebuild_s / sim.n,
        "write_us_per_grain": 1e6 * write_s / pile.n,
        "bank_bytes_per_grain": bank_bytes / pile.n,
        "peak_memory_MB": peak / 2**20,
        "peak_memory_bytes_per_grain": peak / pile.n,
        "avalanche_size": int(result.avalanche_size),
        "release_height": float(length if release_height is None else release_height),
        "deposit_peak_overlap": float(pile.meta["peak_overlap"]),
    }


RATIOS = (
    "ns_per_grain_step",
    "deposit_s_per_grain",
    "rebuilds_per_1000_steps",
    "forces_ns_per_grain",
    "rebuild_ns_per_grain",
    "write_us_per_grain",
    "peak_memory_bytes_per_grain",
)


def large_n(lengths=(75.0, 250.0, 500.0), widths=None, seed: int = 2010) -> dict:
    """One pile per L (:func:`one_size`), each row with its ratios to the first L's."""
    from ..deposition import deposit
    from ..discharge import discharge

    widths = {**WIDTHS, **(widths or {})}
    timed_run(read_pile(fixture_path()), Params(dt=1e-3), 10)  # compile first: the kernels, the rain,
    discharge(deposit(10.0, seed, Params(**STUDY), pile_id=0), 4.0)  # the relaxation and a discharge
    rows = []
    for length in lengths:
        w = widths.get(float(length), 4.5)
        try:
            rows.append(one_size(float(length), w, seed))
        except StabilityError as exc:  # the default rain at this L: measured from a lower release
            row = {"L": float(length), "w": float(w), "default_rain_error": str(exc)}
            try:
                row = one_size(float(length), w, seed, release_height=min(FALLBACK_RELEASE, float(length))) | row
            except StabilityError as again:
                row["fallback_rain_error"] = str(again)
            rows.append(row)
    first = rows[0]
    for r in rows:
        if "grains" in r and "grains" in first:
            r["ratio_to_first"] = {k: r[k] / first[k] if first[k] else float("nan") for k in RATIOS}
    return {"benchmark": "large_n", "rows": rows, "cpu": cpu_model(), "cpus": os.cpu_count()}
