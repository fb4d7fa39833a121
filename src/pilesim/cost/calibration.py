"""The cost model's calibration: per-pile deposition and per-discharge wall times, grains per pile,
job overheads, bytes and peak memory, read from a finished run and fitted as power laws in L."""

from __future__ import annotations

import functools
import glob
import math
import os
import re
from pathlib import Path

import numpy as np
import pandas as pd

from ..io import read_tables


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
