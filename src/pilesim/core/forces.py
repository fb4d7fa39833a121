"""All contact forces of one step: grain-grain pairs from the Verlet list and
grain-floor contacts from the lattice.  Gravity is included in the net force."""

import math

from numba import njit

from .compile import KERNEL
from .contacts import contact_force, distance_and_inverse, normal_force, tracked_peak
from .floor import FLOOR_WINDOW, site_offset, touched_range, window_slot
from .state import FloatInfo, IntInfo, Status


@njit(inline="always")
def overlap_failure(info_i, info_f, i, j, overlap):
    """Record grain i's overlap with j (-1: the floor) beyond the limit; the status to return.
    Only on the failing path, so its array arguments cost nothing in the loop."""
    info_i[IntInfo.BAD_I] = i
    info_i[IntInfo.BAD_J] = j
    info_f[FloatInfo.BAD_OVERLAP] = overlap
    return Status.OVERLAP


@njit(**KERNEL)
def compute_forces(n, grains, verlet, boundary, law, dt, run):
    """Net force and torque on grains 0..n-1 at the current positions and (half-step) velocities.

    ``dt`` is only the spring increment's step (0.0: forces without advancing the tangential springs).
    Writes contact counts and the force on the floor into ``run.info_i``/``run.info_f``; returns a
    :class:`Status`."""
    x, y, vx, vy, om = grains.x, grains.y, grains.vx, grains.vy, grains.om
    d, m, fx, fy, tq = grains.d, grains.m, grains.fx, grains.fy, grains.tq
    nbr, spring, gamma, count = verlet.nbr, verlet.spring, verlet.gamma, verlet.count
    use_floor, floor_present = boundary.floor_active, boundary.present
    site_x, x_left, floor_radius = boundary.site_x, boundary.x_left, boundary.floor_radius
    window_start, window_spring, scratch = boundary.window_start, boundary.window_spring, boundary.scratch
    kn, kt, mu, gamma_coef = law.kn, law.kt, law.mu, law.gamma_coef
    clip_tensile, friction, gravity, max_overlap = law.clip_tensile, law.friction, law.gravity, law.max_overlap
    info_i, info_f, damping_mass, spring_kept = run.info_i, run.info_f, law.damping_mass, law.spring_kept
    inv_spacing, hole_left, hole_skip = 1.0 / boundary.spacing, boundary.hole_left, boundary.hole_skip
    contacts, sliding = 0, 0
    floor_fx, floor_fy = 0.0, 0.0
    peak = info_f[FloatInfo.PEAK_OVERLAP]
    for i in range(n):
        fx[i] = 0.0
        fy[i] = -m[i] * gravity
        tq[i] = 0.0

    for i in range(n):
        xi, yi, di = x[i], y[i], d[i]
        ri = 0.5 * di
        vxi, vyi, omi = vx[i], vy[i], om[i]
        fxi, fyi, tqi = 0.0, 0.0, 0.0
        for s in range(count[i]):
            j = nbr[i, s]
            dx = xi - x[j]
            dy = yi - y[j]
            dj = d[j]
            rsum = ri + 0.5 * dj
            r2 = dx * dx + dy * dy
            if r2 >= rsum * rsum:
                spring[i, s] = 0.0  # contact closed: its spring is forgotten
                continue
            r, inv_r = distance_and_inverse(r2)
            overlap = rsum - r
            peak, within = tracked_peak(overlap, max(di, dj), peak, max_overlap)
            if not within:
                return overlap_failure(info_i, info_f, i, j, overlap)
            nx = dx * inv_r
            ny = dy * inv_r
            dvx = vxi - vx[j]
            dvy = vyi - vy[j]
            rj = 0.5 * dj
            fn = normal_force(overlap, dvx * nx + dvy * ny, kn, gamma[i, s], clip_tensile)
            v_slide = -dvx * ny + dvy * nx - (ri * omi + rj * om[j])
            px, py, f, ft, slid = contact_force(fn, nx, ny, spring[i, s], v_slide, kt, dt, mu, friction, spring_kept)
            # without friction f = ft = 0 and slid = 0: these leave every value as it was
            spring[i, s] = f
            sliding += slid
            tqi -= ri * ft
            tq[j] -= rj * ft
            contacts += 1
            fxi += px
            fyi += py
            fx[j] -= px
            fy[j] -= py

        if use_floor:
            had_window = window_start[i] >= 0
            reach = ri + floor_radius
            kmin, kmax = touched_range(xi, yi, reach, site_x, x_left, inv_spacing)
            if kmax >= kmin or had_window:
                old_start = window_start[i]
                if had_window:  # a grain without a window holds no floor springs (all zero)
                    for s in range(FLOOR_WINDOW):
                        scratch[s] = window_spring[i, s]
                        window_spring[i, s] = 0.0
                window_start[i] = -1
                # every site of kmin..kmax is within reach; the window starts at the first present
                # one (a grain in the hole has removed sites within its reach)
                first, gamma_floor, y2 = -1, 0.0, yi * yi
                for k in range(kmin, kmax + 1):
                    if floor_present[k] == 0:
                        continue
                    dx, r2 = site_offset(xi, y2, site_x, k)
                    if first < 0:
                        first = k
                        window_start[i] = k
                        gamma_floor = gamma_coef * math.sqrt(m[i] if damping_mass <= 0.0 else damping_mass)
                    elif window_slot(k, first, hole_left, hole_skip) + 1 > FLOOR_WINDOW:
                        return overlap_failure(info_i, info_f, i, -1, reach - abs(yi))
                    r, inv_r = distance_and_inverse(r2)
                    overlap = reach - r
                    peak, within = tracked_peak(overlap, di, peak, max_overlap)
                    if not within:
                        return overlap_failure(info_i, info_f, i, -1, overlap)
                    nx = dx * inv_r
                    ny = yi * inv_r
                    fn = normal_force(overlap, vxi * nx + vyi * ny, kn, gamma_floor, clip_tensile)
                    slot = window_slot(k, old_start, hole_left, hole_skip)
                    s_old = 0.0
                    if old_start >= 0 and slot >= 0 and slot < FLOOR_WINDOW:
                        s_old = scratch[slot]
                    v_slide = -vxi * ny + vyi * nx - ri * omi
                    px, py, f, ft, slid = contact_force(fn, nx, ny, s_old, v_slide, kt, dt, mu, friction, spring_kept)
                    window_spring[i, window_slot(k, first, hole_left, hole_skip)] = f
                    sliding += slid
                    tqi -= ri * ft
                    contacts += 1
                    fxi += px
                    fyi += py
                    floor_fx -= px
                    floor_fy -= py

        fx[i] += fxi
        fy[i] += fyi
        tq[i] += tqi

    info_i[IntInfo.CONTACTS] = contacts
    info_i[IntInfo.SLIDING] = sliding
    info_f[FloatInfo.FLOOR_X] = floor_fx
    info_f[FloatInfo.FLOOR_Y] = floor_fy
    info_f[FloatInfo.PEAK_OVERLAP] = peak
    return Status.OK
