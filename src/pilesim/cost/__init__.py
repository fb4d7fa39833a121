"""``python -m pilesim.cost``: predicted core-hours, wall time on P cores and data
volume of any configuration, calibrated on a finished run.

Calibration: the per-pile deposition and per-discharge wall times (the timing
tables in ``benchmarks/timing/``, kept apart from the scientific tables), the
grains per pile (``results/L*/bank.parquet``) and the job benchmark files
(``benchmarks/``: whole-job wall time, peak memory) of a run.  Costs are
fitted as power laws in L (for discharges: at the width asked, interpolated
between the widths each calibrated L was discharged at), the per-job overhead
(interpreter start, kernel cache load, I/O) is the median of job wall time minus
the work inside it.
"""

from .calibration import Calibration, discharge_wall_model
from .prediction import predict, suggested_chunk_sizes, with_chunk_sizes

__all__ = ["Calibration", "discharge_wall_model", "predict", "suggested_chunk_sizes", "with_chunk_sizes"]
