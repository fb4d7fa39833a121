"""Export for OVITO and ParaView: files read back to the state they came from, and the exported
contact forces hold a static pile up (force balance of every grain, the floor carries the weight)."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from pilesim.deposition import deposit
from pilesim.export import discharge_frames, pile_frame, read_lammps_dump, write_frames


@pytest.fixture(scope="module")
def pile():
    return deposit(15.0, seed=4)


def _contact_vectors(frame):
    """Force on each grain from every contact, rebuilt from the exported fn, ft and the geometry."""
    c, n = frame.contacts, frame.n
    total = np.zeros((n, 2))
    i, j = c["pair_i"], c["pair_j"]
    dx, dy = frame.x[i] - frame.x[j], frame.y[i] - frame.y[j]
    r = np.hypot(dx, dy)
    nx, ny = dx / r, dy / r
    fx = c["pair_fn"] * nx - c["pair_ft"] * ny
    fy = c["pair_fn"] * ny + c["pair_ft"] * nx
    np.add.at(total, i, np.column_stack([fx, fy]))
    np.add.at(total, j, -np.column_stack([fx, fy]))
    k = c["floor_i"]
    site_x = -0.5 * frame.length + frame.floor_d * c["floor_site"]
    ddx, ddy = frame.x[k] - site_x, frame.y[k]
    rr = np.hypot(ddx, ddy)
    mx, my = ddx / rr, ddy / rr
    gx = c["floor_fn"] * mx - c["floor_ft"] * my
    gy = c["floor_fn"] * my + c["floor_ft"] * mx
    np.add.at(total, k, np.column_stack([gx, gy]))
    return total, float(np.sum(gy))


def test_exported_forces_hold_the_static_pile_up(pile):
    frame = pile_frame(pile)
    total, floor_load = _contact_vectors(frame)
    weight = (frame.d / 1.05) ** 2  # m g with g = 1
    assert np.max(np.abs(total[:, 0])) < 1e-4
    assert np.max(np.abs(total[:, 1] - weight)) < 1e-4  # every grain: contacts balance gravity
    assert floor_load == pytest.approx(weight.sum(), rel=1e-5)  # the floor carries the whole weight
    assert np.all(frame.contacts["pair_fn"] > -1e-6)  # a static pile is held by pushing, not pulling


def test_lammps_dump_reads_back(tmp_path, pile):
    frame = pile_frame(pile)
    path = tmp_path / "pile.dump"
    write_frames([frame], path)
    (back,) = read_lammps_dump(path)
    atoms = back["atoms"]
    assert list(atoms) == ["id", "type", "x", "y", "z", "radius", "vx", "vy", "omegaz", "arch"]
    mobile = atoms["type"] == 1
    assert mobile.sum() == pile.n and (atoms["type"] == 2).sum() == frame.floor_x.size
    assert np.allclose(atoms["x"][mobile], pile.grains["x"], rtol=0, atol=1e-9)
    assert np.allclose(atoms["radius"][mobile], 0.5 * pile.grains["d"], rtol=0, atol=1e-9)
    assert len(set(atoms["id"])) == atoms["id"].size  # unique ids, as OVITO requires


def test_a_discharge_exports_its_frames_and_its_arch(tmp_path, pile):
    frames, result = discharge_frames(pile, 2.0)
    assert len(frames) > 3 and frames[-1].left_through_hole == result.avalanche_size
    assert [f.time for f in frames] == sorted(f.time for f in frames)
    path = tmp_path / "discharge.dump"
    write_frames(frames, path)
    back = read_lammps_dump(path)
    assert len(back) == len(frames) and back[-1]["timestep"] == result.steps
    last = back[-1]["atoms"]
    assert (last["type"] == 1).sum() == pile.n - result.avalanche_size - result.side_losses
    if frames[-1].arch is not None:  # the arch flag marks exactly the arch's grains
        assert int(last["arch"].sum()) == len(frames[-1].arch)


def test_vtk_polydata_reads_back_with_force_chains(tmp_path, pile):
    frame = pile_frame(pile)
    (written,) = write_frames([frame], tmp_path / "pile.vtp")
    root = ET.parse(written).getroot()
    piece = root.find("PolyData/Piece")
    n_points, n_lines = int(piece.get("NumberOfPoints")), int(piece.get("NumberOfLines"))
    contacts = frame.contacts["pair_i"].size + frame.contacts["floor_i"].size
    assert n_points == pile.n + frame.floor_x.size and n_lines == contacts

    def array(section, name):
        node = piece.find(f"{section}/DataArray[@Name='{name}']")
        return np.array(node.text.split(), dtype=float)

    points = array("Points", "Points").reshape(-1, 3)
    assert np.allclose(points[: pile.n, 0], pile.grains["x"], atol=1e-9)
    assert np.allclose(array("PointData", "radius")[: pile.n], 0.5 * pile.grains["d"], atol=1e-9)
    fn = array("CellData", "fn")
    assert fn.size == n_points + n_lines and np.allclose(
        fn[n_points : n_points + frame.contacts["pair_i"].size], frame.contacts["pair_fn"], atol=1e-9
    )
    lines = array("Lines", "connectivity").astype(int).reshape(-1, 2)
    assert lines.max() < n_points


def test_unknown_format_is_refused(tmp_path, pile):
    with pytest.raises(ValueError, match=r"\.dump.*\.vtp"):
        write_frames([pile_frame(pile)], tmp_path / "pile.xyz")


def test_a_frame_carries_grain_fields_by_their_names_in_the_engine_bundle():
    # one list of grain fields: the Frame's are named as the Grains bundle names them
    import dataclasses

    from pilesim.core.state import Grains
    from pilesim.export import FRAME_GRAIN_FIELDS, Frame

    assert set(FRAME_GRAIN_FIELDS) <= set(Grains._fields)
    assert set(FRAME_GRAIN_FIELDS) <= {f.name for f in dataclasses.fields(Frame)}
