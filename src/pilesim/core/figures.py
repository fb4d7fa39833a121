"""Figures of merit of a state in one compiled pass: the largest net force, the kinetic energy
and the total mass (the weight the floor must carry).  An equilibrium check evaluates them
at every check of every run: in NumPy they cost more than the steps between two checks of a
small pile."""

import math

from numba import njit


@njit(cache=True, boundscheck=False, error_model="numpy")
def state_figures(n, grains):
    """(largest |F| of a grain, kinetic energy of translation and rotation, total mass) of grains 0..n-1."""
    fx, fy, vx, vy, om, d, m = grains.fx, grains.fy, grains.vx, grains.vy, grains.om, grains.d, grains.m
    f2 = 0.0
    translation = 0.0
    rotation = 0.0
    mass = 0.0
    for i in range(n):
        f2 = max(f2, fx[i] * fx[i] + fy[i] * fy[i])
        translation += m[i] * (vx[i] * vx[i] + vy[i] * vy[i])
        rotation += (m[i] * d[i] * d[i] / 8.0) * (om[i] * om[i])
        mass += m[i]
    return math.sqrt(f2), 0.5 * translation + 0.5 * rotation, mass


@njit(cache=True, boundscheck=False, error_model="numpy")
def landed_figures(n, grains):
    """(count, top of the highest) of the grains 0..n-1 not in exact free fall; top -inf if none.

    A grain is in free fall while nothing has pushed it sideways or spun it and it moves down
    (vx = 0, spin = 0, vy < 0): the rain inserts grains in that state.  Called twice per slice
    of the rain, where NumPy's masks and copies cost more than a small pile's steps.
    """
    vx, vy, om, y, d = grains.vx, grains.vy, grains.om, grains.y, grains.d
    count = 0
    top = -math.inf
    for i in range(n):
        if vx[i] == 0.0 and om[i] == 0.0 and vy[i] < 0.0:
            continue
        count += 1
        top = max(top, y[i] + 0.5 * d[i])
    return count, top
