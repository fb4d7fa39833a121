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

from numba import njit

from .forces import OK, OVERLAP, compute_forces
from .neighbours import build_verlet_list

NONFINITE = 3
NEIGHBOUR_OVERFLOW = 5
STATUS_NAMES = {OK: "ok", NONFINITE: "non-finite state", OVERLAP: "overlap beyond the limit",
                NEIGHBOUR_OVERFLOW: "neighbour list full"}

# slots of the integer state array
S_N = 0  # grains in the system
S_REBUILD = 1  # 1: the Verlet list must be rebuilt before the next force evaluation
S_HOLE = 2  # grains that left through the hole
S_SIDES = 3  # grains that left over the sides
S_REBUILDS = 4  # list rebuilds so far
S_STEPS = 5  # steps completed by the last call
S_OVERFLOW = 6  # grain whose neighbour row overflowed
S_BAD = 7  # grain that became non-finite
S_GRAIN_STEPS = 8  # grain-steps integrated so far (the work done)

_HUGE = 1.0e12


@njit(cache=True, boundscheck=False, error_model="numpy")
def compact(
    n, removal_y, half_length, state, ids,
    x, y, vx, vy, om, fx, fy, tq, d, m, inv_m, inv_i, x_ref, y_ref,
    nbr, spring, gamma, count, window_start, window_spring, new_index,
):
    """Drop grains below ``removal_y``, keeping order, list rows and springs; returns the new n."""
    kept = 0
    for i in range(n):
        if y[i] < removal_y:
            new_index[i] = -1
            if abs(x[i]) <= half_length:
                state[S_HOLE] += 1
            else:
                state[S_SIDES] += 1
        else:
            new_index[i] = kept
            kept += 1
    for i in range(n):
        k = new_index[i]
        if k < 0:
            continue
        ids[k] = ids[i]
        x[k] = x[i]
        y[k] = y[i]
        vx[k] = vx[i]
        vy[k] = vy[i]
        om[k] = om[i]
        fx[k] = fx[i]
        fy[k] = fy[i]
        tq[k] = tq[i]
        d[k] = d[i]
        m[k] = m[i]
        inv_m[k] = inv_m[i]
        inv_i[k] = inv_i[i]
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


@njit(cache=True, boundscheck=False, error_model="numpy")
def advance(
    nsteps, resume, dt, state, info_i, info_f, ids,
    x, y, vx, vy, om, fx, fy, tq, d, m, inv_m, inv_i, x_ref, y_ref,
    nbr, spring, gamma, count, nbr_new, spring_new, gamma_new, count_new,
    cell_head, cell_next, new_index,
    use_floor, floor_present, x_left, spacing, floor_radius, half_length,
    window_start, window_spring, scratch,
    kn, kt, mu, gamma_coef, clip_tensile, friction, gravity, skin, max_overlap, removal_y,
):
    """Advance up to ``nsteps`` steps; returns a status code, completed steps in state[S_STEPS]."""
    half = 0.5 * dt
    trigger = 0.25 * skin * skin  # rebuild once a grain moved skin/2
    state[S_STEPS] = 0
    for step in range(nsteps):
        n = state[S_N]
        if not (resume and step == 0):
            moved = 0.0
            leaving = 0
            for i in range(n):
                vx[i] += fx[i] * inv_m[i] * half
                vy[i] += fy[i] * inv_m[i] * half
                om[i] += tq[i] * inv_i[i] * half
                x[i] += vx[i] * dt
                y[i] += vy[i] * dt
                # one test catches NaN and overflow: NaN propagates through the sum
                if not (abs(x[i]) + abs(y[i]) + abs(om[i]) < _HUGE):
                    state[S_BAD] = i
                    return NONFINITE
                ddx = x[i] - x_ref[i]
                ddy = y[i] - y_ref[i]
                moved = max(moved, ddx * ddx + ddy * ddy)
                if y[i] < removal_y:
                    leaving += 1
            if leaving > 0:
                n = compact(
                    n, removal_y, half_length, state, ids,
                    x, y, vx, vy, om, fx, fy, tq, d, m, inv_m, inv_i, x_ref, y_ref,
                    nbr, spring, gamma, count, window_start, window_spring, new_index,
                )
                state[S_N] = n
            if moved > trigger:
                state[S_REBUILD] = 1
        if state[S_REBUILD] == 1:
            bad = build_verlet_list(
                n, x, y, d, m, skin, gamma_coef, cell_head, cell_next,
                nbr, spring, gamma, count, nbr_new, spring_new, gamma_new, count_new,
                x_ref, y_ref,
            )
            if bad >= 0:
                state[S_OVERFLOW] = bad
                return NEIGHBOUR_OVERFLOW
            state[S_REBUILD] = 0
            state[S_REBUILDS] += 1
        status = compute_forces(
            n, x, y, vx, vy, om, d, m, fx, fy, tq,
            nbr, spring, gamma, count,
            use_floor, floor_present, x_left, spacing, floor_radius,
            window_start, window_spring, scratch,
            kn, kt, mu, gamma_coef, clip_tensile, friction, gravity, dt, max_overlap,
            info_i, info_f,
        )
        if status != OK:
            return status
        for i in range(n):
            vx[i] += fx[i] * inv_m[i] * half
            vy[i] += fy[i] * inv_m[i] * half
            om[i] += tq[i] * inv_i[i] * half
        state[S_STEPS] = step + 1
        state[S_GRAIN_STEPS] += n
    return OK
