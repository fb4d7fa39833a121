"""The Simulation: owns the arrays, grows buffers outside compiled code, runs
the kernels and turns their status codes into exceptions."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .core.figures import landed_figures, state_figures
from .core.floor import FLOOR_WINDOW, place_floor_springs
from .core.forces import compute_forces
from .core.integrate import advance
from .core.neighbours import build_verlet_list, place_pair_springs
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
from .errors import StabilityError
from .params import Floor, Params

_CELLS = 16384  # cell-list buffer; a box needing more cells uses larger ones (still correct)
_FIXED_MASS = 1e100  # a fixed grain damps like a wall (m_eff -> m_i); 1e300 would overflow products
#: A grain given a velocity may move at most this fraction of its radius in one step.  Faster,
#: it could pass through a neighbour between two force evaluations; a grain falling from
#: y = 1000 at the default step moves 0.1 of its radius per step.
MAX_STEP_FRACTION = 0.25


class Simulation:
    """A 2-D scene of mobile disks, optionally on the floor lattice of docs/model.md.

    Parameters: ``positions`` (N, 2), ``diameters`` (N,), optional
    ``velocities`` (N, 2) and ``spins`` (N,), ``params`` (:class:`Params`),
    ``floor`` (:class:`Floor` or None), ``name`` (named in error messages).
    Grains keep an identity (``ids``: their index at creation or insertion)
    while the arrays are compacted as grains leave.

    The state lives in the five bundles of :mod:`pilesim.core.state`; this
    class allocates them, grows them outside compiled code when a buffer is
    full, runs the kernels and turns their status codes into exceptions.
    """

    def __init__(
        self,
        positions,
        diameters,
        velocities=None,
        spins=None,
        params: Params | None = None,
        floor: Floor | None = None,
        *,
        name: str = "scene",
        capacity: int | None = None,
        neighbour_capacity: int = 16,
    ) -> None:
        self.params = params if params is not None else Params()
        self.floor = floor
        self.name = name
        pos, dia, vel, spin = self._grain_arrays(positions, diameters, velocities, spins)
        n = pos.shape[0]

        p = self.params
        lightest = p.mass(p.diameter_min)
        if n:
            lightest = min(lightest, float(np.min(p.mass(dia))))
        self.stability_bound = p.stability_bound(lightest)
        self.dt = p.time_step(lightest)
        if self.dt >= self.stability_bound:
            raise StabilityError(
                f"scene {name!r}: dt = {self.dt:.6g} is beyond the stability bound "
                f"{self.stability_bound:.6g} of the stiffest mode ({self._describe()})"
            )
        self._check_speeds(vel, dia)
        self._law = ContactLaw(
            kn=float(p.kn),
            kt=float(p.kt),
            mu=float(p.mu),
            gamma_coef=p.damping_ratio * 2.0 * math.sqrt(p.kn),
            clip_tensile=bool(p.clip_tensile),
            friction=bool(p.friction),
            gravity=float(p.gravity),
            max_overlap=float(p.max_overlap),
        )
        if floor is not None:
            present = floor.present()
            self._floor_geometry = (
                True,
                present,
                float(floor.x_left),
                float(floor.grain_diameter),
                0.5 * floor.grain_diameter,
            )
            self._exit = (-float(p.removal_depth), 0.5 * float(floor.length))
        else:
            self._floor_geometry = (False, np.zeros(1, dtype=np.uint8), 0.0, 1.0, 0.0)
            self._exit = (-math.inf, math.inf)
        cap = max(capacity or 0, n, 8)
        self._allocate(cap, neighbour_capacity)
        self._run = RunState(
            counters=np.zeros(N_COUNTERS, dtype=np.int64),
            info_i=np.zeros(len(IntInfo), dtype=np.int64),
            info_f=np.zeros(len(FloatInfo), dtype=np.float64),
            new_index=np.zeros(cap, dtype=np.int64),
        )
        self.steps_done = 0
        self._time_origin = (0.0, 0)  # (time, steps_done) when dt was last set
        self._next_id = 0
        self._insert(pos, dia, vel, spin)
        self._initialise_forces()

    # ------------------------------------------------------------------ buffers
    @staticmethod
    def _grain_arrays(positions, diameters, velocities, spins):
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

    def _check_speeds(self, vel, dia) -> None:
        """Refuse velocities that would carry a grain more than MAX_STEP_FRACTION of its radius in one step."""
        if not len(dia):
            return
        travel = np.hypot(vel[:, 0], vel[:, 1]) * self.dt
        limit = MAX_STEP_FRACTION * 0.5 * dia
        bad = np.nonzero(travel > limit)[0]
        if bad.size:
            i = int(bad[np.argmax(travel[bad] / limit[bad])])
            raise StabilityError(
                f"scene {self.name!r}: a grain given speed {travel[i] / self.dt:.4g} would move {travel[i]:.3g} "
                f"in one step, more than {MAX_STEP_FRACTION:g} of its radius {0.5 * dia[i]:.3g} (speed limit "
                f"{limit[i] / self.dt:.4g} at dt = {self.dt:.4g}); it could pass through a neighbour "
                f"({self._describe()})"
            )

    @staticmethod
    def _new_verlet(cap: int, width: int, skin: float, cell_head=None) -> VerletList:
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
            cell_head=np.zeros(_CELLS, dtype=np.int64) if cell_head is None else cell_head,
            cell_next=np.zeros(cap, dtype=np.int64),
            skin=float(skin),
        )

    def _new_boundary(self, cap: int) -> Boundary:
        active, present, x_left, spacing, radius = self._floor_geometry
        return Boundary(
            floor_active=active,
            present=present,
            x_left=x_left,
            spacing=spacing,
            floor_radius=radius,
            window_start=np.full(cap, -1, dtype=np.int64),
            window_spring=np.zeros((cap, FLOOR_WINDOW)),
            scratch=np.zeros(FLOOR_WINDOW),
            removal_y=self._exit[0],
            half_span=self._exit[1],
        )

    def _allocate(self, cap: int, width: int) -> None:
        self._grains = Grains(np.zeros(cap, dtype=np.int64), *(np.zeros(cap) for _ in Grains._fields[1:]))
        self._verlet = self._new_verlet(cap, width, self.params.skin)
        self._boundary = self._new_boundary(cap)

    def _grow_grains(self, cap: int) -> None:
        """Re-allocate every per-grain buffer with a larger capacity, keeping the content."""
        n = self.n
        old_g, old_v, old_b = self._grains, self._verlet, self._boundary
        self._allocate(cap, old_v.nbr.shape[1])
        for new, old in zip(self._grains, old_g):
            new[:n] = old[:n]
        for name in ("nbr", "spring", "gamma", "count", "x_ref", "y_ref"):
            getattr(self._verlet, name)[:n] = getattr(old_v, name)[:n]
        self._boundary.window_start[:n] = old_b.window_start[:n]
        self._boundary.window_spring[:n] = old_b.window_spring[:n]
        self._run = self._run._replace(new_index=np.zeros(cap, dtype=np.int64))

    def _grow_neighbours(self) -> None:
        """Widen the Verlet-list rows (a row overflowed), keeping the list and its springs."""
        old = self._verlet
        cap, width = old.nbr.shape
        self._verlet = self._new_verlet(cap, width * 2, old.skin, old.cell_head)
        for name in ("nbr", "spring", "gamma"):
            getattr(self._verlet, name)[:, :width] = getattr(old, name)
        for name in ("count", "x_ref", "y_ref"):
            getattr(self._verlet, name)[:] = getattr(old, name)

    def _insert(self, pos, dia, vel, spin) -> None:
        n0, k = self.n, pos.shape[0]
        if n0 + k > self._grains.x.shape[0]:
            self._grow_grains(max(2 * self._grains.x.shape[0], n0 + k))
        g = self._grains
        sl = slice(n0, n0 + k)
        m = self.params.mass(dia)
        g.x[sl], g.y[sl] = pos[:, 0], pos[:, 1]
        g.vx[sl], g.vy[sl], g.om[sl] = vel[:, 0], vel[:, 1], spin
        g.d[sl], g.m[sl] = dia, m
        g.inv_m[sl] = 1.0 / m
        g.inv_i[sl] = 8.0 / (m * dia * dia)
        g.fx[sl], g.fy[sl], g.tq[sl] = 0.0, -m * self.params.gravity, 0.0
        g.ids[sl] = np.arange(self._next_id, self._next_id + k)
        self._boundary.window_start[sl] = -1
        self._boundary.window_spring[sl] = 0.0
        self._verlet.count[sl] = 0
        self._next_id += k
        self._run.counters[Counter.N] = n0 + k
        self._run.counters[Counter.REBUILD] = 1

    # ------------------------------------------------------------------ changing the scene
    def add_grains(self, positions, diameters, velocities=None, spins=None) -> np.ndarray:
        """Insert grains at the given state (they feel only gravity until the next
        force evaluation); returns their ids."""
        pos, dia, vel, spin = self._grain_arrays(positions, diameters, velocities, spins)
        k = pos.shape[0]
        if k and float(np.min(self.params.mass(dia))) < self.params.mass(self.params.diameter_min) * (1 - 1e-12):
            raise ValueError("added grains are lighter than Params.diameter_min allows for the time step")
        self._check_speeds(vel, dia)
        first = self._next_id
        self._insert(pos, dia, vel, spin)
        return np.arange(first, first + k)

    def set_velocities(self, velocities=None, spins=None) -> None:
        """Replace the velocities (N, 2) and/or spins (N,) of the grains present (None: keep)."""
        n = self.n
        g = self._grains
        if velocities is not None:
            v = np.asarray(velocities, dtype=np.float64).reshape(n, 2)
            if not np.all(np.isfinite(v)):
                raise ValueError("velocities must be finite")
            self._check_speeds(v, g.d[:n])
            g.vx[:n], g.vy[:n] = v[:, 0], v[:, 1]
        if spins is not None:
            w = np.asarray(spins, dtype=np.float64).reshape(n)
            if not np.all(np.isfinite(w)):
                raise ValueError("spins must be finite")
            g.om[:n] = w

    def set_time_step(self, dt: float, *, allow_unstable: bool = False) -> None:
        """Use the step ``dt`` from now on; ``time`` goes on from its present value.

        A step at or beyond the stability bound is refused unless
        ``allow_unstable`` (the measurement of the bound itself needs it)."""
        dt = float(dt)
        if not (math.isfinite(dt) and dt > 0):
            raise ValueError(f"dt must be a finite number > 0, got {dt!r}")
        if dt >= self.stability_bound and not allow_unstable:
            raise StabilityError(
                f"scene {self.name!r}: dt = {dt:.6g} is beyond the stability bound "
                f"{self.stability_bound:.6g} of the stiffest mode ({self._describe()})"
            )
        self._time_origin = (self.time, self.steps_done)
        self.dt = dt

    def fix_grains(self, indices) -> None:
        """Hold grains (current indices) in place: never integrated, and as
        heavy as a wall, so a contact's dashpot uses the mobile partner's mass."""
        idx = np.asarray(indices, dtype=np.int64)
        g = self._grains
        g.m[idx], g.inv_m[idx], g.inv_i[idx] = _FIXED_MASS, 0.0, 0.0
        g.vx[idx], g.vy[idx], g.om[idx] = 0.0, 0.0, 0.0
        self._run.counters[Counter.REBUILD] = 1  # the pair dashpots depend on the masses

    def set_exit(self, removal_y: float, half_span: float) -> None:
        """Grains whose centre falls below ``removal_y`` leave, counted through the
        hole if |x| <= ``half_span`` (a scene without a Floor has no exit by default)."""
        self._exit = (float(removal_y), float(half_span))
        self._boundary = self._boundary._replace(removal_y=self._exit[0], half_span=self._exit[1])

    def set_tangential_path(self, on: bool) -> None:
        """Run the tangential computation even when mu = 0 or kt = 0 (it then
        changes nothing): for measuring what skipping it saves."""
        self._law = self._law._replace(friction=bool(on) or self.params.friction)

    # ------------------------------------------------------------------ kernels
    @property
    def kernel_state(self) -> tuple[Grains, VerletList, Boundary, ContactLaw, RunState]:
        """The bundles the kernels work on (live arrays: for benchmarks and tests of the kernels)."""
        return self._grains, self._verlet, self._boundary, self._law, self._run

    def _rebuild(self) -> None:
        while build_verlet_list(self.n, self._grains, self._verlet, self._law.gamma_coef) >= 0:
            self._grow_neighbours()
        self._run.counters[Counter.REBUILD] = 0
        self._run.counters[Counter.REBUILDS] += 1

    def rebuild_neighbours(self) -> None:
        """Rebuild the Verlet list now (springs are carried over); forces are unchanged."""
        self._rebuild()

    def _forces(self, spring_dt: float) -> None:
        status = compute_forces(self.n, self._grains, self._verlet, self._boundary, self._law, spring_dt, self._run)
        if status != Status.OK:
            self._raise(status)

    def _initialise_forces(self) -> None:
        """Forces at t0 without advancing the springs (spring increment dt = 0)."""
        self._rebuild()
        self._forces(0.0)

    def set_springs(self, pair_i, pair_j, pair_spring, floor_i, floor_site, floor_spring) -> None:
        """Restore tangential springs (pairs by current index i < j; floor by grain and lattice site)."""
        self._rebuild()
        v, b = self._verlet, self._boundary
        pi = np.asarray(pair_i, dtype=np.int64)
        pj = np.asarray(pair_j, dtype=np.int64)
        lo, hi = np.minimum(pi, pj), np.maximum(pi, pj)
        # the stored value is the force on the lower index; swapping i and j keeps it (f t is antisymmetric)
        missing = place_pair_springs(v.nbr, v.count, lo, hi, np.asarray(pair_spring, dtype=np.float64), v.spring)
        if missing >= 0:
            raise ValueError(f"saved contact ({lo[missing]}, {hi[missing]}) is not within the neighbour cutoff")
        fi = np.asarray(floor_i, dtype=np.int64)
        if fi.size:
            if self.floor is None:
                raise ValueError("floor springs given for a scene without a floor")
            b.window_start[fi] = -1
            b.window_spring[fi] = 0.0  # a grain without a window holds no floor springs
            bad = place_floor_springs(
                fi,
                np.asarray(floor_site, dtype=np.int64),
                np.asarray(floor_spring, dtype=np.float64),
                b.window_start,
                b.window_spring,
            )
            if bad >= 0:
                raise ValueError(f"floor springs of grain {fi[bad]} span more than {FLOOR_WINDOW} sites")
        self._forces(0.0)

    # ------------------------------------------------------------------ running
    def step(self, n: int = 1) -> None:
        """Advance ``n`` time steps."""
        if n < 0:
            raise ValueError("cannot step backwards")
        resume = False
        remaining = int(n)
        while remaining > 0:
            status = advance(
                remaining, resume, self.dt, self._grains, self._verlet, self._boundary, self._law, self._run
            )
            done = int(self._run.counters[Counter.STEPS])
            self.steps_done += done
            remaining -= done
            if status == Status.NEIGHBOUR_OVERFLOW:
                # the interrupted step has drifted; widen the rows and finish it
                self._grow_neighbours()
                resume = True
                continue
            if status != Status.OK:
                self.steps_done += 1  # the failing step was under way
                self._raise(status)
            resume = False

    def run(self, duration: float) -> None:
        """Advance to the first step at or after ``time + duration``.

        The target is an absolute step count, so run(4) and four run(1) take
        the same steps (and give bit-identical states).
        """
        if not math.isfinite(duration) or duration < 0:
            raise ValueError(f"duration must be finite and >= 0, got {duration!r}")
        t0, s0 = self._time_origin
        target = s0 + int(math.ceil((self.time + duration - t0) / self.dt - 1e-9))
        self.step(max(target - self.steps_done, 0))

    def run_until(self, done: Callable[[Simulation], bool], check_interval: float, max_duration: float) -> bool:
        """Run in slices of ``check_interval`` until ``done(sim)``; False if ``max_duration`` ran out first."""
        t_end = self.time + max_duration
        while self.time < t_end - 0.5 * self.dt:
            self.run(min(check_interval, t_end - self.time))
            if done(self):
                return True
        return False

    def _describe(self) -> str:
        p = self.params
        return (
            f"kn={p.kn:g}, kt={p.kt:g}, mu={p.mu:g}, damping_ratio={p.damping_ratio:g}, "
            f"clip_tensile={p.clip_tensile}, dt={self.dt:.6g}, stability bound={self.stability_bound:.6g}"
        )

    def _raise(self, status: int) -> None:
        t = self.time
        ids, info_i, info_f = self._grains.ids, self._run.info_i, self._run.info_f
        if status == Status.NONFINITE:
            i = int(self._run.counters[Counter.BAD])
            where = f"grain {int(ids[i])} became non-finite"
        else:
            i, j = int(info_i[IntInfo.BAD_I]), int(info_i[IntInfo.BAD_J])
            partner = "the floor" if j < 0 else f"grain {int(ids[j])}"
            where = (
                f"grain {int(ids[i])} overlaps {partner} by {info_f[FloatInfo.BAD_OVERLAP]:.4g} "
                f"(limit {self.params.max_overlap:g} of a diameter)"
            )
        raise StabilityError(f"scene {self.name!r} unstable at t = {t:.6g}: {where} ({self._describe()})")

    # ------------------------------------------------------------------ observables
    @property
    def n(self) -> int:
        return int(self._run.counters[Counter.N])

    @property
    def time(self) -> float:
        t0, s0 = self._time_origin
        return t0 + (self.steps_done - s0) * self.dt

    @property
    def positions(self) -> np.ndarray:
        return np.column_stack((self._grains.x[: self.n], self._grains.y[: self.n]))

    @property
    def velocities(self) -> np.ndarray:
        return np.column_stack((self._grains.vx[: self.n], self._grains.vy[: self.n]))

    @property
    def spins(self) -> np.ndarray:
        return self._grains.om[: self.n].copy()

    @property
    def diameters(self) -> np.ndarray:
        return self._grains.d[: self.n].copy()

    @property
    def masses(self) -> np.ndarray:
        return self._grains.m[: self.n].copy()

    @property
    def ids(self) -> np.ndarray:
        return self._grains.ids[: self.n].copy()

    @property
    def forces(self) -> np.ndarray:
        """Net force (gravity included) on each grain, at the last evaluation."""
        return np.column_stack((self._grains.fx[: self.n], self._grains.fy[: self.n]))

    @property
    def torques(self) -> np.ndarray:
        return self._grains.tq[: self.n].copy()

    @property
    def left_through_hole(self) -> int:
        return int(self._run.counters[Counter.HOLE])

    @property
    def left_over_sides(self) -> int:
        return int(self._run.counters[Counter.SIDES])

    @property
    def grain_steps(self) -> int:
        """Grain-steps integrated so far: the work this scene has cost."""
        return int(self._run.counters[Counter.GRAIN_STEPS])

    @property
    def rebuilds(self) -> int:
        return int(self._run.counters[Counter.REBUILDS])

    @property
    def contact_count(self) -> int:
        return int(self._run.info_i[IntInfo.CONTACTS])

    @property
    def sliding_count(self) -> int:
        """Contacts whose spring was truncated at the Coulomb limit in the last step."""
        return int(self._run.info_i[IntInfo.SLIDING])

    def kinetic_energy(self) -> float:
        return self.state_figures()[1]

    def state_figures(self) -> tuple[float, float, float]:
        """(largest net force on a grain, kinetic energy, total mass), in one compiled pass."""
        return state_figures(self.n, self._grains)

    def landed_figures(self) -> tuple[int, float]:
        """(count, top of the highest) of the grains not in exact free fall (top -inf if none)."""
        count, top = landed_figures(self.n, self._grains)
        return int(count), float(top)

    def floor_force(self) -> tuple[float, float]:
        """(Fx, Fy) exerted by the grains on the floor at the last force evaluation."""
        return float(self._run.info_f[FloatInfo.FLOOR_X]), float(self._run.info_f[FloatInfo.FLOOR_Y])

    @property
    def peak_overlap(self) -> float:
        """The largest overlap of any contact since the scene began (or the last reset), as a
        fraction of the larger diameter of the pair: how close the run came to ``Params.max_overlap``."""
        return float(self._run.info_f[FloatInfo.PEAK_OVERLAP])

    def reset_peak_overlap(self) -> None:
        self._run.info_f[FloatInfo.PEAK_OVERLAP] = 0.0

    def neighbour_pairs(self) -> set[tuple[int, int]]:
        """The (i, j) pairs of the Verlet list, current indices, i < j."""
        v = self._verlet
        return {(i, int(v.nbr[i, s])) for i in range(self.n) for s in range(int(v.count[i]))}

    def contact_forces(self) -> dict[str, np.ndarray]:
        """The open contacts of :meth:`contacts` with their forces on i (pairs) or on the grain
        (floor): normal ``*_fn`` = k_n delta - gamma v_n at the current velocities (positive:
        repulsive) and tangential ``*_ft`` (the stored spring), for drawing force chains."""
        c = self.contacts()
        g, law, p = self._grains, self._law, self.params
        i, j = c["pair_i"], c["pair_j"].astype(np.int64)
        dx, dy = g.x[i] - g.x[j], g.y[i] - g.y[j]
        r = np.hypot(dx, dy)
        nx, ny = dx / r, dy / r
        m_eff = g.m[i] * g.m[j] / (g.m[i] + g.m[j])
        v_n = (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny
        fn = p.kn * (0.5 * (g.d[i] + g.d[j]) - r) - law.gamma_coef * np.sqrt(m_eff) * v_n
        k = c["floor_i"]
        if k.size:
            site_x = self.floor.site_x()[c["floor_site"]]
            fdx, fdy = g.x[k] - site_x, g.y[k]
            fr = np.hypot(fdx, fdy)
            fv_n = (g.vx[k] * fdx + g.vy[k] * fdy) / fr
            ffn = p.kn * (0.5 * g.d[k] + 0.5 * self.floor.grain_diameter - fr) - law.gamma_coef * np.sqrt(g.m[k]) * fv_n
        else:
            ffn = np.zeros(0)
        if p.clip_tensile:
            fn, ffn = np.maximum(fn, 0.0), np.maximum(ffn, 0.0)
        return {**c, "pair_fn": fn, "pair_ft": c["pair_spring"], "floor_fn": ffn, "floor_ft": c["floor_spring"]}

    def contacts(self) -> dict[str, np.ndarray]:
        """Open contacts and their springs: pairs (current indices i < j) and floor (grain, lattice site)."""
        n = self.n
        g, v, b = self._grains, self._verlet, self._boundary
        rows = np.repeat(np.arange(n), v.count[:n])
        cols = np.concatenate([np.arange(c) for c in v.count[:n]]) if n else np.zeros(0, dtype=np.int64)
        j = v.nbr[rows, cols]
        dx = g.x[rows] - g.x[j]
        dy = g.y[rows] - g.y[j]
        touching = dx * dx + dy * dy < (0.5 * (g.d[rows] + g.d[j])) ** 2
        out = {"pair_i": rows[touching], "pair_j": j[touching], "pair_spring": v.spring[rows, cols][touching]}
        fi, fk, fs = [], [], []
        if self.floor is not None:
            site_x = self.floor.site_x()
            r_floor = 0.5 * self.floor.grain_diameter
            for i in np.nonzero(b.window_start[:n] >= 0)[0]:
                k0 = b.window_start[i]
                for s in range(FLOOR_WINDOW):
                    k = k0 + s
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
