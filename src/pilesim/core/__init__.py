"""Compiled kernels: ``@njit`` functions over plain arrays and floats only.

Nothing in this package reads a file, a dict or a configuration object; every
value arrives as an argument, grouped in the named bundles of :mod:`state`.
One concept per module:

* :mod:`state`      -- the bundles (grains, Verlet list, boundary, contact law, run state) and status codes
* :mod:`contacts`   -- the contact law of one pair (normal + tangential)
* :mod:`floor`      -- the d/10 floor lattice: index arithmetic and its springs
* :mod:`neighbours` -- cell list and Verlet list with tangential-history transfer
* :mod:`forces`     -- all contact forces of one step
* :mod:`integrate`  -- velocity Verlet time loop, removal and compaction
* :mod:`figures`    -- the figures of merit of a state (largest force, kinetic energy, mass)
* :mod:`compile`    -- the compile options the time-stepping kernels share (portable or fast numerics)

Numba's ``cache=True`` keys a cached function on its own file only, so an edit
to an inlined helper in another module would leave a stale kernel.  The cache
therefore lives in a directory named by a hash of every kernel source (and the
Numba version) and by the numerics mode, whose compile flags Numba's cache index
does not hold: any edit compiles afresh.  ``NUMBA_CACHE_DIR`` overrides it.
"""

import hashlib
import os
from pathlib import Path

import numba
from numba.core import config as _numba_config

from .compile import NUMERICS


def kernel_hash() -> str:
    h = hashlib.sha256(numba.__version__.encode())
    for path in sorted(Path(__file__).parent.glob("*.py")):
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


if not os.environ.get("NUMBA_CACHE_DIR"):
    _base = Path(os.environ.get("PILESIM_CACHE_DIR", Path.home() / ".cache" / "pilesim"))
    _numba_config.CACHE_DIR = str(_base / f"numba-{kernel_hash()}-{NUMERICS}")
