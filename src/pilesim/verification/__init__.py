"""Verification: how much to trust each number and what it costs.

Each study returns a tidy table; the workflow's ``verification`` target writes
them to ``results/verification/*.csv`` and draws the figures.

* :mod:`.scenes`         -- scenes with analytic answers (shared with the tests)
* :mod:`.work_precision` -- error against the analytic answer vs wall time, per knob
* :mod:`.statistical`    -- the paper's observables under each knob; w_c's error vs piles
* :mod:`.stability`      -- stiff contacts, the measured stability bound vs the derived one
* :mod:`.extreme_cases`  -- each extreme case with its expectation, observed, pass
* :mod:`.leaves_out`     -- every piece of work a scene skips, its saving, and that it changes nothing
* :mod:`.study_comparison` -- two finished studies, observable by observable: moved, or new samples only
"""

from .extreme_cases import extreme_cases
from .leaves_out import leaves_out
from .stability import measured_bound, stability
from .statistical import critical_width_vs_piles, statistical_accuracy
from .work_precision import work_precision

__all__ = [
    "critical_width_vs_piles",
    "extreme_cases",
    "leaves_out",
    "measured_bound",
    "stability",
    "statistical_accuracy",
    "work_precision",
]
