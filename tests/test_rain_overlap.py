"""The rain's deepest overlap against L (pilesim.verification.rain_overlap): the first layers of the
bank's own piles, an error recorded instead of raised."""

from __future__ import annotations

import numpy as np

from pilesim.params import Params
from pilesim.verification import rain_overlap as ro


def test_the_deepest_overlap_grows_with_the_impact_speed():
    # the first layers fall from y = L onto a bare floor: a linear spring pressed at sqrt(2 g L)
    table = ro.study([25.0, 100.0], piles=4, layers=4)
    assert (table["error"] == "").all() and (table["peak_overlap"] < table["limit"]).all()
    by_length = table.groupby("L")["peak_overlap"].median()
    assert by_length[100.0] > by_length[25.0] > 0
    assert np.allclose(table.groupby("L")["impact_speed"].first(), [50**0.5, 200**0.5])


def test_a_rain_stopped_by_the_overlap_limit_is_a_row_with_its_error():
    row = ro.early_rain(50.0, 0, layers=3, params=Params(**ro.STUDY, max_overlap=0.02))
    assert np.isnan(row["peak_overlap"]) and "overlaps" in row["error"] and "limit 0.02" in row["error"]


def test_the_command_line_refuses_a_bad_count_in_one_line(capsys, tmp_path):
    import pytest

    with pytest.raises(SystemExit) as exc:
        ro.main(["--lengths", "25", "--piles", "0", "--out", str(tmp_path / "x.csv")])
    assert exc.value.code == 2 and capsys.readouterr().err.strip().endswith("--piles and --layers must be >= 1")
