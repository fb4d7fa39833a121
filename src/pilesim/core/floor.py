"""The fixed floor: one row of touching disks of diameter d/10 on y = 0.

Floor grains sit on a regular lattice x_k = x_left + k*spacing, the hole's two
border disks moved by at most half a spacing (``site_x`` holds every x_k), so the
floor grains a mobile grain can touch are found by index arithmetic, not by a
neighbour search.  Each mobile grain keeps the springs of its floor contacts
in a small window of FLOOR_WINDOW consecutive present sites starting at
``window_start[i]`` (-1: no floor springs); the window follows the grain.
"""

import math

from numba import njit

# Present floor sites a grain's window holds.  A disk of reach R + 0.05 <= 0.575
# overlapping the floor by delta touches the sites within a half-chord
# sqrt(0.575^2 - (0.575 - delta)^2) of its foot: 12 sites hold every overlap
# up to 0.3 d, beyond the largest allowed overlap (Params.max_overlap < 0.3).
# The window counts present sites only (window_slot): a grain bridging the hole
# touches its two border disks in neighbouring slots, however wide the hole.
FLOOR_WINDOW = 12


@njit(inline="always")
def window_slot(k, start, hole_left, hole_skip):
    """Slot of present site k in a window that starts at present site ``start``: the sites between
    them, less the ``hole_skip`` removed sites after ``hole_left`` (the hole's left border site)
    when the window reaches across the hole."""
    if start <= hole_left < k:
        return k - start - hole_skip
    return k - start


@njit(inline="always")
def site_offset(x, y2, site_x, k):
    """(x - x_k, squared distance) from (x, y) to lattice site k, given y2 = y*y.

    The one expression for it: the walk below and the force loop must round it
    alike (with fused multiply-adds, ``dx*dx + y*y`` could be fused either way).
    """
    dx = x - site_x[k]
    return dx, dx * dx + y2


@njit(inline="always")
def _within_reach(x, y2, reach2, site_x, k):
    """Lattice site k is within ``reach`` of (x, y): the one test that decides a floor contact."""
    return site_offset(x, y2, site_x, k)[1] < reach2


@njit(inline="always")
def touched_range(x, y, reach, site_x, x_left, inv_spacing):
    """First and last lattice site within ``reach`` of (x, y) (kmax < kmin: none).

    The distance from a point to the sites of a line grows monotonically on
    each side of the nearest site (also as rounded), so the sites within reach
    are one run: walk out from the nearest site, with the very test the force
    loop would make, instead of bounding the run by a half chord (a square
    root and two divisions per grain and step).  The sites' x are in order and
    within half a spacing of the lattice's, so the nearest site is within one of
    the lattice's nearest, and the sites within reach are still one run.
    """
    y2 = y * y
    reach2 = reach * reach
    if not y2 < reach2:
        return 0, -1
    last = site_x.shape[0] - 1
    k0 = min(max(int(math.floor((x - x_left) * inv_spacing + 0.5)), 0), last)
    if not _within_reach(x, y2, reach2, site_x, k0):
        # the rounded nearest site may be one off at a half-way point
        if k0 < last and _within_reach(x, y2, reach2, site_x, k0 + 1):
            k0 += 1
        elif k0 > 0 and _within_reach(x, y2, reach2, site_x, k0 - 1):
            k0 -= 1
        else:
            return 0, -1
    kmin = k0
    while kmin > 0 and _within_reach(x, y2, reach2, site_x, kmin - 1):
        kmin -= 1
    kmax = k0
    while kmax < last and _within_reach(x, y2, reach2, site_x, kmax + 1):
        kmax += 1
    return kmin, kmax


@njit(cache=True, error_model="numpy")
def place_floor_springs(grain, site, spring, window_start, window_spring, hole_left, hole_skip):
    """Load saved floor springs (grain index, lattice site, value) into the windows."""
    for c in range(grain.shape[0]):
        i = grain[c]
        if window_start[i] < 0 or site[c] < window_start[i]:
            window_start[i] = site[c]
    for c in range(grain.shape[0]):
        i = grain[c]
        slot = window_slot(site[c], window_start[i], hole_left, hole_skip)
        if slot >= FLOOR_WINDOW:
            return c
        window_spring[i, slot] = spring[c]
    return -1
