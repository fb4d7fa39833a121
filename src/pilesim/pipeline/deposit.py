"""Stage 1, pile deposition and the bank: compile once, deposit a chunk of piles, the bank's table."""

from __future__ import annotations

import logging
import os
import platform
import time
from collections.abc import Sequence

import pandas as pd

from ..config import make_deposition, make_params
from ..deposition import deposit
from ..discharge import discharge
from ..io import (
    read_bank,
    write_bank,
    write_json,
    write_table,
)

log = logging.getLogger("pilesim")


def compile_kernels(out: str, machine_out: str | None = None) -> None:
    """Compile (or load) every kernel once, before jobs fan out, so they do not race on the cache;
    the machine the run starts on goes to ``machine_out`` (benchmarks/, apart from the results)."""
    from ..core import kernel_hash
    from ..core.compile import compile_target

    t0 = time.perf_counter()
    pile = deposit(3.0, seed=0, protocol=make_deposition({"min_layers": 2, "max_layers": 3}))
    discharge(pile, 1.0)
    log.info("kernels %s compiled or loaded in %.1f s", kernel_hash(), time.perf_counter() - t0)
    target = compile_target()
    log.info("numerics %(numerics)s: compiled for %(cpu_target)s, contraction %(contract)s", target)
    # the mode, not the CPU name: NUMBA_CPU_NAME may name another target of the same bits
    write_json({"kernel_hash": kernel_hash(), "numerics": target["numerics"]}, out)
    if machine_out:
        write_json(machine(), machine_out)


def machine() -> dict:
    """The CPU (its model and LLVM's name for it), the cores, Python and pilesim's version."""
    import llvmlite.binding as ll

    from .. import __version__
    from ..bench import cpu_model

    return {
        "version": __version__,
        "cpu": cpu_model(),
        "llvm_cpu": ll.get_host_cpu_name(),
        "cores": os.cpu_count(),
        "python": platform.python_version(),
    }


def deposit_chunk(
    length: float, seed: int, pile_ids: Sequence[int], physics: dict, protocol: dict, out: str, timing_out: str
) -> None:
    """Bank piles ``pile_ids`` at L; their wall times go to ``timing_out``, apart from the bank."""
    params, proto = make_params(physics), make_deposition(protocol)
    piles, timing = [], []
    for done, k in enumerate(pile_ids, start=1):
        pile = deposit(length, seed, params, proto, pile_id=int(k))
        piles.append(pile)
        m = pile.meta
        timing.append(
            {
                "L": float(length),
                "pile_id": int(k),
                "steps": m["steps"],
                "grain_steps": m["grain_steps"],
                "wall_s": pile.timing["wall_s"],
            }
        )
        log.info(
            "L=%g pile %d: N=%d, %d layers, %d steps, %.1f s -- piles done %d/%d",
            length,
            k,
            pile.n,
            m["layers"],
            m["steps"],
            pile.timing["wall_s"],
            done,
            len(pile_ids),
        )
    write_bank(piles, out)
    write_table(pd.DataFrame(timing), timing_out)


def bank_table(banks: Sequence[str], out: str) -> None:
    """One row per bank pile: N and the work of its deposition (steps; wall times are in the timing tables)."""
    rows = []
    for path in banks:
        for p in read_bank(path):
            m = p.meta
            rows.append(
                {
                    "L": m["L"],
                    "pile_id": m["pile_id"],
                    "N": p.n,
                    "layers": m["layers"],
                    "steps": m["steps"],
                    "simulated_time": m["time"],
                    "equilibrium": m["equilibrium"],
                    "side_losses": m["left_over_sides"],
                }
            )
    write_table(pd.DataFrame(rows), out)
