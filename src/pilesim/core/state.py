"""The kernels' state, in five named bundles, and the one enum of status codes.

Every kernel takes these bundles instead of long lists of arrays.  They are
NamedTuples of NumPy arrays and scalars, which Numba passes by value into
compiled code; the arrays inside are shared, so a kernel writes through them.
Buffers have a fixed capacity (rows 0..n-1 are live); growing one means
building a new bundle outside compiled code (:mod:`pilesim.simulation`).

* :class:`Grains`     -- per-grain state and properties
* :class:`VerletList` -- the half neighbour list with its pair springs, and the rebuild buffers
* :class:`Boundary`   -- the floor lattice with the grains' floor springs, and the exit below it
* :class:`ContactLaw` -- the contact law's constants (and gravity)
* :class:`RunState`   -- counters and diagnostics shared by the Python layer and the kernels
"""

from enum import IntEnum
from typing import NamedTuple

import numpy as np


class Status(IntEnum):
    """What a kernel returns.  Anything but OK stops the time loop; the Python
    layer grows a buffer and resumes (NEIGHBOUR_OVERFLOW) or raises."""

    OK = 0
    NONFINITE = 3  # a position or spin became NaN or overflowed
    OVERLAP = 4  # an overlap beyond max_overlap of a diameter: the step is too large or the scene broken
    NEIGHBOUR_OVERFLOW = 5  # a Verlet-list row is full


class Counter(IntEnum):
    """Slots of ``RunState.counters``."""

    N = 0  # grains in the system
    REBUILD = 1  # 1: the Verlet list must be rebuilt before the next force evaluation
    HOLE = 2  # grains that left through the hole
    SIDES = 3  # grains that left over the sides
    REBUILDS = 4  # list rebuilds so far
    STEPS = 5  # steps completed by the last call of ``advance``
    BAD = 6  # grain that became non-finite
    GRAIN_STEPS = 7  # grain-steps integrated so far (the work done)


N_COUNTERS = len(Counter)


class IntInfo(IntEnum):
    """Slots of ``RunState.info_i``, written by ``compute_forces``."""

    CONTACTS = 0  # open contacts at the last evaluation
    SLIDING = 1  # contacts truncated at their Coulomb limit
    BAD_I = 2  # grain of a refused overlap
    BAD_J = 3  # its partner (-1: the floor)


class FloatInfo(IntEnum):
    """Slots of ``RunState.info_f``, written by ``compute_forces``."""

    FLOOR_X = 0  # force of the grains on the floor, x
    FLOOR_Y = 1  # and y
    BAD_OVERLAP = 2  # the refused overlap
    PEAK_OVERLAP = 3  # largest overlap so far, as a fraction of the larger diameter (a running maximum)


class Grains(NamedTuple):
    """Per-grain arrays: identity, position, velocity, spin, net force and
    torque (gravity included), diameter, mass and the inverse mass and moment
    of inertia (0 for a grain held fixed)."""

    ids: np.ndarray
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    om: np.ndarray
    fx: np.ndarray
    fy: np.ndarray
    tq: np.ndarray
    d: np.ndarray
    m: np.ndarray
    inv_m: np.ndarray
    inv_i: np.ndarray


class VerletList(NamedTuple):
    """Row i: partners j > i within (d_i + d_j)/2 + skin (``nbr``, ``count``),
    the pair's tangential ``spring`` and dashpot ``gamma``; the positions at the
    last rebuild (``x_ref``, ``y_ref``); the buffers a rebuild fills (``*_new``,
    the cell list) before it replaces the list."""

    nbr: np.ndarray
    spring: np.ndarray
    gamma: np.ndarray
    count: np.ndarray
    x_ref: np.ndarray
    y_ref: np.ndarray
    nbr_new: np.ndarray
    spring_new: np.ndarray
    gamma_new: np.ndarray
    count_new: np.ndarray
    cell_head: np.ndarray
    cell_next: np.ndarray
    skin: float


class Boundary(NamedTuple):
    """The floor lattice (``floor_active`` False: no floor; ``site_x`` every site's x, the hole's
    border disks moved) with each grain's window of floor springs over the present sites (the
    ``hole_skip`` removed sites after site ``hole_left`` skipped), and the exit: a grain whose
    centre falls below ``removal_y`` leaves, through the hole if |x| <= ``half_span``."""

    floor_active: bool
    present: np.ndarray
    site_x: np.ndarray
    x_left: float
    spacing: float
    floor_radius: float
    window_start: np.ndarray
    window_spring: np.ndarray
    scratch: np.ndarray
    hole_left: int
    hole_skip: int
    removal_y: float
    half_span: float


class ContactLaw(NamedTuple):
    """Normal spring-dashpot and Cundall-Strack tangential spring.  ``gamma_coef``
    = damping_ratio * 2 sqrt(kn): a pair's dashpot is gamma_coef * sqrt(m_eff).
    ``friction`` False skips every tangential computation."""

    kn: float
    kt: float
    mu: float
    gamma_coef: float
    clip_tensile: bool
    friction: bool
    gravity: float
    max_overlap: float
    #: 0: each contact's dashpot from its own m_eff; > 0: one gamma_coef * sqrt(damping_mass) for all
    damping_mass: float
    #: False: the stored spring is truncated at the Coulomb limit; True: only the applied force is
    #: capped (the paper's Eq. 2 and 4 as printed), the stored spring keeps its value
    spring_kept: bool


class RunState(NamedTuple):
    """``counters`` (slots :class:`Counter`), the last force evaluation's
    diagnostics ``info_i``/``info_f`` (slots :class:`IntInfo`, :class:`FloatInfo`), and the
    compaction scratch ``new_index`` (one entry per grain slot)."""

    counters: np.ndarray
    info_i: np.ndarray
    info_f: np.ndarray
    new_index: np.ndarray
