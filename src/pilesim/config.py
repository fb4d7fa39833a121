"""From a workflow configuration (plain dicts) to typed parameters, and the
naming helpers the rules share.  Validation here complements the JSON schema:
it runs the same checks as the typed objects, so a bad value stops the run
before any job with a message naming the key."""

from __future__ import annotations

import math
from typing import Any

from .deposition import DepositionProtocol
from .discharge import DischargeProtocol
from .params import Params


def format_width(w: float) -> str:
    """One spelling per width: at least one decimal, at most four ('3.0', '2.2', '4.25')."""
    text = f"{round(float(w), 4):.4f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def format_length(length: float) -> str:
    return format_width(length).removesuffix(".0")


def width_grid(widths: dict[str, float]) -> list[float]:
    """min, min + step, ..., max (max included when on the grid)."""
    lo, hi, step = float(widths["min"]), float(widths["max"]), float(widths.get("step", 1.0))
    if step <= 0 or hi < lo:
        raise ValueError("widths: need step > 0 and max >= min")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    return [round(lo + i * step, 6) for i in range(count)]


def pile_chunks(piles: int, chunk_size: int) -> list[list[int]]:
    """Pile ids per chunk: chunk k holds [k c, (k + 1) c)."""
    return [list(range(k, min(k + chunk_size, piles))) for k in range(0, piles, chunk_size)]


def piles_for(config: dict[str, Any], length: float) -> int:
    table = config["piles"]
    for key, value in table.items():
        if float(key) == float(length):
            return int(value)
    raise ValueError(f"piles: no entry for L = {length:g}")


def make_params(values: dict[str, Any] | None) -> Params:
    return Params.from_dict(dict(values or {}))


def make_deposition(values: dict[str, Any] | None) -> DepositionProtocol:
    return DepositionProtocol.from_dict(dict(values or {}))


def make_discharge(values: dict[str, Any] | None) -> DischargeProtocol:
    return DischargeProtocol.from_dict(dict(values or {}))


def check_config(config: dict[str, Any]) -> None:
    """Everything the schema cannot say; raises ValueError naming the key."""
    def named(key, fn, *args):
        try:
            return fn(*args)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"config key '{key}': {exc}") from exc

    named("params", make_params, config.get("params"))
    named("deposition", make_deposition, config.get("deposition"))
    named("discharge", make_discharge, config.get("discharge"))
    named("widths", width_grid, config["widths"])
    chunk = int(config["chunk_size"])
    for length in config["lengths"]:
        if not (math.isfinite(float(length)) and float(length) > 0):
            raise ValueError(f"config key 'lengths': L must be > 0, got {length!r}")
        n = named("piles", piles_for, config, length)
        if n % chunk:
            raise ValueError(f"config key 'piles': {n} piles for L = {length:g} is not a multiple of chunk_size = "
                             f"{chunk} (whole chunks keep existing piles unchanged when piles are added)")
    names = [format_width(w) for w in width_grid(config["widths"])]
    if len(set(names)) != len(names):
        raise ValueError("config key 'widths': the step is finer than 1e-4, widths would share a name")
