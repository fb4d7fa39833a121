"""The Simulation: owns the arrays, grows buffers outside compiled code, runs
the kernels and turns their status codes into exceptions."""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from .core import integrate as _integrate
from .core.floor import FLOOR_WINDOW, place_floor_springs
from .core.forces import F_BAD_OVERLAP, F_FLOOR_X, F_FLOOR_Y, I_BAD_I, I_BAD_J, I_CONTACTS, I_SLIDING, compute_forces
from .core.neighbours import build_verlet_list, place_pair_springs
from .errors import StabilityError
from .params import Floor, Params

_GRAIN_ARRAYS = ("x", "y", "vx", "vy", "om", "fx", "fy", "tq", "d", "m", "inv_m", "inv_i", "x_ref", "y_ref")


class Simulation:
    """A 2-D scene of mobile disks, optionally on the floor lattice of MODEL.md.

    Parameters: ``positions`` (N, 2), ``diameters`` (N,), optional
    ``velocities`` (N, 2) and ``spins`` (N,), ``params`` (:class:`Params`),
    ``floor`` (:class:`Floor` or None), ``name`` (named in error messages).
    Grains keep an identity (``ids``: their index at creation or insertion)
    while the arrays are compacted as grains leave.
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
        pos = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
        dia = np.asarray(diameters, dtype=np.float64).reshape(-1)
        n = pos.shape[0]
        if dia.shape[0] != n:
            raise ValueError(f"{n} positions but {dia.shape[0]} diameters")
        vel = np.zeros((n, 2)) if velocities is None else np.asarray(velocities, dtype=np.float64).reshape(n, 2)
        spin = np.zeros(n) if spins is None else np.asarray(spins, dtype=np.float64).reshape(n)
        self._check_grains(pos, dia, vel, spin)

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
        self._gamma_coef = p.damping_ratio * 2.0 * math.sqrt(p.kn)
        self._friction = p.friction  # False: no tangential work at all (verification may force it on)

        cap = max(capacity or 0, n, 8)
        self._alloc_grains(cap)
        self._alloc_neighbours(cap, neighbour_capacity)
        self.state = np.zeros(9, dtype=np.int64)
        self._info_i = np.zeros(4, dtype=np.int64)
        self._info_f = np.zeros(3, dtype=np.float64)
        self._scratch = np.zeros(FLOOR_WINDOW)
        if floor is not None:
            self._floor_present = floor.present()
            self._floor_args = (True, self._floor_present, floor.x_left, floor.grain_diameter, 0.5 * floor.grain_diameter)
            self._half_length = 0.5 * floor.length
            self._removal_y = -p.removal_depth
        else:
            self._floor_present = np.zeros(1, dtype=np.uint8)
            self._floor_args = (False, self._floor_present, 0.0, 1.0, 0.0)
            self._half_length = math.inf
            self._removal_y = -math.inf
        self.steps_done = 0
        self._next_id = 0
        self._insert(pos, dia, vel, spin)
        self._initialise_forces()

    # ------------------------------------------------------------------ set-up
    @staticmethod
    def _check_grains(pos, dia, vel, spin) -> None:
        for label, a in (("positions", pos), ("diameters", dia), ("velocities", vel), ("spins", spin)):
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{label} must be finite")
        if np.any(dia <= 0):
            raise ValueError("diameters must be > 0")

    def _alloc_grains(self, cap: int) -> None:
        for name in _GRAIN_ARRAYS:
            setattr(self, "_" + name, np.zeros(cap))
        self._ids = np.zeros(cap, dtype=np.int64)
        self._window_start = np.full(cap, -1, dtype=np.int64)
        self._window_spring = np.zeros((cap, FLOOR_WINDOW))
        self._new_index = np.zeros(cap, dtype=np.int64)
        self._cell_next = np.zeros(cap, dtype=np.int64)

    def _alloc_neighbours(self, cap: int, width: int) -> None:
        self._nbr = np.zeros((cap, width), dtype=np.uint32)
        self._spring = np.zeros((cap, width))
        self._gamma = np.zeros((cap, width))
        self._count = np.zeros(cap, dtype=np.int64)
        self._nbr_new = np.zeros((cap, width), dtype=np.uint32)
        self._spring_new = np.zeros((cap, width))
        self._gamma_new = np.zeros((cap, width))
        self._count_new = np.zeros(cap, dtype=np.int64)
        if not hasattr(self, "_cell_head"):
            self._cell_head = np.zeros(16384, dtype=np.int64)

    def _grow_grains(self, cap: int) -> None:
        """Re-allocate every per-grain buffer with a larger capacity, keeping the content."""
        old = {name: getattr(self, "_" + name) for name in _GRAIN_ARRAYS + ("ids", "window_start", "window_spring")}
        old_nbr = (self._nbr, self._spring, self._gamma, self._count)
        n = self.n
        self._alloc_grains(cap)
        self._alloc_neighbours(cap, old_nbr[0].shape[1])
        for name, a in old.items():
            getattr(self, "_" + name)[:n] = a[:n]
        for new, a in zip((self._nbr, self._spring, self._gamma, self._count), old_nbr):
            new[:n] = a[:n]

    def _grow_neighbours(self) -> None:
        """Widen the Verlet-list rows (a row overflowed), keeping the list and its springs."""
        old = (self._nbr, self._spring, self._gamma, self._count)
        cap, width = old[0].shape
        self._alloc_neighbours(cap, width * 2)
        self._nbr[:, :width] = old[0]
        self._spring[:, :width] = old[1]
        self._gamma[:, :width] = old[2]
        self._count[:] = old[3]

    def _insert(self, pos, dia, vel, spin) -> None:
        n0, k = self.n, pos.shape[0]
        if n0 + k > self._x.shape[0]:
            self._grow_grains(max(2 * self._x.shape[0], n0 + k))
        sl = slice(n0, n0 + k)
        m = self.params.mass(dia)
        self._x[sl], self._y[sl] = pos[:, 0], pos[:, 1]
        self._vx[sl], self._vy[sl], self._om[sl] = vel[:, 0], vel[:, 1], spin
        self._d[sl], self._m[sl] = dia, m
        self._inv_m[sl] = 1.0 / m
        self._inv_i[sl] = 8.0 / (m * dia * dia)
        self._fx[sl], self._fy[sl], self._tq[sl] = 0.0, -m * self.params.gravity, 0.0
        self._ids[sl] = np.arange(self._next_id, self._next_id + k)
        self._window_start[sl] = -1
        self._window_spring[sl] = 0.0
        self._count[sl] = 0
        self._next_id += k
        self.state[_integrate.S_N] = n0 + k
        self.state[_integrate.S_REBUILD] = 1

    def add_grains(self, positions, diameters, velocities=None, spins=None) -> np.ndarray:
        """Insert grains (they feel only gravity until the next force evaluation); returns their ids."""
        pos = np.asarray(positions, dtype=np.float64).reshape(-1, 2)
        dia = np.asarray(diameters, dtype=np.float64).reshape(-1)
        k = pos.shape[0]
        vel = np.zeros((k, 2)) if velocities is None else np.asarray(velocities, dtype=np.float64).reshape(k, 2)
        spin = np.zeros(k) if spins is None else np.asarray(spins, dtype=np.float64).reshape(k)
        self._check_grains(pos, dia, vel, spin)
        if k and float(np.min(self.params.mass(dia))) < self.params.mass(self.params.diameter_min) * (1 - 1e-12):
            raise ValueError("added grains are lighter than Params.diameter_min allows for the time step")
        first = self._next_id
        self._insert(pos, dia, vel, spin)
        return np.arange(first, first + k)

    def _rebuild(self) -> None:
        p = self.params
        while True:
            bad = build_verlet_list(
                self.n, self._x, self._y, self._d, self._m, p.skin, self._gamma_coef,
                self._cell_head, self._cell_next,
                self._nbr, self._spring, self._gamma, self._count,
                self._nbr_new, self._spring_new, self._gamma_new, self._count_new,
                self._x_ref, self._y_ref,
            )
            if bad < 0:
                break
            self._grow_neighbours()
        self.state[_integrate.S_REBUILD] = 0
        self.state[_integrate.S_REBUILDS] += 1

    def rebuild_neighbours(self) -> None:
        """Rebuild the Verlet list now (springs are carried over); forces are unchanged."""
        self._rebuild()

    def _forces(self, spring_dt: float) -> None:
        p = self.params
        status = compute_forces(
            self.n, self._x, self._y, self._vx, self._vy, self._om, self._d, self._m,
            self._fx, self._fy, self._tq,
            self._nbr, self._spring, self._gamma, self._count,
            *self._floor_args, self._window_start, self._window_spring, self._scratch,
            p.kn, p.kt, p.mu, self._gamma_coef, p.clip_tensile, self._friction, p.gravity, spring_dt, p.max_overlap,
            self._info_i, self._info_f,
        )
        if status != 0:
            self._raise(status)

    def _initialise_forces(self) -> None:
        """Forces at t0 without advancing the springs (spring increment dt = 0)."""
        self._rebuild()
        self._forces(0.0)

    def set_springs(self, pair_i, pair_j, pair_spring, floor_i, floor_site, floor_spring) -> None:
        """Restore tangential springs (pairs by current index i < j; floor by grain and lattice site)."""
        self._rebuild()
        pi = np.asarray(pair_i, dtype=np.int64)
        pj = np.asarray(pair_j, dtype=np.int64)
        lo, hi = np.minimum(pi, pj), np.maximum(pi, pj)
        # the stored value is the force on the lower index; swapping i and j keeps it (f t is antisymmetric)
        missing = place_pair_springs(self._nbr, self._count, lo, hi, np.asarray(pair_spring, dtype=np.float64), self._spring)
        if missing >= 0:
            raise ValueError(f"saved contact ({lo[missing]}, {hi[missing]}) is not within the neighbour cutoff")
        fi = np.asarray(floor_i, dtype=np.int64)
        if fi.size:
            if self.floor is None:
                raise ValueError("floor springs given for a scene without a floor")
            self._window_start[fi] = -1
            bad = place_floor_springs(fi, np.asarray(floor_site, dtype=np.int64), np.asarray(floor_spring, dtype=np.float64),
                                      self._window_start, self._window_spring)
            if bad >= 0:
                raise ValueError(f"floor springs of grain {fi[bad]} span more than {FLOOR_WINDOW} sites")
        self._forces(0.0)

    # ------------------------------------------------------------------ running
    def step(self, n: int = 1) -> None:
        """Advance ``n`` time steps."""
        if n < 0:
            raise ValueError("cannot step backwards")
        p = self.params
        resume = False
        remaining = int(n)
        while remaining > 0:
            status = _integrate.advance(
                remaining, resume, self.dt, self.state, self._info_i, self._info_f, self._ids,
                self._x, self._y, self._vx, self._vy, self._om, self._fx, self._fy, self._tq,
                self._d, self._m, self._inv_m, self._inv_i, self._x_ref, self._y_ref,
                self._nbr, self._spring, self._gamma, self._count,
                self._nbr_new, self._spring_new, self._gamma_new, self._count_new,
                self._cell_head, self._cell_next, self._new_index,
                *self._floor_args, self._half_length,
                self._window_start, self._window_spring, self._scratch,
                p.kn, p.kt, p.mu, self._gamma_coef, p.clip_tensile, self._friction, p.gravity,
                p.skin, p.max_overlap, self._removal_y,
            )
            done = int(self.state[_integrate.S_STEPS])
            self.steps_done += done
            remaining -= done
            if status == _integrate.NEIGHBOUR_OVERFLOW:
                # the interrupted step has drifted; widen the rows and finish it
                self._grow_neighbours()
                resume = True
                continue
            if status != 0:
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
        target = int(math.ceil((self.time + duration) / self.dt - 1e-9))
        self.step(max(target - self.steps_done, 0))

    def run_until(self, done: Callable[["Simulation"], bool], check_interval: float, max_duration: float) -> bool:
        """Run in slices of ``check_interval`` until ``done(sim)``; False if ``max_duration`` ran out first."""
        t_end = self.time + max_duration
        while self.time < t_end - 0.5 * self.dt:
            self.run(min(check_interval, t_end - self.time))
            if done(self):
                return True
        return False

    def _describe(self) -> str:
        p = self.params
        return (f"kn={p.kn:g}, kt={p.kt:g}, mu={p.mu:g}, damping_ratio={p.damping_ratio:g}, "
                f"clip_tensile={p.clip_tensile}, dt={self.dt:.6g}, stability bound={self.stability_bound:.6g}")

    def _raise(self, status: int) -> None:
        t = self.steps_done * self.dt
        if status == _integrate.NONFINITE:
            i = int(self.state[_integrate.S_BAD])
            where = f"grain {int(self._ids[i])} became non-finite"
        else:
            i, j = int(self._info_i[I_BAD_I]), int(self._info_i[I_BAD_J])
            partner = "the floor" if j < 0 else f"grain {int(self._ids[j])}"
            where = (f"grain {int(self._ids[i])} overlaps {partner} by {self._info_f[F_BAD_OVERLAP]:.4g} "
                     f"(limit {self.params.max_overlap:g} of a diameter)")
        raise StabilityError(f"scene {self.name!r} unstable at t = {t:.6g}: {where} ({self._describe()})")

    # ------------------------------------------------------------------ observables
    @property
    def n(self) -> int:
        return int(self.state[_integrate.S_N])

    @property
    def time(self) -> float:
        return self.steps_done * self.dt

    @property
    def positions(self) -> np.ndarray:
        return np.column_stack((self._x[: self.n], self._y[: self.n]))

    @property
    def velocities(self) -> np.ndarray:
        return np.column_stack((self._vx[: self.n], self._vy[: self.n]))

    @property
    def spins(self) -> np.ndarray:
        return self._om[: self.n].copy()

    @property
    def diameters(self) -> np.ndarray:
        return self._d[: self.n].copy()

    @property
    def masses(self) -> np.ndarray:
        return self._m[: self.n].copy()

    @property
    def ids(self) -> np.ndarray:
        return self._ids[: self.n].copy()

    @property
    def forces(self) -> np.ndarray:
        """Net force (gravity included) on each grain, at the last evaluation."""
        return np.column_stack((self._fx[: self.n], self._fy[: self.n]))

    @property
    def torques(self) -> np.ndarray:
        return self._tq[: self.n].copy()

    @property
    def left_through_hole(self) -> int:
        return int(self.state[_integrate.S_HOLE])

    @property
    def left_over_sides(self) -> int:
        return int(self.state[_integrate.S_SIDES])

    @property
    def grain_steps(self) -> int:
        """Grain-steps integrated so far: the work this scene has cost."""
        return int(self.state[_integrate.S_GRAIN_STEPS])

    @property
    def rebuilds(self) -> int:
        return int(self.state[_integrate.S_REBUILDS])

    @property
    def contact_count(self) -> int:
        return int(self._info_i[I_CONTACTS])

    @property
    def sliding_count(self) -> int:
        """Contacts whose spring was truncated at the Coulomb limit in the last step."""
        return int(self._info_i[I_SLIDING])

    def kinetic_energy(self) -> float:
        n = self.n
        m, d = self._m[:n], self._d[:n]
        inertia = m * d * d / 8.0
        return float(0.5 * np.sum(m * (self._vx[:n] ** 2 + self._vy[:n] ** 2)) + 0.5 * np.sum(inertia * self._om[:n] ** 2))

    def floor_force(self) -> tuple[float, float]:
        """(Fx, Fy) exerted by the grains on the floor at the last force evaluation."""
        return float(self._info_f[F_FLOOR_X]), float(self._info_f[F_FLOOR_Y])

    def contacts(self) -> dict[str, np.ndarray]:
        """Open contacts and their springs: pairs (current indices i < j) and floor (grain, lattice site)."""
        n = self.n
        rows = np.repeat(np.arange(n), self._count[:n])
        cols = np.concatenate([np.arange(c) for c in self._count[:n]]) if n else np.zeros(0, dtype=np.int64)
        j = self._nbr[rows, cols]
        dx = self._x[rows] - self._x[j]
        dy = self._y[rows] - self._y[j]
        touching = dx * dx + dy * dy < (0.5 * (self._d[rows] + self._d[j])) ** 2
        out = {"pair_i": rows[touching], "pair_j": j[touching], "pair_spring": self._spring[rows, cols][touching]}
        fi, fk, fs = [], [], []
        if self.floor is not None:
            site_x = self.floor.site_x()
            r_floor = 0.5 * self.floor.grain_diameter
            for i in np.nonzero(self._window_start[:n] >= 0)[0]:
                k0 = self._window_start[i]
                for s in range(FLOOR_WINDOW):
                    k = k0 + s
                    if k >= site_x.shape[0] or not self._floor_present[k]:
                        continue
                    if (self._x[i] - site_x[k]) ** 2 + self._y[i] ** 2 < (0.5 * self._d[i] + r_floor) ** 2:
                        fi.append(i)
                        fk.append(k)
                        fs.append(self._window_spring[i, s])
        out["floor_i"] = np.asarray(fi, dtype=np.int64)
        out["floor_site"] = np.asarray(fk, dtype=np.int64)
        out["floor_spring"] = np.asarray(fs, dtype=np.float64)
        return out
