"""The time step chosen by what the figures show, one module per stage studied.

For each ``dt_safety`` (the step as a fraction of the stability bound), a bank of piles per L and
its discharges at every width, and every observable a figure uses: N(L); <h>/L and sigma_h/L at
each w; F(s) at each w; w_c(L) with its bootstrap interval. Each is compared with the finest step
(the reference) in units of the combined error (z), F(s) by a two-sample Kolmogorov-Smirnov test.
Piles run at different steps are different piles (the dynamics is chaotic), so the two samples are
independent and the tests apply. A step at which a scene becomes unstable is recorded as such.
"""

from .deposition import rain_dt_observables, relaxation_dt_observables
from .discharge import discharge_dt_observables
from .every_stage import defaults_dt_observables, dt_observables
from .paired import paired_bank_and_discharge_rows

__all__ = [
    "defaults_dt_observables",
    "discharge_dt_observables",
    "dt_observables",
    "paired_bank_and_discharge_rows",
    "rain_dt_observables",
    "relaxation_dt_observables",
]
