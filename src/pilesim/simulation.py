"""The Simulation: owns the arrays, grows buffers outside compiled code, runs
the kernels and turns their status codes into exceptions."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from .bundles import (
    contact_forces,
    contact_law,
    copy_rows,
    floor_geometry,
    grain_arrays,
    new_boundary,
    new_grains,
    new_run_state,
    new_verlet,
    open_contacts,
    restore_floor_springs,
    restore_pair_springs,
    what_failed,
    widened,
    write_new_grains,
)
from .core.figures import landed_figures, state_figures
from .core.forces import compute_forces
from .core.integrate import advance
from .core.neighbours import build_verlet_list
from .core.state import (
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

_FIXED_MASS = 1e100  # a fixed grain damps like a wall (m_eff -> m_i); 1e300 would overflow products
#: A grain given a velocity may move at most this fraction of its radius in one step.  Faster,
#: it could pass through a neighbour between two force evaluations; a grain falling from
#: y = 1000 at the default step moves 0.1 of its radius per step.
MAX_STEP_FRACTION = 0.25


def _grain_copy(field: str, doc: str) -> property:
    return property(lambda self: getattr(self._grains, field)[: self.n].copy(), doc=doc)


def _count(table: str, index: int, doc: str) -> property:
    return property(lambda self: int(getattr(self._run, table)[index]), doc=doc)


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
        pos, dia, vel, spin = grain_arrays(positions, diameters, velocities, spins)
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
        self._law = contact_law(p)
        self._floor_geometry, self._exit = floor_geometry(floor, p)
        cap = max(capacity or 0, n, 8)
        self._allocate(cap, neighbour_capacity)
        self._run = new_run_state(cap)
        self.steps_done = 0
        self._time_origin = (0.0, 0)  # (time, steps_done) when dt was last set
        self._next_id = 0
        self._insert(pos, dia, vel, spin)
        self._initialise_forces()

    # ------------------------------------------------------------------ buffers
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

    def _allocate(self, cap: int, width: int) -> None:
        self._grains = new_grains(cap)
        self._verlet = new_verlet(cap, width, self.params.skin)
        self._boundary = new_boundary(cap, self._floor_geometry, self._exit)

    def _grow_grains(self, cap: int) -> None:
        """Re-allocate every per-grain buffer with a larger capacity, keeping the content."""
        old = (self._grains, self._verlet, self._boundary)
        self._allocate(cap, self._verlet.nbr.shape[1])
        copy_rows(old, (self._grains, self._verlet, self._boundary), self.n)
        self._run = self._run._replace(new_index=np.zeros(cap, dtype=np.int64))

    def _grow_neighbours(self) -> None:
        """Widen the Verlet-list rows (a row overflowed), keeping the list and its springs."""
        self._verlet = widened(self._verlet)

    def _insert(self, pos, dia, vel, spin) -> None:
        n0, k = self.n, pos.shape[0]
        if n0 + k > self._grains.x.shape[0]:
            self._grow_grains(max(2 * self._grains.x.shape[0], n0 + k))
        ids = np.arange(self._next_id, self._next_id + k)
        write_new_grains(self._grains, self._verlet, self._boundary, n0, ids, pos, dia, vel, spin, self.params)
        self._next_id += k
        self._run.counters[Counter.N] = n0 + k
        self._run.counters[Counter.REBUILD] = 1

    # ------------------------------------------------------------------ changing the scene
    def add_grains(self, positions, diameters, velocities=None, spins=None) -> np.ndarray:
        """Insert grains at the given state (they feel only gravity until the next
        force evaluation); returns their ids."""
        pos, dia, vel, spin = grain_arrays(positions, diameters, velocities, spins)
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
        while build_verlet_list(self.n, self._grains, self._verlet, self._law.gamma_coef, self._law.damping_mass) >= 0:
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
        restore_pair_springs(self._verlet, pair_i, pair_j, pair_spring)
        fi = np.asarray(floor_i, dtype=np.int64)
        if fi.size and self.floor is None:
            raise ValueError("floor springs given for a scene without a floor")
        restore_floor_springs(self._boundary, fi, floor_site, floor_spring)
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
        where = what_failed(status, self._grains.ids, self._run, self.params.max_overlap)
        raise StabilityError(f"scene {self.name!r} unstable at t = {self.time:.6g}: {where} ({self._describe()})")

    # ------------------------------------------------------------------ observables
    # per-grain copies and counters, each read from its bundle
    spins = _grain_copy("om", "Spin of each grain.")
    diameters = _grain_copy("d", "Diameter of each grain.")
    masses = _grain_copy("m", "Mass of each grain.")
    ids = _grain_copy("ids", "Identity of each grain (its index at creation or insertion).")
    torques = _grain_copy("tq", "Net torque on each grain, at the last evaluation.")
    left_through_hole = _count("counters", Counter.HOLE, "Grains that left through the hole.")
    left_over_sides = _count("counters", Counter.SIDES, "Grains that left over the floor's ends.")
    grain_steps = _count("counters", Counter.GRAIN_STEPS, "Grain-steps integrated: the work this scene cost.")
    rebuilds = _count("counters", Counter.REBUILDS, "Verlet-list rebuilds so far.")
    contact_count = _count("info_i", IntInfo.CONTACTS, "Open contacts at the last force evaluation.")
    sliding_count = _count("info_i", IntInfo.SLIDING, "Contacts at Coulomb's limit in the last step.")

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
    def forces(self) -> np.ndarray:
        """Net force (gravity included) on each grain, at the last evaluation."""
        return np.column_stack((self._grains.fx[: self.n], self._grains.fy[: self.n]))

    def grain_fields(self, names) -> dict[str, np.ndarray]:
        """Copies of the named fields of the Grains bundle for the grains present (``ids``, ``x``, ...)."""
        return {name: getattr(self._grains, name)[: self.n].copy() for name in names}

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
        return contact_forces(self.contacts(), self._grains, self._law, self.params, self.floor)

    def contacts(self) -> dict[str, np.ndarray]:
        """Open contacts and their springs: pairs (current indices i < j) and floor (grain, lattice site)."""
        return open_contacts(self.n, self._grains, self._verlet, self._boundary, self.floor)
