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
def tangential_spring(spring, v_slide, kt, dt, mu, fn, spring_kept):
    """Cundall-Strack spring update with the Coulomb limit.

    Returns (the new stored spring force, the applied force, 1 if the spring was pushed beyond the
    limit (the contact slides) else 0).  The applied force is the stored one capped at +-mu|F_n|; the stored one is
    truncated to it too unless ``spring_kept`` (the paper's Eqs. 2 and 4 as printed).
    ``v_slide`` is the sliding velocity of i's contact point relative to j's, along t = (-n_y, n_x).
    """
    f = spring - kt * v_slide * dt
    limit = mu * abs(fn)
    # the contact slides when the spring is pushed beyond the limit (a kept spring resting beyond it,
    # or coming back towards it, does not slide: the static contact of the printed law)
    if f > limit:
        return (f if spring_kept else limit), limit, int(f > spring)
    if f < -limit:
        return (f if spring_kept else -limit), -limit, int(f < spring)
    return f, f, 0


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
def contact_force(fn, nx, ny, spring, v_slide, kt, dt, mu, friction, spring_kept):
    """(px, py, stored, ft, slid): the force on i of one contact, the normal force ``fn`` along n
    plus, with ``friction``, the applied tangential force ``ft`` along t = (-n_y, n_x) (else 0: no
    torque); ``stored`` is the spring's new value, ``slid`` 1 if Coulomb's limit was reached.
    Shared by the pair and the floor contacts, which differ only in their velocities and in who
    takes the reaction."""
    px = fn * nx
    py = fn * ny
    f = 0.0
    ft = 0.0
    slid = 0
    if friction:
        f, ft, slid = tangential_spring(spring, v_slide, kt, dt, mu, fn, spring_kept)
        px -= ft * ny
        py += ft * nx
    return px, py, f, ft, slid
