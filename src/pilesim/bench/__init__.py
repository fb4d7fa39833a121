"""``python -m pilesim.bench``: the standard scene, one JSON line on stdout.

Scene: an L = 75 pile of about 500 grains at rest (``data/bench_pile_L75.parquet``,
made by ``pilesim.deposit(75, seed=1)`` with every stage at ``Params.dt_safety``, the steps of
commit 6d577fb, and kept as it was made so that every commit is timed on the same 588 grains;
``--rebuild-fixture`` deposits it again, another pile of the same protocol with today's rounding),
a hole of width 5 opened at the centre, 100 000 steps at dt = 1e-3, one core.
Compile time is measured separately and excluded; the run is repeated and the
median reported.  A second, instrumented pass splits the time into neighbour
search, forces and integration by timing each kernel in a compiled loop on the
states met along the run.
"""

from .command import main
from .harness import against, workload
from .scene import SCENE_SKIN, cpu_model, standard_scene, state_digest, time_split, timed_run
from .studies import discharge_split, grains_per_step, skin_costs

__all__ = [
    "SCENE_SKIN",
    "against",
    "cpu_model",
    "discharge_split",
    "grains_per_step",
    "main",
    "skin_costs",
    "standard_scene",
    "state_digest",
    "time_split",
    "timed_run",
    "workload",
]
