"""pilesim: the discharge of a 2-D granular pile through a hole in its floor
(Magalhaes, Moreira & Atman, Phys. Rev. E), as a fast, tested DEM engine."""

from .deposition import DepositionProtocol, deposit
from .discharge import DischargeProtocol, DischargeResult, discharge
from .equilibrium import EquilibriumCriteria
from .errors import PileFileError, StabilityError
from .io import read_pile, write_pile
from .params import Floor, Params
from .pile import Pile
from .simulation import Simulation

__all__ = [
    "DepositionProtocol",
    "DischargeProtocol",
    "DischargeResult",
    "EquilibriumCriteria",
    "Floor",
    "Params",
    "Pile",
    "PileFileError",
    "Simulation",
    "StabilityError",
    "deposit",
    "discharge",
    "read_pile",
    "write_pile",
]
__version__ = "0.7.0"
