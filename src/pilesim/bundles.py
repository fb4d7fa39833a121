"""The Simulation's bundles of arrays outside compiled code: new ones checked, allocated and grown,
and its open contacts read back as lists (with their forces, for drawing force chains)."""

from __future__ import annotations

import math

import numpy as np

from .core.floor import FLOOR_WINDOW, place_floor_springs
from .core.neighbours import place_pair_springs
from .core.state import (
    N_COUNTERS,
    Boundary,
    ContactLaw,
    Counter,
    FloatInfo,
    Grains,
    IntInfo,
    RunState,
    Status,
    VerletList,
)
from .params import Floor, Params

CELLS = 16384  # cell-list buffer; a box needing more cells uses larger ones (still correct)


def contact_law(p: Params) -> ContactLaw:
    """The contact law's constants as the kernels read them (docs/model.md, "Contact forces")."""
    return ContactLaw(
        kn=float(p.kn),
        kt=float(p.kt),
        mu=float(p.mu),
        gamma_coef=p.damping_ratio * 2.0 * math.sqrt(p.kn),
        clip_tensile=bool(p.clip_tensile),
        friction=bool(p.friction),
        gravity=float(p.gravity),
        max_overlap=float(p.max_overlap),
        damping_mass=float(p.single_damping_mass),
        spring_kept=p.tangential_law == "printed",
    )


def floor_geometry(floor: Floor | None, p: Params) -> tuple[tuple, tuple[float, float]]:
    """((active, present, site_x, x_left, spacing, radius, hole_left, hole_skip), (removal_y,
    half_span)) of ``floor``: ``hole_left`` the present site left of the hole and ``hole_skip`` the
    removed sites after it (-1, 0: no hole); grains below ``removal_depth`` leave, counted through
    the hole within half the floor's length; no floor: nothing to touch and no exit."""
    if floor is None:
        return (False, np.zeros(1, dtype=np.uint8), np.zeros(1), 0.0, 1.0, 0.0, -1, 0), (-math.inf, math.inf)
    spacing, present = float(floor.grain_diameter), floor.present()
    removed = np.flatnonzero(present == 0)  # one run of sites: the hole
    hole_left, hole_skip = (int(removed[0]) - 1, int(removed.size)) if removed.size else (-1, 0)
    geometry = (True, present, floor.site_x(), float(floor.x_left), spacing, 0.5 * spacing, hole_left, hole_skip)
    return geometry, (-float(p.removal_depth), 0.5 * float(floor.length))


def new_run_state(cap: int) -> RunState:
    """Zeroed counters and status information, and the compaction's index map for ``cap`` grains."""
    return RunState(
        counters=np.zeros(N_COUNTERS, dtype=np.int64),
        info_i=np.zeros(len(IntInfo), dtype=np.int64),
        info_f=np.zeros(len(FloatInfo), dtype=np.float64),
        new_index=np.zeros(cap, dtype=np.int64),
    )


def new_grains(cap: int) -> Grains:
    """Zeroed per-grain arrays for ``cap`` grains (ids as integers)."""
    return Grains(np.zeros(cap, dtype=np.int64), *(np.zeros(cap) for _ in Grains._fields[1:]))


def grain_arrays(positions, diameters, velocities=None, spins=None):
    """The new grains' (positions (k, 2), diameters, velocities (k, 2), spins), checked finite and
    positive, as float arrays (None: at rest)."""
    pos = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
    dia = np.asarray(diameters, dtype=np.float64).reshape(-1)
    n = pos.shape[0]
    if dia.shape[0] != n:
        raise ValueError(f"{n} positions but {dia.shape[0]} diameters")
    vel = np.zeros((n, 2)) if velocities is None else np.asarray(velocities, dtype=np.float64).reshape(n, 2)
    spin = np.zeros(n) if spins is None else np.asarray(spins, dtype=np.float64).reshape(n)
    for label, a in (("positions", pos), ("diameters", dia), ("velocities", vel), ("spins", spin)):
        if not np.all(np.isfinite(a)):
            raise ValueError(f"{label} must be finite")
    if np.any(dia <= 0):
        raise ValueError("diameters must be > 0")
    return pos, dia, vel, spin


def new_verlet(cap: int, width: int, skin: float, cell_head=None) -> VerletList:
    """An empty Verlet list for ``cap`` grains of ``width`` neighbours each (``cell_head``: kept)."""
    return VerletList(
        nbr=np.zeros((cap, width), dtype=np.uint32),
        spring=np.zeros((cap, width)),
        gamma=np.zeros((cap, width)),
        count=np.zeros(cap, dtype=np.int64),
        x_ref=np.zeros(cap),
        y_ref=np.zeros(cap),
        nbr_new=np.zeros((cap, width), dtype=np.uint32),
        spring_new=np.zeros((cap, width)),
        gamma_new=np.zeros((cap, width)),
        count_new=np.zeros(cap, dtype=np.int64),
        cell_head=np.zeros(CELLS, dtype=np.int64) if cell_head is None else cell_head,
        cell_next=np.zeros(cap, dtype=np.int64),
        skin=float(skin),
    )


def new_boundary(cap: int, floor_geometry: tuple, exit: tuple[float, float]) -> Boundary:
    """The floor and exit of a scene for ``cap`` grains: ``floor_geometry`` (active, present, site_x,
    x_left, spacing, radius, hole_left, hole_skip), ``exit`` (removal_y, half_span); no grain holds a
    floor window yet."""
    active, present, site_x, x_left, spacing, radius, hole_left, hole_skip = floor_geometry
    return Boundary(
        floor_active=active,
        present=present,
        site_x=site_x,
        x_left=x_left,
        spacing=spacing,
        floor_radius=radius,
        window_start=np.full(cap, -1, dtype=np.int64),
        window_spring=np.zeros((cap, FLOOR_WINDOW)),
        scratch=np.zeros(FLOOR_WINDOW),
        hole_left=hole_left,
        hole_skip=hole_skip,
        removal_y=exit[0],
        half_span=exit[1],
    )


def open_contacts(n: int, grains: Grains, verlet: VerletList, boundary: Boundary, floor: Floor | None) -> dict:
    """Open contacts and their springs: pairs (current indices i < j) and floor (grain, lattice site)."""
    g, v, b = grains, verlet, boundary
    rows = np.repeat(np.arange(n), v.count[:n])
    cols = np.concatenate([np.arange(c) for c in v.count[:n]]) if n else np.zeros(0, dtype=np.int64)
    j = v.nbr[rows, cols]
    dx = g.x[rows] - g.x[j]
    dy = g.y[rows] - g.y[j]
    touching = dx * dx + dy * dy < (0.5 * (g.d[rows] + g.d[j])) ** 2
    out = {"pair_i": rows[touching], "pair_j": j[touching], "pair_spring": v.spring[rows, cols][touching]}
    fi, fk, fs = [], [], []
    if floor is not None:
        site_x = floor.site_x()
        r_floor = 0.5 * floor.grain_diameter
        for i in np.nonzero(b.window_start[:n] >= 0)[0]:
            k0 = b.window_start[i]
            for s in range(FLOOR_WINDOW):
                # slots count present sites: past the hole's left border they skip the hole
                k = k0 + s + (b.hole_skip if k0 <= b.hole_left < k0 + s else 0)
                if k >= site_x.shape[0] or not b.present[k]:
                    continue
                if (g.x[i] - site_x[k]) ** 2 + g.y[i] ** 2 < (0.5 * g.d[i] + r_floor) ** 2:
                    fi.append(i)
                    fk.append(k)
                    fs.append(b.window_spring[i, s])
    out["floor_i"] = np.asarray(fi, dtype=np.int64)
    out["floor_site"] = np.asarray(fk, dtype=np.int64)
    out["floor_spring"] = np.asarray(fs, dtype=np.float64)
    return out


def contact_forces(c: dict, grains: Grains, law: ContactLaw, params: Params, floor: Floor | None) -> dict:
    """The open contacts ``c`` (:func:`open_contacts`) with their forces on i (pairs) or on the grain
    (floor): normal ``*_fn`` = k_n delta - gamma v_n at the current velocities (positive:
    repulsive) and tangential ``*_ft`` (the stored spring), for drawing force chains."""
    g, p = grains, params
    i, j = c["pair_i"], c["pair_j"].astype(np.int64)
    dx, dy = g.x[i] - g.x[j], g.y[i] - g.y[j]
    r = np.hypot(dx, dy)
    nx, ny = dx / r, dy / r
    m_eff = g.m[i] * g.m[j] / (g.m[i] + g.m[j])
    m_floor = g.m[c["floor_i"]]
    if law.damping_mass > 0.0:
        m_eff, m_floor = np.full_like(m_eff, law.damping_mass), np.full_like(m_floor, law.damping_mass)
    v_n = (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny
    fn = p.kn * (0.5 * (g.d[i] + g.d[j]) - r) - law.gamma_coef * np.sqrt(m_eff) * v_n
    k = c["floor_i"]
    if k.size:
        site_x = floor.site_x()[c["floor_site"]]
        fdx, fdy = g.x[k] - site_x, g.y[k]
        fr = np.hypot(fdx, fdy)
        fv_n = (g.vx[k] * fdx + g.vy[k] * fdy) / fr
        ffn = p.kn * (0.5 * g.d[k] + 0.5 * floor.grain_diameter - fr) - law.gamma_coef * np.sqrt(m_floor) * fv_n
    else:
        ffn = np.zeros(0)
    if p.clip_tensile:
        fn, ffn = np.maximum(fn, 0.0), np.maximum(ffn, 0.0)
    ft, fft = c["pair_spring"], c["floor_spring"]
    if law.spring_kept:  # the applied force: the stored spring capped at the Coulomb limit
        ft = np.clip(ft, -p.mu * np.abs(fn), p.mu * np.abs(fn))
        fft = np.clip(fft, -p.mu * np.abs(ffn), p.mu * np.abs(ffn))
    return {**c, "pair_fn": fn, "pair_ft": ft, "floor_fn": ffn, "floor_ft": fft}


def write_new_grains(grains, verlet, boundary, n0: int, ids, pos, dia, vel, spin, params: Params) -> None:
    """Rows n0 … n0 + k of every bundle for k new grains: each field of :class:`Grains` (gravity as
    their force), no neighbours and no floor window yet."""
    sl = slice(n0, n0 + ids.shape[0])
    m = params.mass(dia)
    rows = {
        "ids": ids,
        "x": pos[:, 0],
        "y": pos[:, 1],
        "vx": vel[:, 0],
        "vy": vel[:, 1],
        "om": spin,
        "fx": 0.0,
        "fy": -m * params.gravity,
        "tq": 0.0,
        "d": dia,
        "m": m,
        "inv_m": 1.0 / m,
        "inv_i": 8.0 / (m * dia * dia),
    }
    for name, field in zip(Grains._fields, grains):  # every field of the bundle, or a KeyError
        field[sl] = rows[name]
    boundary.window_start[sl] = -1
    boundary.window_spring[sl] = 0.0
    verlet.count[sl] = 0


def copy_rows(old: tuple, new: tuple, n: int) -> None:
    """Rows 0 … n-1 of the (grains, verlet, boundary) bundles ``old`` into the larger ``new``."""
    (old_g, old_v, old_b), (new_g, new_v, new_b) = old, new
    for to, source in zip(new_g, old_g):
        to[:n] = source[:n]
    for name in ("nbr", "spring", "gamma", "count", "x_ref", "y_ref"):
        getattr(new_v, name)[:n] = getattr(old_v, name)[:n]
    new_b.window_start[:n] = old_b.window_start[:n]
    new_b.window_spring[:n] = old_b.window_spring[:n]


def widened(old: VerletList) -> VerletList:
    """``old`` with rows twice as wide (a row overflowed), keeping the list and its springs."""
    cap, width = old.nbr.shape
    new = new_verlet(cap, width * 2, old.skin, old.cell_head)
    for name in ("nbr", "spring", "gamma"):
        getattr(new, name)[:, :width] = getattr(old, name)
    for name in ("count", "x_ref", "y_ref"):
        getattr(new, name)[:] = getattr(old, name)
    return new


def restore_floor_springs(boundary: Boundary, grains, sites, springs) -> None:
    """Saved floor springs back into the grains' windows (a grain's old window cleared first)."""
    if not grains.size:
        return
    boundary.window_start[grains] = -1
    boundary.window_spring[grains] = 0.0  # a grain without a window holds no floor springs
    bad = place_floor_springs(
        grains,
        np.asarray(sites, dtype=np.int64),
        np.asarray(springs, dtype=np.float64),
        boundary.window_start,
        boundary.window_spring,
        boundary.hole_left,
        boundary.hole_skip,
    )
    if bad >= 0:
        raise ValueError(f"floor springs of grain {grains[bad]} span more than {FLOOR_WINDOW} sites")


def restore_pair_springs(verlet: VerletList, pair_i, pair_j, springs) -> None:
    """Saved pair springs (by current index) back into a freshly built Verlet list."""
    pi = np.asarray(pair_i, dtype=np.int64)
    pj = np.asarray(pair_j, dtype=np.int64)
    lo, hi = np.minimum(pi, pj), np.maximum(pi, pj)
    # the stored value is the force on the lower index; swapping i and j keeps it (f t is antisymmetric)
    v = verlet
    missing = place_pair_springs(v.nbr, v.count, lo, hi, np.asarray(springs, dtype=np.float64), v.spring)
    if missing >= 0:
        raise ValueError(f"saved contact ({lo[missing]}, {hi[missing]}) is not within the neighbour cutoff")


def what_failed(status: int, ids, run: RunState, max_overlap: float) -> str:
    """The grain (by identity) a failed kernel reported, and how it failed."""
    info_i, info_f = run.info_i, run.info_f
    if status == Status.NONFINITE:
        return f"grain {int(ids[int(run.counters[Counter.BAD])])} became non-finite"
    i, j = int(info_i[IntInfo.BAD_I]), int(info_i[IntInfo.BAD_J])
    partner = "the floor" if j < 0 else f"grain {int(ids[j])}"
    return (
        f"grain {int(ids[i])} overlaps {partner} by {info_f[FloatInfo.BAD_OVERLAP]:.4g} "
        f"(limit {max_overlap:g} of a diameter)"
    )
