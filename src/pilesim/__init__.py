"""pilesim: the discharge of a 2-D granular pile through a hole in its floor
(Magalhaes, Moreira & Atman, Phys. Rev. E), as a fast, tested DEM engine."""

from .errors import PileFileError, StabilityError
from .params import Floor, Params
from .simulation import Simulation

__all__ = ["Floor", "Params", "PileFileError", "Simulation", "StabilityError"]
__version__ = "0.1.0"
