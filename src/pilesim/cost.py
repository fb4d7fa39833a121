"""``python -m pilesim.cost``: predicted core-hours, wall time on P cores and data
volume of any configuration, calibrated on a finished run.

Calibration: the per-pile deposition and per-discharge wall times (the timing
tables in ``benchmarks/timing/``, kept apart from the scientific tables), the
grains per pile (``results/L*/bank.parquet``) and the job benchmark files
(``benchmarks/``: whole-job wall time, peak memory) of a run.  Costs are
fitted as power laws in L (for discharges: at the width asked, interpolated
between the widths each calibrated L was discharged at), the per-job overhead
(interpreter start, kernel cache load, I/O) is the median of job wall time minus
the work inside it.
"""

from __future__ import annotations

import argparse
import functools
import glob
import json
import math
import os
import re
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from .config import chunk_size_for, pile_chunks, piles_for, width_grid
from .io import read_tables


def _power_law(x, y):
    x, y = np.asarray(x, float), np.asarray(y, float)
    good = (x > 0) & (y > 0)
    if good.sum() >= 2:
        b, log_a = np.polyfit(np.log(x[good]), np.log(y[good]), 1)
        return lambda v: math.exp(log_a) * float(v) ** b, float(b)
    const = float(np.mean(y[good])) if good.any() else 0.0
    return lambda v: const, 0.0


def _benchmarks(directory: Path, pattern: str) -> pd.DataFrame:
    rows = []
    for path in glob.glob(str(directory / pattern)):
        t = pd.read_csv(path, sep="\t")
        rows.append(
            {
                "file": os.path.basename(path),
                "s": float(t["s"].iloc[0]),
                "max_rss": float(t["max_rss"].iloc[0])
                if "max_rss" in t and str(t["max_rss"].iloc[0]) != "-"
                else np.nan,
            }
        )
    return pd.DataFrame(rows)


def discharge_wall_model(discharges: pd.DataFrame):
    """A discharge's wall time at any (L, w), from timing rows (L, w, wall_s): at each calibrated L,
    linear in w between the widths that L was discharged at (its end values beyond them), then a power
    law in L through those values.

    Interpolating within each L first is what lets a calibration run with a refined grid count: its
    refined widths differ from L to L, and a width fitted across L on its own would rest on the one
    or two L that have it (a width of one L would cost the same at every L)."""
    curves = {}
    for length, g in discharges.groupby("L"):
        m = g.groupby("w")["wall_s"].mean()
        curves[float(length)] = (m.index.to_numpy(float), m.to_numpy(float))
    lengths = sorted(curves)

    @functools.cache
    def law_at(w: float):
        # one fit per width: the chunking advice asks for the same widths many times
        return _power_law(lengths, [float(np.interp(w, *curves[c])) for c in lengths])[0]

    def wall(length: float, w: float) -> float:
        return law_at(float(w))(length)

    return wall


class Calibration:
    def __init__(self, results: Path, benchmarks: Path):
        self.results = results
        banks = sorted(results.glob("L*/bank.parquet"))
        deposit_times = sorted((benchmarks / "timing" / "deposit").glob("*.parquet"))
        discharge_times = sorted((benchmarks / "timing" / "discharge").glob("*.parquet"))
        if not (banks and deposit_times and discharge_times):
            raise SystemExit(
                f"no finished run under {results} and {benchmarks} (need L*/bank.parquet and the timing tables "
                "benchmarks/timing/deposit/*.parquet, benchmarks/timing/discharge/*.parquet)"
            )
        self.banks = read_tables(banks)
        self.deposit_times = read_tables(deposit_times)
        self.discharges = read_tables(discharge_times)  # one row per discharge: L, w, pile_id, steps, wall_s
        # a pile's deposition: its work (grain-steps, the same on every machine) as a power law in L,
        # times one cost per grain-step pooled over every pile. A law fitted to the wall times
        # themselves took the host's noise into its exponent: with two small sizes on a noisy day
        # it once came out falling with L
        work = self.deposit_times.groupby("L")["grain_steps"].mean()
        work_per_pile, self.deposit_exponent = _power_law(work.index, work)
        per_grain_step = float(self.deposit_times["wall_s"].sum()) / max(
            float(self.deposit_times["grain_steps"].sum()), 1.0
        )
        self.deposit_per_pile = lambda length: per_grain_step * work_per_pile(length)
        n_per_l = self.banks.groupby("L")["N"].mean()
        self.grains, self.grains_exponent = _power_law(n_per_l.index, n_per_l)
        self.discharge_per_pile = discharge_wall_model(self.discharges)
        dep = _benchmarks(benchmarks, "deposit/L*_chunk*.tsv")
        dis = _benchmarks(benchmarks, "discharge/L*_w*_chunk*.tsv")
        self.overhead = self._overhead(dep, dis)
        self.peak_rss_mb = {
            "deposit_chunk": float(dep["max_rss"].max()) if len(dep) else np.nan,
            "discharge_chunk": float(dis["max_rss"].max()) if len(dis) else np.nan,
        }
        # where sigma_h peaks at each calibrated L: where a refinement (widths.refine) adds its widths
        heights = results / "statistics" / "heights.parquet"
        self.peak_widths = {}
        if heights.exists():
            h = read_tables([heights])
            for length, g in h.groupby("L"):
                if (g["sigma_h_over_L"] > 0).any():
                    self.peak_widths[float(length)] = float(g.loc[g["sigma_h_over_L"].idxmax(), "w"])
        bank_bytes = sum(f.stat().st_size for f in results.glob("L*/piles/chunk*.parquet"))
        self.bank_bytes_per_grain = bank_bytes / max(int(self.banks["N"].sum()), 1)
        rows = len(self.discharges)
        table_bytes = sum(f.stat().st_size for f in results.glob("L*/discharges.parquet"))
        self.result_bytes_per_row = table_bytes / max(rows, 1)

    def _overhead(self, dep: pd.DataFrame, dis: pd.DataFrame) -> float:
        """Median job wall time not spent in the piles' own work (start-up, cache load, I/O)."""
        extra = []
        for _, r in dep.iterrows():
            m = re.match(r"L([\d.]+)_chunk(\d+)\.tsv", r["file"])
            if m:
                b = self.deposit_times[self.deposit_times["L"] == float(m.group(1))]
                extra.append(r["s"] - b["wall_s"].mean() * self._chunk_piles(m.group(1), m.group(2)))
        for _, r in dis.iterrows():
            m = re.match(r"L([\d.]+)_w([\d.]+)_chunk(\d+)\.tsv", r["file"])
            if m:
                d = self.discharges[
                    (self.discharges["L"] == float(m.group(1))) & (self.discharges["w"] == float(m.group(2)))
                ]
                extra.append(r["s"] - d["wall_s"].mean() * self._chunk_piles(m.group(1), m.group(3)))
        return max(float(np.median(extra)), 0.0) if extra else 2.0

    def _chunk_piles(self, length: str, chunk: str) -> int:
        """Piles in a bank chunk: its row count (one row per pile)."""
        import pyarrow.parquet as pq

        path = self.results / f"L{length}" / "piles" / f"chunk{chunk}.parquet"
        return pq.ParquetFile(path).metadata.num_rows if path.exists() else 0


def width_phases(config: dict, cal: Calibration, length: float) -> tuple[list[float], list[float]]:
    """The widths a configuration discharges at L, in the workflow's two phases: its coarse grid, and
    (with widths.refine) the widths its refinement would add after the checkpoint around the
    calibration run's sigma_h peak at the nearest calibrated L (the coarse point nearest to that peak
    standing for the coarse maximum); none without a refinement."""
    from .analysis.refinement import refined_widths

    grid = width_grid(config["widths"])
    refine = config["widths"].get("refine")
    if not refine or not cal.peak_widths:
        return grid, []
    nearest = min(cal.peak_widths, key=lambda x: abs(x - length))
    top = min(grid, key=lambda w: abs(w - cal.peak_widths[nearest]))
    marker = [1.0 if w == top else 0.0 for w in grid]
    lo, hi = float(config["widths"]["min"]), float(config["widths"]["max"])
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


def predict(config: dict, cal: Calibration, cores: int, group_size: int | None = None, suggest: bool = True) -> dict:
    """Core-hours, wall time on ``cores`` cores and data volume of ``config``.

    The study runs in two phases, because the refinement's checkpoint waits for every coarse discharge:
    the depositions and the coarse discharges, then the refined discharges. Each phase lasts its
    throughput time (core-hours over the cores) or its critical path, whichever is longer: a deposition
    chunk and its coarse group of discharge chunks, then one refined group (:func:`group_seconds`)."""
    per_length = []
    phase_s = {"coarse": 0.0, "refined": 0.0}
    longest_deposit = 0.0
    longest_group = {"coarse": 0.0, "refined": 0.0}
    bank_bytes = 0.0
    rows = 0
    jobs = 1
    for length in config["lengths"]:
        length = float(length)
        n_piles = piles_for(config, length)
        coarse, refined = width_phases(config, cal, length)
        widths = coarse + refined
        size = chunk_size_for(config, length)
        chunks = len(pile_chunks(n_piles, size))
        dep_chunk = deposit_chunk_seconds(cal, length, size)
        dep = n_piles * cal.deposit_per_pile(length) + chunks * cal.overhead
        dis_chunk = {"coarse": discharge_chunk_seconds(cal, length, size, coarse)}
        dis_chunk["refined"] = discharge_chunk_seconds(cal, length, size, refined)
        dis = {phase: chunks * sum(c) for phase, c in dis_chunk.items()}
        group = {phase: group_seconds(c, group_size) for phase, c in dis_chunk.items()}
        phase_s["coarse"] += dep + dis["coarse"]
        phase_s["refined"] += dis["refined"]
        longest_deposit = max(longest_deposit, dep_chunk)
        for phase in group:
            longest_group[phase] = max(longest_group[phase], group[phase])
        grains = cal.grains(length)
        bank_bytes += n_piles * grains * cal.bank_bytes_per_grain
        rows += n_piles * len(widths)
        jobs += chunks * (1 + len(widths))
        per_length.append(
            {
                "L": length,
                "piles": n_piles,
                "widths": len(widths),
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
        )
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
    # cluster resources for the profile: the longest job of each kind with a 3x margin,
    # twice the largest peak memory measured (minutes, MB)
    longest_dis_chunk = max(p["discharge_chunk_min_max"] for p in per_length)
    suggested = {
        "deposit_chunk": {
            "runtime": int(math.ceil(3 * max(p["deposit_chunk_min"] for p in per_length))),
            "mem_mb": int(math.ceil(2 * cal.peak_rss_mb["deposit_chunk"]))
            if np.isfinite(cal.peak_rss_mb["deposit_chunk"])
            else 2000,
        },
        "discharge_chunk": {
            "runtime": int(math.ceil(3 * longest_dis_chunk)),
            "mem_mb": int(math.ceil(2 * cal.peak_rss_mb["discharge_chunk"]))
            if np.isfinite(cal.peak_rss_mb["discharge_chunk"])
            else 1000,
        },
    }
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
        "calibration": {
            "deposit_cost_exponent": cal.deposit_exponent,
            "grains_exponent": cal.grains_exponent,
            "job_overhead_s": cal.overhead,
            "bank_bytes_per_grain": cal.bank_bytes_per_grain,
            "result_bytes_per_row": cal.result_bytes_per_row,
            "peak_rss_MB": cal.peak_rss_mb,
            "lengths": sorted(cal.banks["L"].unique().tolist()),
        },
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.cost", description=__doc__.splitlines()[0])
    ap.add_argument("--configfile", default="config/paper.yaml", help="the configuration to predict")
    ap.add_argument("--results", default="results", help="results/ of the calibration run")
    ap.add_argument("--benchmarks", default="benchmarks", help="benchmarks/ of the calibration run")
    ap.add_argument("--cores", type=int, default=256, help="P: cores available at once")
    ap.add_argument(
        "--group-size",
        type=int,
        default=None,
        help="at most N discharge chunks per cluster job, each of the costliest (1: no groups, a local run); "
        "by default the SLURM profile's groups: one bank chunk at every coarse width, then at its refined widths",
    )
    args = ap.parse_args(argv)
    with open(args.configfile) as fh:
        config = yaml.safe_load(fh)
    cal = Calibration(Path(args.results), Path(args.benchmarks))
    out = predict(config, cal, args.cores, args.group_size)
    out["configfile"] = args.configfile
    json.dump(out, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
