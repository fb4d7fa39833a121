"""The cost model's chunking advice (``pilesim.cost.suggested_chunk_sizes``) and its cluster groups, on a
synthetic calibration: costs that grow as L^2 per pile, a fixed start-up per job."""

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


REFINED = {
    "lengths": [25, 125],
    "widths": {"min": 1.0, "max": 7.0, "step": 0.5, "refine": {"step": 0.25, "half_width": 0.5}},
    "piles": {25: 400, 125: 100},
    "chunk_size": {25: 100, 125: 10},
}


def _refined_calibration() -> SimpleNamespace:
    return SimpleNamespace(**{**vars(_calibration(overhead=2.0)), "peak_widths": {25.0: 3.0, 125.0: 5.0}})


def test_the_profiles_groups_run_one_bank_chunk_in_each_phase_with_the_checkpoint_between():
    """profiles/slurm groups a bank chunk's discharges at every coarse width into one cluster job, run
    one after another, and its refined widths into another after the checkpoint, which waits for every
    coarse discharge: the model's critical path and wall, by hand on the synthetic calibration."""
    cal = _refined_calibration()
    out = predict(REFINED, cal, 8, suggest=False)
    coarse = [1.0 + 0.5 * k for k in range(13)]
    refined = {25.0: [2.75, 3.25], 125.0: [4.75, 5.25]}  # the 0.25 grid beside each coarse peak
    deposit_chunk, coarse_group, refined_group = {}, {}, {}
    coarse_s = refined_s = 0.0
    for length in (25.0, 125.0):
        size = REFINED["chunk_size"][int(length)]
        piles = REFINED["piles"][int(length)]

        def chunk(w, size=size, length=length):
            return size * cal.discharge_per_pile(length, w) + cal.overhead

        deposit_chunk[length] = size * cal.deposit_per_pile(length) + cal.overhead
        coarse_group[length] = sum(chunk(w) for w in coarse)
        refined_group[length] = sum(chunk(w) for w in refined[length])
        chunks = piles // size
        coarse_s += chunks * (deposit_chunk[length] + coarse_group[length])
        refined_s += chunks * refined_group[length]
    per = {p["L"]: p for p in out["per_length"]}
    for length in (25.0, 125.0):
        assert per[length]["widths"] == 15 and per[length]["refined_widths"] == 2
        assert per[length]["coarse_group_min"] * 60 == pytest.approx(coarse_group[length])
        assert per[length]["refined_group_min"] * 60 == pytest.approx(refined_group[length])
    coarse_path = max(deposit_chunk.values()) + max(coarse_group.values())
    refined_path = max(refined_group.values())
    assert out["group_size"] == "one bank chunk"
    assert out["phases"]["coarse"]["core_hours"] * 3600 == pytest.approx(coarse_s)
    assert out["phases"]["refined"]["core_hours"] * 3600 == pytest.approx(refined_s)
    assert out["critical_path_hours"] * 3600 == pytest.approx(coarse_path + refined_path)
    # each phase lasts its throughput time or its critical path: here the cores are the limit
    assert coarse_s / 8 > coarse_path and refined_s / 8 > refined_path
    assert out["wall_hours_on_cores"] * 3600 == pytest.approx(coarse_s / 8 + refined_s / 8)
    # on many cores the paths are: the refined phase cannot start before the coarse one ends
    wide = predict(REFINED, cal, 10_000, suggest=False)
    assert wide["wall_hours_on_cores"] * 3600 == pytest.approx(coarse_path + refined_path)


def test_a_group_size_bounds_the_groups_by_their_costliest_chunk():
    cal = _refined_calibration()
    profile = predict(REFINED, cal, 10_000, suggest=False)
    for n in (1, 13, 20):
        bounded = predict(REFINED, cal, 10_000, n, suggest=False)
        assert bounded["group_size"] == n and bounded["core_hours"] == pytest.approx(profile["core_hours"])
        for p, q in zip(bounded["per_length"], profile["per_length"]):
            assert p["coarse_group_min"] == pytest.approx(n * p["discharge_chunk_min_max"])  # at w = 7
            # 13 of the costliest chunks are no shorter than the 13 coarse chunks of a bank chunk
            if n >= 13:
                assert p["coarse_group_min"] >= q["coarse_group_min"]
    # one chunk per job (a local run): the shortest path
    assert predict(REFINED, cal, 10_000, 1, suggest=False)["critical_path_hours"] < profile["critical_path_hours"]
