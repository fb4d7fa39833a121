"""Neighbour search: a cell list, and from it a half Verlet list with a skin.

Row i of the list holds the partners j > i within (d_i + d_j)/2 + skin, with
the pair's tangential spring and damping coefficient.  Rebuilding carries each
surviving pair's spring over from the old row, so friction history survives
every rebuild.  Buffers have a fixed capacity; a row that would overflow is
reported (the caller grows the buffers outside compiled code and retries).
"""

import math

from numba import njit

from .compile import KERNEL


@njit(**KERNEL)
def build_verlet_list(n, grains, verlet, gamma_coef, damping_mass=0.0):
    """Rebuild the list for grains 0..n-1; returns -1, or the grain whose row overflowed.

    ``gamma_coef`` = damping_ratio * 2 sqrt(kn): the pair's dashpot is
    gamma_coef * sqrt(m_eff) (``damping_mass`` > 0: gamma_coef * sqrt(damping_mass) for every pair),
    precomputed here once per pair and rebuild.
    On overflow the old list is left untouched.
    """
    x, y, d, m = grains.x, grains.y, grains.d, grains.m
    skin = verlet.skin
    cell_head, cell_next = verlet.cell_head, verlet.cell_next
    nbr, spring, count = verlet.nbr, verlet.spring, verlet.count
    gamma = verlet.gamma
    nbr_new, spring_new, gamma_new, count_new = verlet.nbr_new, verlet.spring_new, verlet.gamma_new, verlet.count_new
    x_ref, y_ref = verlet.x_ref, verlet.y_ref
    if n == 0:
        return -1
    capacity = nbr.shape[1]
    xmin = x[0]
    xmax = x[0]
    ymin = y[0]
    ymax = y[0]
    dmax = d[0]
    for i in range(1, n):
        xmin = min(xmin, x[i])
        xmax = max(xmax, x[i])
        ymin = min(ymin, y[i])
        ymax = max(ymax, y[i])
        dmax = max(dmax, d[i])
    # Cells no smaller than the largest cutoff; if the box needs more cells
    # than the buffer holds, larger cells stay correct (only less selective).
    size = dmax + skin
    ncx = int((xmax - xmin) / size) + 1
    ncy = int((ymax - ymin) / size) + 1
    while ncx * ncy > cell_head.shape[0]:
        size *= 1.5
        ncx = int((xmax - xmin) / size) + 1
        ncy = int((ymax - ymin) / size) + 1
    for c in range(ncx * ncy):
        cell_head[c] = -1
    for i in range(n):
        cx = int((x[i] - xmin) / size)
        cy = int((y[i] - ymin) / size)
        c = cx + ncx * cy
        cell_next[i] = cell_head[c]
        cell_head[c] = i

    for i in range(n):
        xi = x[i]
        yi = y[i]
        ri = 0.5 * d[i]
        mi = m[i]
        cx = int((xi - xmin) / size)
        cy = int((yi - ymin) / size)
        c_new = 0
        for gy in range(max(cy - 1, 0), min(cy + 2, ncy)):
            for gx in range(max(cx - 1, 0), min(cx + 2, ncx)):
                j = cell_head[gx + ncx * gy]
                while j >= 0:
                    if j > i:
                        dx = xi - x[j]
                        dy = yi - y[j]
                        cut = ri + 0.5 * d[j] + skin
                        if dx * dx + dy * dy < cut * cut:
                            if c_new == capacity:
                                return i
                            # carry the tangential spring of a surviving pair
                            s_old = 0.0
                            for s in range(count[i]):
                                if nbr[i, s] == j:
                                    s_old = spring[i, s]
                                    break
                            nbr_new[i, c_new] = j
                            spring_new[i, c_new] = s_old
                            m_damp = mi * m[j] / (mi + m[j]) if damping_mass <= 0.0 else damping_mass
                            gamma_new[i, c_new] = gamma_coef * math.sqrt(m_damp)
                            c_new += 1
                    j = cell_next[j]
        count_new[i] = c_new

    for i in range(n):
        c = count_new[i]
        for s in range(c):
            nbr[i, s] = nbr_new[i, s]
            spring[i, s] = spring_new[i, s]
            gamma[i, s] = gamma_new[i, s]
        count[i] = c
        x_ref[i] = x[i]
        y_ref[i] = y[i]
    return -1


@njit(cache=True, error_model="numpy")
def place_pair_springs(nbr, count, first, second, value, spring):
    """Load saved pair springs (i < j, value) into the list; returns -1 or the missing contact."""
    for c in range(first.shape[0]):
        i = first[c]
        j = second[c]
        found = False
        for s in range(count[i]):
            if nbr[i, s] == j:
                spring[i, s] = value[c]
                found = True
                break
        if not found:
            return c
    return -1
