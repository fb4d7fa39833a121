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
