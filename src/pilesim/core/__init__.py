"""Compiled kernels: ``@njit`` functions over plain arrays and floats only.

Nothing in this package reads a file, a dict or a configuration object; every
value arrives as an argument.  One concept per module:

* :mod:`contacts`   -- the contact law of one pair (normal + tangential)
* :mod:`floor`      -- the d/10 floor lattice: index arithmetic and its springs
* :mod:`neighbours` -- cell list and Verlet list with tangential-history transfer
* :mod:`forces`     -- all contact forces of one step
* :mod:`integrate`  -- velocity Verlet time loop, removal and compaction
"""
