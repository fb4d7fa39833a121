"""The cost model's chunking advice (``pilesim.cost.suggested_chunk_sizes``) on a synthetic calibration:
costs that grow as L^2 per pile, a fixed start-up per job."""

from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest

from pilesim.cost import predict, suggested_chunk_sizes


def _calibration(overhead: float = 1.0) -> SimpleNamespace:
    return SimpleNamespace(
        deposit_per_pile=lambda length: 1e-3 * length**2,  # 0.6 s at L = 25, 15.6 s at L = 125
        discharge_per_pile=lambda length, w: 1e-4 * length**2 * (1.0 + 0.1 * w),
        overhead=overhead,
        grains=lambda length: 0.1 * length**2,
        bank_bytes_per_grain=50.0,
        result_bytes_per_row=40.0,
        peak_rss_mb={"deposit_chunk": np.nan, "discharge_chunk": np.nan},
        deposit_exponent=2.0,
        grains_exponent=2.0,
        peak_widths={},
        banks=pd.DataFrame({"L": [25.0, 125.0]}),
    )


PAPER_LIKE = {
    "lengths": [25, 50, 75, 100, 125],
    "widths": {"min": 1.0, "max": 7.0, "step": 0.2, "refine": None},
    "piles": {25: 10000, 50: 10000, 75: 5000, 100: 5000, 125: 1000},
    "chunk_size": 100,
}


@pytest.mark.parametrize("cores", [64, 256, 1024])
def test_suggested_chunks_keep_the_critical_path_within_the_throughput_time(cores):
    cal = _calibration()
    uniform = predict(PAPER_LIKE, cal, cores, suggest=False)
    sizes = suggested_chunk_sizes(PAPER_LIKE, cal, cores)
    # whole chunks of each L's piles, larger where a pile is cheap
    assert all(PAPER_LIKE["piles"][int(x)] % k == 0 for x, k in sizes.items())
    ordered = [sizes[float(x)] for x in PAPER_LIKE["lengths"]]
    assert ordered == sorted(ordered, reverse=True) and ordered[0] > ordered[-1]
    chunked = predict({**PAPER_LIKE, "chunk_size": {int(x): k for x, k in sizes.items()}}, cal, cores, suggest=False)
    # the path no longer sets the wall: the cores are busy to the end, within the chunking's own start-ups
    assert chunked["critical_path_hours"] <= chunked["core_hours"] / cores * 1.05
    assert chunked["wall_hours_on_cores"] < uniform["wall_hours_on_cores"]
    # the same discharges, only grouped differently
    assert chunked["discharges"] == uniform["discharges"]


def test_more_cores_suggest_smaller_chunks_and_no_start_ups_suggest_the_largest_that_fit():
    cal = _calibration()
    few, many = suggested_chunk_sizes(PAPER_LIKE, cal, 64), suggested_chunk_sizes(PAPER_LIKE, cal, 1024)
    assert all(many[x] <= few[x] for x in few) and any(many[x] < few[x] for x in few)
    # one core: the whole study is the throughput time, so every L fits in one job
    assert suggested_chunk_sizes(PAPER_LIKE, cal, 1) == {
        float(x): PAPER_LIKE["piles"][x] for x in PAPER_LIKE["lengths"]
    }


def test_predict_reports_the_suggested_chunking_with_its_own_cost():
    cal = _calibration()
    out = predict(PAPER_LIKE, cal, 256)
    advice = out["suggested_chunking"]
    assert set(advice["chunk_size"]) == {25, 50, 75, 100, 125}
    again = predict({**PAPER_LIKE, "chunk_size": advice["chunk_size"]}, cal, 256, suggest=False)
    assert advice["core_hours"] == pytest.approx(again["core_hours"])
    assert advice["jobs"] == again["jobs"] and advice["wall_hours_on_cores"] < out["wall_hours_on_cores"]
