"""Exceptions of the public API."""


class StabilityError(RuntimeError):
    """The integration is (or would be) unstable: a refused time step, a
    non-finite state, or an overlap beyond the configured limit.  The message
    names the scene, the time, the grain and the parameters."""


class PileFileError(ValueError):
    """A pile or bank file that is damaged or was not written by pilesim."""


class DamagedFileError(PileFileError):
    """A table whose bytes no longer match the checksum written with it.  The
    message names the file and says to delete it and rerun."""
