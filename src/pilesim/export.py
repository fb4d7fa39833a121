"""A bank pile or a discharge frame in the formats DEM viewers open.

* LAMMPS text dump (``.dump``): ``ITEM: ATOMS id type x y z radius vx vy omegaz arch`` -- OVITO
  opens it directly (type 1: mobile grain, type 2: floor disk; ``arch`` 1 for the grains of the
  blocking arch). Several frames go one after the other in one file, as LAMMPS writes them.
* VTK PolyData (``.vtp``, ASCII XML) for ParaView: the grains and floor disks as vertices with
  ``radius``, ``velocity``, ``omega``, ``type`` and ``arch``, and every open contact as a line
  between the two centres with its normal and tangential force (``fn``, ``ft``): force chains.

A discharge frame is taken at every equilibrium check of the run (the hook of
:func:`pilesim.discharge.discharge`), so recording frames never changes the run.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from .arch import blocking_arch
from .discharge import DischargeProtocol, discharge
from .io import atomic_write
from .params import Floor, Params
from .pile import Pile, restore

MOBILE, FLOOR = 1, 2  # LAMMPS atom types


@dataclass
class Frame:
    """One state of a scene: grains (current ids, positions, velocities, spins, diameters), the
    floor disks still present, the open contacts with their forces, the blocking arch (grain ids)
    and the grains that left through the hole so far."""

    time: float
    step: int
    ids: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    om: np.ndarray
    d: np.ndarray
    floor_x: np.ndarray
    floor_d: float
    length: float
    hole_width: float
    contacts: dict = field(default_factory=dict)
    hole_edges: str = "exact"
    arch: np.ndarray | None = None
    left_through_hole: int = 0

    @property
    def n(self) -> int:
        return int(self.ids.size)


#: the fields of the Simulation's Grains bundle a Frame carries, by their names there
FRAME_GRAIN_FIELDS = ("ids", "x", "y", "vx", "vy", "om", "d")


def frame_of(sim, floor: Floor, *, with_arch: bool = True) -> Frame:
    """The current state of a Simulation on ``floor`` as a Frame (contact forces included)."""
    pos = sim.positions
    c = sim.contact_forces() if sim.n else _no_contacts()
    arch = None
    if with_arch and floor.hole_width > 0 and sim.n:
        local = blocking_arch(
            pos[:, 0],
            pos[:, 1],
            c["pair_i"],
            c["pair_j"],
            c["floor_i"],
            floor.site_x()[c["floor_site"]],
            floor.hole_width,
        )
        arch = None if local is None else sim.ids[local]
    present = floor.present().astype(bool)
    return Frame(
        time=sim.time,
        step=sim.steps_done,
        **sim.grain_fields(FRAME_GRAIN_FIELDS),
        floor_x=floor.site_x()[present],
        floor_d=floor.grain_diameter,
        length=floor.length,
        hole_width=floor.hole_width,
        hole_edges=floor.hole_edges,
        contacts=c,
        arch=arch,
        left_through_hole=sim.left_through_hole,
    )


def _no_contacts() -> dict:
    empty_i, empty_f = np.zeros(0, dtype=np.int64), np.zeros(0)
    return {
        "pair_i": empty_i,
        "pair_j": empty_i,
        "pair_fn": empty_f,
        "pair_ft": empty_f,
        "floor_i": empty_i,
        "floor_site": empty_i,
        "floor_fn": empty_f,
        "floor_ft": empty_f,
    }


def pile_frame(pile: Pile, params: Params | None = None) -> Frame:
    """A bank pile at rest on its intact floor, with the contact forces that hold it up."""
    floor = Floor(pile.length)
    return frame_of(restore(pile, params, floor), floor, with_arch=False)


def discharge_frames(
    pile: Pile, w: float, params: Params | None = None, protocol: DischargeProtocol | None = None
) -> tuple[list[Frame], object]:
    """Every frame of one discharge (the start, then each equilibrium check) and its DischargeResult."""
    frames: list[Frame] = []
    result = discharge(pile, w, params, protocol, on_check=lambda sim, floor: frames.append(frame_of(sim, floor)))
    return frames, result


# ---------------------------------------------------------------------- LAMMPS text dump
def _in_arch(frame: Frame) -> np.ndarray:
    return np.isin(frame.ids, frame.arch) if frame.arch is not None else np.zeros(frame.n, dtype=bool)


def lammps_dump(frames: list[Frame]) -> str:
    """The frames as a LAMMPS text dump (2-D: z = 0, a periodic z of one diameter)."""
    out = []
    for f in frames:
        n_floor = f.floor_x.size
        top = max(float(np.max(f.y + 0.5 * f.d)) if f.n else 1.0, 1.0)
        out += [
            "ITEM: TIMESTEP",
            str(f.step),
            "ITEM: NUMBER OF ATOMS",
            str(f.n + n_floor),
            "ITEM: BOX BOUNDS ff ff pp",
            f"{-0.5 * f.length - 1.0:.6f} {0.5 * f.length + 1.0:.6f}",
            f"{-1.5:.6f} {top + 1.0:.6f}",
            "-0.5 0.5",
            "ITEM: ATOMS id type x y z radius vx vy omegaz arch",
        ]
        arch = _in_arch(f)
        for k in range(f.n):
            out.append(
                f"{int(f.ids[k]) + 1} {MOBILE} {f.x[k]:.10g} {f.y[k]:.10g} 0 {0.5 * f.d[k]:.10g} "
                f"{f.vx[k]:.10g} {f.vy[k]:.10g} {f.om[k]:.10g} {int(arch[k])}"
            )
        first_floor = int(f.ids.max()) + 2 if f.n else 1
        for k in range(n_floor):
            out.append(f"{first_floor + k} {FLOOR} {f.floor_x[k]:.10g} 0 0 {0.5 * f.floor_d:.10g} 0 0 0 0")
    return "\n".join(out) + "\n"


def read_lammps_dump(path: str | Path) -> list[dict]:
    """A minimal reader of LAMMPS text dumps: per frame, the timestep, box and the ATOMS columns."""
    lines = Path(path).read_text().splitlines()
    frames, k = [], 0
    while k < len(lines):
        if lines[k] != "ITEM: TIMESTEP":
            raise ValueError(f"{path}: line {k + 1}: expected 'ITEM: TIMESTEP', got {lines[k]!r}")
        step = int(lines[k + 1])
        count = int(lines[k + 3])
        box = [tuple(map(float, lines[k + 5 + a].split())) for a in range(3)]
        columns = lines[k + 8].split()[2:]
        rows = np.array([list(map(float, lines[k + 9 + r].split())) for r in range(count)]).reshape(count, -1)
        frames.append({"timestep": step, "box": box, "atoms": {c: rows[:, a] for a, c in enumerate(columns)}})
        k += 9 + count
    return frames


# ---------------------------------------------------------------------- VTK PolyData
def _data_array(name: str, values: np.ndarray, components: int = 1, kind: str = "Float64") -> str:
    flat = " ".join(f"{v:.10g}" if kind.startswith("Float") else str(int(v)) for v in np.ravel(values))
    return f'<DataArray type="{kind}" Name="{name}" NumberOfComponents="{components}" format="ascii">{flat}</DataArray>'


def vtk_polydata(frame: Frame) -> str:
    """One frame as a VTK PolyData document: grains and floor disks as vertices, contacts as lines."""
    f, c = frame, frame.contacts
    n_floor = f.floor_x.size
    points = np.zeros((f.n + n_floor, 3))
    points[: f.n, 0], points[: f.n, 1] = f.x, f.y
    points[f.n :, 0] = f.floor_x
    radius = np.concatenate([0.5 * f.d, np.full(n_floor, 0.5 * f.floor_d)])
    velocity = np.zeros((f.n + n_floor, 3))
    velocity[: f.n, 0], velocity[: f.n, 1] = f.vx, f.vy
    omega = np.concatenate([f.om, np.zeros(n_floor)])
    kind = np.concatenate([np.full(f.n, MOBILE), np.full(n_floor, FLOOR)])
    arch = np.concatenate([_in_arch(f).astype(int), np.zeros(n_floor, dtype=int)])
    # floor contacts end on the floor disk's vertex: its index among the present sites
    present_index = np.cumsum(Floor(f.length, f.hole_width, f.floor_d, f.hole_edges).present()) - 1
    pair_a, pair_b = np.asarray(c["pair_i"], np.int64), np.asarray(c["pair_j"], np.int64)
    floor_a = np.asarray(c["floor_i"], np.int64)
    floor_b = f.n + present_index[np.asarray(c["floor_site"], np.int64)] if floor_a.size else floor_a
    a, b = np.concatenate([pair_a, floor_a]), np.concatenate([pair_b, floor_b])
    fn = np.concatenate([c["pair_fn"], c["floor_fn"]])
    ft = np.concatenate([c["pair_ft"], c["floor_ft"]])
    n_pts, n_lines = f.n + n_floor, a.size
    verts = np.arange(n_pts)
    lines = np.column_stack([a, b]).ravel()
    cell = lambda name, v: _data_array(name, np.concatenate([np.zeros(n_pts), v]))  # noqa: E731  verts first
    return "\n".join(
        [
            '<?xml version="1.0"?>',
            '<VTKFile type="PolyData" version="1.0" byte_order="LittleEndian">',
            "<PolyData>",
            f'<Piece NumberOfPoints="{n_pts}" NumberOfVerts="{n_pts}" NumberOfLines="{n_lines}" NumberOfStrips="0" '
            'NumberOfPolys="0">',
            "<Points>",
            _data_array("Points", points, 3),
            "</Points>",
            '<PointData Scalars="radius">',
            _data_array("radius", radius),
            _data_array("velocity", velocity, 3),
            _data_array("omega", omega),
            _data_array("type", kind, kind="Int32"),
            _data_array("arch", arch, kind="Int32"),
            "</PointData>",
            "<CellData>",
            cell("fn", fn),
            cell("ft", ft),
            "</CellData>",
            "<Verts>",
            _data_array("connectivity", verts, kind="Int64"),
            _data_array("offsets", verts + 1, kind="Int64"),
            "</Verts>",
            "<Lines>",
            _data_array("connectivity", lines, kind="Int64"),
            _data_array("offsets", 2 * np.arange(1, n_lines + 1), kind="Int64"),
            "</Lines>",
            "</Piece>",
            "</PolyData>",
            "</VTKFile>",
            "",
        ]
    )


def write_frames(frames: list[Frame], path: str | Path) -> list[str]:
    """Write frames by the file's suffix: ``.dump`` (all frames in one file) or ``.vtp`` (one file per
    frame, numbered when there are several); returns the paths written."""
    path = Path(path)
    if path.suffix == ".dump":
        text = lammps_dump(frames)
        atomic_write(path, lambda tmp: Path(tmp).write_text(text))
        return [str(path)]
    if path.suffix == ".vtp":
        written = []
        width = max(1, int(math.log10(max(len(frames), 1))) + 1)
        for k, frame in enumerate(frames):
            target = path if len(frames) == 1 else path.with_name(f"{path.stem}_{k:0{width}d}.vtp")
            text = vtk_polydata(frame)
            atomic_write(target, lambda tmp, text=text: Path(tmp).write_text(text))
            written.append(str(target))
        return written
    raise ValueError(f"{path}: choose a .dump (LAMMPS, OVITO) or a .vtp (VTK, ParaView) file name")


# ---------------------------------------------------------------------- Fig. 1's pictures
def contact_segments(frame) -> pd.DataFrame:
    """The open contacts of a frame as segments between the centres (floor: to the floor disk),
    with their normal and tangential forces: what a force-chain drawing needs."""
    c = frame.contacts
    i, j, k = c["pair_i"], c["pair_j"], c["floor_i"]
    floor = Floor(frame.length, frame.hole_width, frame.floor_d, frame.hole_edges)
    site_x = floor.site_x()[np.asarray(c["floor_site"], np.int64)]
    return pd.DataFrame(
        {
            "x0": np.concatenate([frame.x[i], frame.x[k]]),
            "y0": np.concatenate([frame.y[i], frame.y[k]]),
            "x1": np.concatenate([frame.x[j], site_x]),
            "y1": np.concatenate([frame.y[j], np.zeros(k.size)]),
            "fn": np.concatenate([c["pair_fn"], c["floor_fn"]]),
            "ft": np.concatenate([c["pair_ft"], c["floor_ft"]]),
            "floor": np.concatenate([np.zeros(i.size, bool), np.ones(k.size, bool)]),
        }
    )


def snapshot(pile, w: float, params: Params, protocol: DischargeProtocol) -> tuple[pd.DataFrame, pd.DataFrame, str]:
    """A discharge whose final grains and arch are kept (Fig. 1), its contact forces (force
    chains), and how it ended: "clog" (a blocking arch, grains over the centre), "collapse"
    (nothing left on x = 0) or "stopped" (grains over the centre, no arch found)."""
    pile_id = pile.pile_id
    final = {}
    r = discharge(
        pile,
        w,
        params,
        dataclasses.replace(protocol, detect_arch=True),
        on_check=lambda sim, floor: final.update(sim=sim, floor=floor),  # the same scene, to its end
    )
    contacts = contact_segments(frame_of(final["sim"], final["floor"], with_arch=False))
    outcome = "collapse" if r.centre_height == 0.0 else ("clog" if r.arch is not None else "stopped")
    g = r.grains.copy()
    g["in_arch"] = g["grain"].isin(r.arch if r.arch is not None else [])
    g.attrs = {}
    df = g.assign(w=w, avalanche_size=r.avalanche_size, centre_height=r.centre_height, pile_id=pile_id)
    if df.empty:
        df = pd.DataFrame(
            [
                {
                    "grain": -1,
                    "x": np.nan,
                    "y": np.nan,
                    "d": np.nan,
                    "in_arch": False,
                    "w": w,
                    "avalanche_size": r.avalanche_size,
                    "centre_height": r.centre_height,
                    "pile_id": pile_id,
                }
            ]
        )
    return df, contacts, outcome
