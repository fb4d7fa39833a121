"""The contact law of one pair of disks (docs/model.md, "Contact forces").

Scalar in, scalar out: these helpers are inlined into the force loops, so they
take no arrays (no reference counting in the hot loop).
"""

import math

from numba import njit


@njit(inline="always")
def distance_and_inverse(r2):
    """(r, 1/r) from the squared distance r2 > 0, with 1/r as r * (1/r2).

    The square root and the division then run side by side instead of one after the other,
    which shortens a contact's chain (docs/performance.md); 1/r is rounded twice.
    """
    r = math.sqrt(r2)
    return r, r * (1.0 / r2)


@njit(inline="always")
def normal_force(overlap, v_normal, kn, gamma, clip_tensile):
    """Linear spring-dashpot F_n = kn*overlap - gamma*v_n, applied to i along +n.

    ``v_normal`` = (v_i - v_j).n is positive when the disks separate.  Without
    clipping the force may become attractive at the end of a contact.
    """
    fn = kn * overlap - gamma * v_normal
    if clip_tensile and fn < 0.0:
        fn = 0.0
    return fn


@njit(inline="always")
def tangential_spring(spring, v_slide, kt, dt, mu, fn):
    """Cundall-Strack spring update with Coulomb truncation.

    Returns the new stored spring force and 1 if it was truncated (the contact
    slides), else 0.  ``v_slide`` is the sliding velocity of i's contact point
    relative to j's, along t = (-n_y, n_x).
    """
    f = spring - kt * v_slide * dt
    limit = mu * abs(fn)
    if f > limit:
        return limit, 1
    if f < -limit:
        return -limit, 1
    return f, 0


@njit(inline="always")
def tracked_peak(overlap, scale, peak, max_overlap):
    """(peak, within): the largest overlap seen so far, in units of ``scale`` (the larger
    diameter), and False if this contact's exceeds ``max_overlap`` (the caller reports it).

    Rare: only a new maximum is tested against the limit (``peak`` never exceeds it), and divides;
    coincident centres (r = 0) overlap by more than half a diameter, so they fail here."""
    if overlap > peak * scale:
        if overlap > max_overlap * scale:
            return peak, False
        return overlap / scale, True
    return peak, True


@njit(inline="always")
def contact_force(fn, nx, ny, spring, v_slide, kt, dt, mu, friction):
    """(px, py, f, slid): the force on i of one contact, the normal force ``fn`` along n plus,
    with ``friction``, the tangential spring's new value ``f`` along t = (-n_y, n_x) (else f = 0:
    no torque); ``slid`` is 1 if Coulomb's limit truncated it.  Shared by the pair and the floor
    contacts, which differ only in their velocities and in who takes the reaction."""
    px = fn * nx
    py = fn * ny
    f = 0.0
    slid = 0
    if friction:
        f, slid = tangential_spring(spring, v_slide, kt, dt, mu, fn)
        px -= f * ny
        py += f * nx
    return px, py, f, slid
