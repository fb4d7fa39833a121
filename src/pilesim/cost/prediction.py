"""The prediction: core-hours, wall time on P cores, the critical path, data volume and the chunking
advice of a configuration, from a :class:`Calibration`."""

from __future__ import annotations

import math

import numpy as np

from ..config import chunk_size_for, pile_chunks, piles_for, width_grid, widths_at_length
from .calibration import Calibration


def width_phases(config: dict, cal: Calibration, length: float) -> tuple[list[float], list[float]]:
    """The widths a configuration discharges at L, in the workflow's two phases: its coarse grid, and
    (with widths.refine) the widths its refinement would add after the checkpoint around the
    calibration run's sigma_h peak at the nearest calibrated L (the coarse point nearest to that peak
    standing for the coarse maximum); none without a refinement."""
    from ..analysis.refinement import refined_widths

    widths = widths_at_length(config["widths"], length)
    grid = width_grid(widths)
    refine = widths.get("refine")
    if not refine or not cal.peak_widths:
        return grid, []
    nearest = min(cal.peak_widths, key=lambda x: abs(x - length))
    top = min(grid, key=lambda w: abs(w - cal.peak_widths[nearest]))
    marker = [1.0 if w == top else 0.0 for w in grid]
    lo, hi = float(widths["min"]), float(widths["max"])
    _, added = refined_widths(grid, marker, lo, hi, float(refine["step"]), float(refine["half_width"]))
    return grid, sorted(added)


def deposit_chunk_seconds(cal: Calibration, length: float, size: int) -> float:
    """Wall time of one deposition job of ``size`` piles at L, its start-up included."""
    return size * cal.deposit_per_pile(length) + cal.overhead


def discharge_chunk_seconds(cal: Calibration, length: float, size: int, widths: list[float]) -> list[float]:
    """Wall time of one discharge job of ``size`` piles at L per width, its start-up included."""
    return [size * cal.discharge_per_pile(length, w) + cal.overhead for w in widths]


def group_seconds(chunk_seconds: list[float], group_size: int | None) -> float:
    """Wall time of one cluster job of discharge chunks, from the chunks of one bank chunk (one per
    width of a phase).  ``group_size`` None: the SLURM profile's groups, one bank chunk's chunks run one
    after another; an integer N: at most N chunks, each of the costliest (an upper bound; 1 without
    groups)."""
    if not chunk_seconds:
        return 0.0
    if group_size is None:
        return float(sum(chunk_seconds))
    return group_size * max(chunk_seconds)


def _key(length: float) -> int | float:
    """A length as the configuration writes it (25, not 25.0)."""
    return int(length) if float(length).is_integer() else float(length)


def with_chunk_sizes(config: dict, sizes: dict[float, int]) -> dict:
    """The configuration with ``chunk_size`` set per L to ``sizes``."""
    return {**config, "chunk_size": {_key(x): k for x, k in sizes.items()}}


def _divisors(n: int) -> list[int]:
    return [k for k in range(1, n + 1) if n % k == 0]


def _sizes_within(config: dict, cal: Calibration, group_size: int | None, seconds: float) -> dict[float, int]:
    """At each L, the largest divisor of its piles whose deposition chunk and one coarse group of its
    discharge chunks (:func:`group_seconds`) fit in ``seconds`` (at least one pile)."""
    sizes = {}
    for length in config["lengths"]:
        length = float(length)
        coarse, _ = width_phases(config, cal, length)
        fits = [
            k
            for k in _divisors(piles_for(config, length))
            if deposit_chunk_seconds(cal, length, k)
            + group_seconds(discharge_chunk_seconds(cal, length, k, coarse), group_size)
            <= seconds
        ]
        sizes[length] = max(fits) if fits else 1
    return sizes


def suggested_chunk_sizes(
    config: dict, cal: Calibration, cores: int, group_size: int | None = None
) -> dict[float, int]:
    """Piles per job at each L for ``cores`` cores: the fewest jobs whose critical path stays within
    the study's throughput time (its core-hours over the cores).

    The critical path of the coarse phase is one deposition chunk followed by one cluster job of
    discharge chunks (:func:`group_seconds`: by default the SLURM profile's group, one bank chunk at
    every coarse width). At each L the chunk is the largest divisor of its piles whose deposition and
    group fit in the coarse phase's throughput time: every L's chunk then carries about the same work.
    Fewer, larger jobs where piles are cheap save start-ups; smaller ones where they are dear keep the
    cores busy to the end. The throughput time depends on the jobs' start-ups, so the sizes are
    iterated to a fixed point (the best wall time seen if the sizes alternate)."""
    out = predict(config, cal, cores, group_size, suggest=False)
    best, tried = None, []
    for _ in range(6):
        budget = out["phases"]["coarse"]["core_hours"] * 3600.0 / cores
        sizes = _sizes_within(config, cal, group_size, budget)
        if sizes in tried:  # a fixed point, or sizes that alternate
            break
        tried.append(sizes)
        out = predict(with_chunk_sizes(config, sizes), cal, cores, group_size, suggest=False)
        if best is None or out["wall_hours_on_cores"] < best[0]:
            best = (out["wall_hours_on_cores"], sizes)
    return best[1]


def length_cost(config: dict, cal: Calibration, length: float, group_size: int | None) -> dict:
    """One L's share of :func:`predict`: the seconds of each phase, the longest deposition chunk and
    discharge group, the bank's bytes, the discharges and jobs, and its row of ``per_length``."""
    n_piles = piles_for(config, length)
    coarse, refined = width_phases(config, cal, length)
    size = chunk_size_for(config, length)
    chunks = len(pile_chunks(n_piles, size))
    dep_chunk = deposit_chunk_seconds(cal, length, size)
    dep = n_piles * cal.deposit_per_pile(length) + chunks * cal.overhead
    dis_chunk = {"coarse": discharge_chunk_seconds(cal, length, size, coarse)}
    dis_chunk["refined"] = discharge_chunk_seconds(cal, length, size, refined)
    dis = {phase: chunks * sum(c) for phase, c in dis_chunk.items()}
    group = {phase: group_seconds(c, group_size) for phase, c in dis_chunk.items()}
    grains = cal.grains(length)
    widths = len(coarse) + len(refined)
    row = {
        "L": length,
        "piles": n_piles,
        "widths": widths,
        "refined_widths": len(refined),
        "chunks": chunks,
        "grains_per_pile": grains,
        "deposit_core_h": dep / 3600,
        "discharge_core_h": (dis["coarse"] + dis["refined"]) / 3600,
        "deposit_chunk_min": dep_chunk / 60,
        "discharge_chunk_min_max": max(dis_chunk["coarse"] + dis_chunk["refined"]) / 60,
        "coarse_group_min": group["coarse"] / 60,
        "refined_group_min": group["refined"] / 60,
    }
    return {
        "seconds": {"coarse": dep + dis["coarse"], "refined": dis["refined"]},
        "deposit_chunk_s": dep_chunk,
        "group_s": group,
        "bank_bytes": n_piles * grains * cal.bank_bytes_per_grain,
        "discharges": n_piles * widths,
        "jobs": chunks * (1 + widths),
        "row": row,
    }


def suggested_resources(per_length: list[dict], cal: Calibration) -> dict:
    """Cluster resources for the profile: the longest job of each kind with a 3x margin, twice the
    largest peak memory measured (minutes, MB; 2000 and 1000 MB where none was measured)."""

    def memory(rule: str, fallback: int) -> int:
        peak = cal.peak_rss_mb[rule]
        return int(math.ceil(2 * peak)) if np.isfinite(peak) else fallback

    longest_dis_chunk = max(p["discharge_chunk_min_max"] for p in per_length)
    return {
        "deposit_chunk": {
            "runtime": int(math.ceil(3 * max(p["deposit_chunk_min"] for p in per_length))),
            "mem_mb": memory("deposit_chunk", 2000),
        },
        "discharge_chunk": {
            "runtime": int(math.ceil(3 * longest_dis_chunk)),
            "mem_mb": memory("discharge_chunk", 1000),
        },
    }


def calibration_summary(cal: Calibration) -> dict:
    """What the prediction was calibrated on: the fitted exponents, the overheads, the bytes, the lengths."""
    return {
        "deposit_cost_exponent": cal.deposit_exponent,
        "grains_exponent": cal.grains_exponent,
        "job_overhead_s": cal.overhead,
        "bank_bytes_per_grain": cal.bank_bytes_per_grain,
        "result_bytes_per_row": cal.result_bytes_per_row,
        "peak_rss_MB": cal.peak_rss_mb,
        "lengths": sorted(cal.banks["L"].unique().tolist()),
    }


def predict(config: dict, cal: Calibration, cores: int, group_size: int | None = None, suggest: bool = True) -> dict:
    """Core-hours, wall time on ``cores`` cores and data volume of ``config``.

    The study runs in two phases, because the refinement's checkpoint waits for every coarse discharge:
    the depositions and the coarse discharges, then the refined discharges. Each phase lasts its
    throughput time (core-hours over the cores) or its critical path, whichever is longer: a deposition
    chunk and its coarse group of discharge chunks, then one refined group (:func:`group_seconds`)."""
    lengths = [length_cost(config, cal, float(length), group_size) for length in config["lengths"]]
    per_length = [c["row"] for c in lengths]
    phase_s = {phase: sum(c["seconds"][phase] for c in lengths) for phase in ("coarse", "refined")}
    longest_deposit = max(c["deposit_chunk_s"] for c in lengths)
    longest_group = {phase: max(c["group_s"][phase] for c in lengths) for phase in ("coarse", "refined")}
    bank_bytes = sum(c["bank_bytes"] for c in lengths)
    rows = sum(c["discharges"] for c in lengths)
    jobs = 1 + sum(c["jobs"] for c in lengths)
    critical = {"coarse": longest_deposit + longest_group["coarse"], "refined": longest_group["refined"]}
    phases = {
        phase: {
            "core_hours": phase_s[phase] / 3600,
            "critical_path_hours": critical[phase] / 3600,
            "wall_hours_on_cores": max(phase_s[phase] / cores, critical[phase]) / 3600,
        }
        for phase in phase_s
    }
    core_s = phase_s["coarse"] + phase_s["refined"]
    suggested = suggested_resources(per_length, cal)
    chunking = None
    if suggest:
        chunked = with_chunk_sizes(config, suggested_chunk_sizes(config, cal, cores, group_size))
        alt = predict(chunked, cal, cores, group_size, suggest=False)
        chunking = {
            "chunk_size": chunked["chunk_size"],
            "core_hours": alt["core_hours"],
            "wall_hours_on_cores": alt["wall_hours_on_cores"],
            "critical_path_hours": alt["critical_path_hours"],
            "jobs": alt["jobs"],
        }
    return {
        "core_hours": core_s / 3600,
        "wall_hours_on_cores": sum(p["wall_hours_on_cores"] for p in phases.values()),
        "cores": cores,
        "critical_path_hours": sum(critical.values()) / 3600,
        # the discharge chunks of one cluster job: the profile's (one bank chunk per phase) or at most N
        "group_size": "one bank chunk" if group_size is None else group_size,
        "phases": phases,
        "jobs": jobs,
        "discharges": rows,
        "bank_GB": bank_bytes / 1e9,
        "results_GB": rows * cal.result_bytes_per_row / 1e9,
        "per_length": per_length,
        "suggested_set_resources": suggested,
        # the configuration with the chunk sizes that fit this many cores (suggested_chunk_sizes)
        "suggested_chunking": chunking,
        "calibration": calibration_summary(cal),
    }
