"""Velocity Verlet (kick-drift-kick) time loop, removal of grains that left, compaction.

One step: half kick with f(t); drift; grains below the floor leave (counted by
where: inside the floor span means through the hole, outside over the sides)
and the arrays are compacted in place; the Verlet list is rebuilt when a grain
moved more than half the skin; forces at x(t+dt) with the half-step
velocities (damping and the spring increment use them); second half kick.

The loop returns a status code instead of raising; the Python layer turns it
into an exception or grows a buffer and resumes (``resume=True`` skips the
kick and drift already done in the interrupted step).
"""

from numba import literal_unroll, njit

from .compile import KERNEL
from .forces import compute_forces
from .neighbours import build_verlet_list
from .state import Counter, Status

_HUGE = 1.0e12


@njit(**KERNEL)
def compact(n, grains, verlet, boundary, run):
    """Drop grains below ``boundary.removal_y``, keeping order, list rows and springs; returns the new n."""
    x, y = grains.x, grains.y
    nbr, spring, gamma, count = verlet.nbr, verlet.spring, verlet.gamma, verlet.count
    x_ref, y_ref = verlet.x_ref, verlet.y_ref
    window_start, window_spring = boundary.window_start, boundary.window_spring
    removal_y, half_length = boundary.removal_y, boundary.half_span
    state, new_index = run.counters, run.new_index
    kept = 0
    for i in range(n):
        if y[i] < removal_y:
            new_index[i] = -1
            if abs(x[i]) <= half_length:
                state[Counter.HOLE] += 1
            else:
                state[Counter.SIDES] += 1
        else:
            new_index[i] = kept
            kept += 1
    for i in range(n):
        k = new_index[i]
        if k < 0:
            continue
        for field in literal_unroll(grains):  # every per-grain array of the bundle, whatever it holds
            field[k] = field[i]
        x_ref[k] = x_ref[i]
        y_ref[k] = y_ref[i]
        c = 0
        for s in range(count[i]):
            j = new_index[nbr[i, s]]
            if j >= 0:
                nbr[k, c] = j
                spring[k, c] = spring[i, s]
                gamma[k, c] = gamma[i, s]
                c += 1
        count[k] = c
        window_start[k] = window_start[i]
        for s in range(window_spring.shape[1]):
            window_spring[k, s] = window_spring[i, s]
    return kept


@njit(**KERNEL)
def advance(nsteps, resume, dt, grains, verlet, boundary, law, run):
    """Advance up to ``nsteps`` steps; returns a :class:`Status`, completed steps in counters[STEPS].

    ``resume`` skips the kick and drift of the first step (already done by
    the call that was interrupted to grow a buffer).
    """
    x, y, vx, vy, om = grains.x, grains.y, grains.vx, grains.vy, grains.om
    fx, fy, tq, inv_m, inv_i = grains.fx, grains.fy, grains.tq, grains.inv_m, grains.inv_i
    x_ref, y_ref = verlet.x_ref, verlet.y_ref
    removal_y = boundary.removal_y
    gamma_coef, skin = law.gamma_coef, verlet.skin
    state = run.counters
    half = 0.5 * dt
    trigger = 0.25 * skin * skin  # rebuild once a grain moved skin/2
    state[Counter.STEPS] = 0
    for step in range(nsteps):
        n = state[Counter.N]
        if not (resume and step == 0):
            # no early exit, and counts for reductions: the loop vectorises
            broken = 0
            far = 0
            leaving = 0
            for i in range(n):
                vx[i] += fx[i] * inv_m[i] * half
                vy[i] += fy[i] * inv_m[i] * half
                om[i] += tq[i] * inv_i[i] * half
                x[i] += vx[i] * dt
                y[i] += vy[i] * dt
                # one test catches NaN and overflow: NaN propagates through the sum
                broken += 0 if abs(x[i]) + abs(y[i]) + abs(om[i]) < _HUGE else 1
                ddx = x[i] - x_ref[i]
                ddy = y[i] - y_ref[i]
                far += 1 if ddx * ddx + ddy * ddy > trigger else 0
                leaving += 1 if y[i] < removal_y else 0
            if broken > 0:  # rare: find the first broken grain
                for i in range(n):
                    if not (abs(x[i]) + abs(y[i]) + abs(om[i]) < _HUGE):
                        state[Counter.BAD] = i
                        return Status.NONFINITE
            if leaving > 0:
                n = compact(n, grains, verlet, boundary, run)
                state[Counter.N] = n
            if far > 0:
                state[Counter.REBUILD] = 1
        if state[Counter.REBUILD] == 1:
            bad = build_verlet_list(n, grains, verlet, gamma_coef, law.damping_mass)
            if bad >= 0:
                return Status.NEIGHBOUR_OVERFLOW
            state[Counter.REBUILD] = 0
            state[Counter.REBUILDS] += 1
        status = compute_forces(n, grains, verlet, boundary, law, dt, run)
        if status != Status.OK:
            return status
        for i in range(n):
            vx[i] += fx[i] * inv_m[i] * half
            vy[i] += fy[i] * inv_m[i] * half
            om[i] += tq[i] * inv_i[i] * half
        state[Counter.STEPS] = step + 1
        state[Counter.GRAIN_STEPS] += n
    return Status.OK
