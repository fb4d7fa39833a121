"""How deep the rain's impacts press a contact as L grows, under the default protocol.

Every layer falls from y = L, so the first layers strike the floor and each other at sqrt(2 g L):
15.8 at L = 125, 22.4 at 250, 31.6 at 500. With a linear spring of fixed stiffness the deepest
overlap grows with that speed, and a step in which it passes ``Params.max_overlap`` (0.29 of the
larger diameter; the floor's spring window holds less than 0.3) stops the run. The deepest overlap
of a pile is set by the first layers, which fall the whole height onto a bare floor (docs/model.md,
the defaults: "the second and third layers"), so each pile here rains its first ``layers`` layers
only, then settles: the same seeds and streams as the bank's piles, at a small part of their cost.
One row per (L, pile): the deepest overlap, or the error that stopped the rain.

``python -m pilesim.verification.rain_overlap --lengths 125 250 500 --piles 16 --out FILE``.
"""

from __future__ import annotations

import argparse
import time

import pandas as pd

from ..deposition import DepositionProtocol, deposit
from ..errors import StabilityError
from ..io import write_csv
from ..params import Params

#: the default study's protocol (config/config.yaml): the tensile force clipped, d uniform in 1 +- 0.0866
STUDY = {"clip_tensile": True, "diameter_min": 0.9134, "diameter_max": 1.0866}
#: the bank's seed (config/config.yaml): pile k of size L is the bank's pile k
SEED = 2010


def early_rain(length: float, pile: int, layers: int = 8, params: Params | None = None, seed: int = SEED) -> dict:
    """The first ``layers`` layers of pile ``pile`` at L, rained and settled: its deepest overlap
    (of the larger diameter), or the StabilityError that stopped it."""
    params = params or Params(**STUDY)
    protocol = DepositionProtocol(min_layers=1, max_layers=int(layers))
    row = {"L": float(length), "pile": int(pile), "layers": int(layers), "impact_speed": (2.0 * length) ** 0.5}
    row |= {"limit": params.max_overlap, "peak_overlap": float("nan"), "error": ""}
    cpu0 = time.process_time()
    try:
        row["peak_overlap"] = float(
            deposit(float(length), seed, params, protocol, pile_id=int(pile)).meta["peak_overlap"]
        )
    except StabilityError as exc:
        row["error"] = str(exc)
    return row | {"cpu_s": round(time.process_time() - cpu0, 3)}


def study(lengths, piles: int, layers: int = 8, params: Params | None = None, seed: int = SEED) -> pd.DataFrame:
    """:func:`early_rain` for piles 0 ... piles - 1 at every L (compiled first on a small pile)."""
    early_rain(10.0, 0, 2, params, seed)
    return pd.DataFrame([early_rain(length, k, layers, params, seed) for length in lengths for k in range(piles)])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m pilesim.verification.rain_overlap", description=__doc__.split("\n")[0])
    ap.add_argument("--lengths", type=float, nargs="+", required=True)
    ap.add_argument("--piles", type=int, default=16)
    ap.add_argument("--layers", type=int, default=8)
    ap.add_argument("--out", required=True, help="the CSV to write (one row per pile)")
    args = ap.parse_args(argv)
    if args.piles < 1 or args.layers < 1:
        ap.error("--piles and --layers must be >= 1")
    write_csv(study(args.lengths, args.piles, args.layers), args.out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
