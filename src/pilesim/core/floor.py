"""The fixed floor: one row of touching disks of diameter d/10 on y = 0.

Floor grains sit on a regular lattice x_k = x_left + k*spacing, so the floor
grains a mobile grain can touch are found by index arithmetic, not by a
neighbour search.  Each mobile grain keeps the springs of its floor contacts
in a small window of FLOOR_WINDOW consecutive lattice sites starting at
``window_start[i]`` (-1: no floor springs); the window follows the grain.
"""

import math

from numba import njit

# Lattice sites a grain may touch at once.  A disk of reach R + 0.05 <= 0.575
# overlapping the floor by delta touches the sites within a half-chord
# sqrt(0.575^2 - (0.575 - delta)^2) of its foot: 12 sites hold every overlap
# up to 0.3 d, beyond the largest allowed overlap (Params.max_overlap < 0.3).
FLOOR_WINDOW = 12


@njit(inline="always")
def lattice_range(x, y, radius, floor_radius, x_left, spacing, n_floor):
    """First and last lattice index a disk at (x, y) can touch (kmax < kmin: none)."""
    reach = radius + floor_radius
    if y >= reach or y <= -reach:
        return 0, -1
    half_chord = math.sqrt(reach * reach - y * y)
    kmin = int(math.ceil((x - half_chord - x_left) / spacing))
    kmax = int(math.floor((x + half_chord - x_left) / spacing))
    if kmin < 0:
        kmin = 0
    if kmax > n_floor - 1:
        kmax = n_floor - 1
    return kmin, kmax


@njit(cache=True, error_model="numpy")
def place_floor_springs(grain, site, spring, window_start, window_spring):
    """Load saved floor springs (grain index, lattice site, value) into the windows."""
    for c in range(grain.shape[0]):
        i = grain[c]
        if window_start[i] < 0 or site[c] < window_start[i]:
            window_start[i] = site[c]
    for c in range(grain.shape[0]):
        i = grain[c]
        slot = site[c] - window_start[i]
        if slot >= FLOOR_WINDOW:
            return c
        window_spring[i, slot] = spring[c]
    return -1
