"""The configuration's checks: everything the schema cannot say, before any job runs.

Each check raises ValueError naming the key and what is admissible; :func:`check_config` runs them
all and returns the resolved configuration (``pilesim.config.resolve``)."""

from __future__ import annotations

import math
from typing import Any

from .analysis.refinement import check_refinement, width_grid
from .config import (
    FIG1_OUTCOMES,
    Limits,
    chunk_size_for,
    figure_length,
    format_length,
    format_width,
    make_params,
    named,
    piles_for,
    resolve,
    settings_of,
)

LIFT = "raise it under 'limits:' in the configuration if you mean it"


def finite_number(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"config key '{key}': must be a finite number, got {value!r}")
    return float(value)


def refinement(key: str, coarse_step: float, refine: dict) -> tuple[float, float]:
    """(step, half_width) of a refinement block the coarse grid allows; ValueError naming ``key``."""
    fine, half = (finite_number(f"{key}.{k}", refine[k]) for k in ("step", "half_width"))
    try:
        check_refinement(coarse_step, fine, half)
    except ValueError as exc:
        # a configfile that sets its own widths still inherits the default study's refinement
        hint = " (widths.refine: null for the coarse grid alone)" if key == "widths.refine" else ""
        raise ValueError(f"config key '{key}': {exc}{hint}") from None
    return fine, half


def check_lengths(config: dict[str, Any], limits: Limits) -> tuple[list[float], list[str]]:
    """Finite, positive, within the limit, one spelling each; returns (lengths, their names)."""
    lengths = [finite_number("lengths", length) for length in config["lengths"]]
    for length in lengths:
        if length <= 0:
            raise ValueError(f"config key 'lengths': L must be > 0, got {length!r}")
        if length > limits.max_length:
            raise ValueError(
                f"config key 'lengths': L = {length:g} is above limits.max_length = {limits.max_length:g} "
                f"(a deposit grows as L^2 grains and L^3 time; the paper's largest is 125); {LIFT}"
            )
    spelt = [format_length(length) for length in lengths]
    for name in set(spelt):
        same = [length for length, s in zip(lengths, spelt) if s == name]
        if len(same) > 1:
            raise ValueError(
                f"config key 'lengths': {same} would all be run as L{name} (lengths are named to 4 decimals); "
                "give lengths that differ by at least 1e-4"
            )
    return lengths, spelt


def check_widths(config: dict[str, Any], limits: Limits) -> None:
    """Finite, counted before any grid is built, one name each; the refinement within the limits."""
    w = config["widths"]
    lo, hi, step = (finite_number(f"widths.{k}", w[k]) for k in ("min", "max", "step"))
    if step <= 0 or hi < lo or lo < 0:
        raise ValueError(f"config key 'widths': need 0 <= min <= max and step > 0, got {w!r}")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if count > limits.max_widths:
        raise ValueError(
            f"config key 'widths': {count} widths from {lo:g} to {hi:g} in steps of {step:g} is above "
            f"limits.max_widths = {limits.max_widths} (the paper's grid has 31); {LIFT}"
        )
    names = [format_width(x) for x in width_grid(w)]
    if len(set(names)) != len(names):
        raise ValueError("config key 'widths': the step is finer than 1e-4, widths would share a name")
    check_widths_per_length(config, lo, step)
    refine = w.get("refine")
    if refine is not None:
        fine, half = refinement("widths.refine", step, refine)
        most = count + int(math.floor(2 * half / fine + 1e-9)) + 1
        if most > limits.max_widths:
            raise ValueError(
                f"config key 'widths.refine': up to {most} widths per L with the refinement is above "
                f"limits.max_widths = {limits.max_widths}; {LIFT}"
            )
        if fine < 1e-4:
            raise ValueError("config key 'widths.refine.step': finer than 1e-4, widths would share a name")


def check_widths_per_length(config: dict[str, Any], lo: float, step: float) -> None:
    """widths.per_length: each entry keyed by a length, its min, max and anchors on the grid's own
    points (min + k step), so that every size's widths share the grid's names and refinement. Like
    ``piles``, an entry for a size not run is not used (a scenario of fewer sizes inherits the study's)."""
    for key, entry in (config["widths"].get("per_length") or {}).items():
        where = f"widths.per_length.{key}"
        try:
            float(key)
        except ValueError:
            raise ValueError(f"config key '{where}': a length L, got {key!r}") from None
        bounds = [finite_number(f"{where}.{k}", entry[k]) for k in ("min", "max")]
        if not 0 <= bounds[0] <= bounds[1]:
            raise ValueError(f"config key '{where}': need 0 <= min <= max, got {entry!r}")
        anchors = [finite_number(f"{where}.anchors", x) for x in entry.get("anchors") or ()]
        for name, x in [*zip(("min", "max"), bounds), *(("anchors", a) for a in anchors)]:
            k = (x - lo) / step
            if abs(k - round(k)) > 1e-6:
                raise ValueError(
                    f"config key '{where}.{name}': {x:g} is not on the grid widths.min + k widths.step "
                    f"({lo:g} + k {step:g})"
                )


def check_piles(config: dict[str, Any], limits: Limits, lengths: list[float]) -> None:
    """Whole chunks at every L, within the limit."""
    for length in lengths:
        n = named("piles", piles_for, config, length)
        chunk = named("chunk_size", chunk_size_for, config, length)
        if n % chunk:
            raise ValueError(
                f"config key 'piles': {n} piles for L = {length:g} is not a multiple of chunk_size = "
                f"{chunk} (whole chunks keep existing piles unchanged when piles are added)"
            )
        if n > limits.max_piles:
            raise ValueError(
                f"config key 'piles': {n} piles for L = {length:g} is above limits.max_piles = "
                f"{limits.max_piles} (the paper's largest count is 10 000); {LIFT}"
            )


def check_physics(resolved: dict[str, Any]) -> None:
    """Physics the workflow cannot run: no gravity to rain with, a step beyond the stability bound."""
    params = make_params(resolved["params"])
    if params.gravity <= 0:
        raise ValueError("config key 'params.gravity': the workflow rains grains onto the floor; it must be > 0")
    bound = params.stability_bound()
    if params.time_step() >= bound:
        raise ValueError(
            f"config key 'params.dt': dt = {params.time_step():.6g} is at or beyond the stability bound "
            f"{bound:.6g} of the stiffest mode for these params; choose dt < {bound:.6g}, or dt: null to "
            f"take dt_safety (0 < dt_safety < 1) times the bound"
        )


def check_verification(resolved: dict[str, Any]) -> None:
    """Every study that pairs its lengths with pile counts has one count per length; the grids refine legally."""
    verify = resolved["verification"]
    # every study that pairs its lengths with pile counts: one count per length
    for study in ("dt", "refine", "pile_count", "scatter"):
        study_lengths, study_piles = verify[f"{study}_lengths"], verify[f"{study}_piles"]
        if len(study_lengths) != len(study_piles):
            raise ValueError(
                f"config key 'verification.{study}_piles': {len(study_piles)} entries for "
                f"{len(study_lengths)} {study}_lengths; give one pile count per length"
            )
    from .verification.pile_count import CHOICES

    for choice in verify["pile_count_choices"]:
        unknown = [name for name in choice.split("+") if name not in CHOICES]
        if unknown:
            raise ValueError(
                f"config key 'verification.pile_count_choices': {unknown} not among the choices {sorted(CHOICES)}"
            )
    for name, grid in verify["refine_grids"].items():
        if grid.get("refine"):
            refinement(f"verification.refine_grids.{name}", float(grid["step"]), grid["refine"])


def check_figures(config: dict[str, Any], resolved: dict[str, Any], lengths: list[float], spelt: list[str]) -> None:
    """The L the figures show must be run, the pile must exist, Fig. 1's outcomes must be known."""
    for name in ("fig1", "fig2"):
        wanted = resolved["figures"][name]["length"]
        if wanted is not None and format_length(finite_number(f"figures.{name}.length", wanted)) not in spelt:
            raise ValueError(
                f"config key 'figures.{name}.length': L = {wanted:g} is not among the lengths run {spelt}; "
                "choose one of them, or null (L = 75 if it is run, else the largest)"
            )
    fig1 = resolved["figures"]["fig1"]
    shown = figure_length(fig1["length"], lengths)
    available = piles_for(config, shown)
    if fig1["pile"] is None:
        if len(fig1["outcomes"]) != len(fig1["widths"]):
            raise ValueError(
                f"config key 'figures.fig1.outcomes': {len(fig1['outcomes'])} outcomes for "
                f"{len(fig1['widths'])} widths; give one outcome ({' or '.join(FIG1_OUTCOMES)}) per width"
            )
        bad = [o for o in fig1["outcomes"] if o not in FIG1_OUTCOMES]
        if bad:
            raise ValueError(f"config key 'figures.fig1.outcomes': {bad} not among {list(FIG1_OUTCOMES)}")
        if fig1["candidates"] < 1:
            raise ValueError(f"config key 'figures.fig1.candidates': need >= 1, got {fig1['candidates']!r}")
    elif fig1["pile"] >= available:
        raise ValueError(
            f"config key 'figures.fig1.pile': pile {fig1['pile']} does not exist at L = {shown:g}, which has "
            f"{available} piles (0 .. {available - 1})"
        )
    for x in fig1["widths"]:
        if finite_number("figures.fig1.widths", x) < 0:
            raise ValueError(f"config key 'figures.fig1.widths': widths must be >= 0, got {x!r}")


def check_config(config: dict[str, Any]) -> dict[str, Any]:
    """Everything the schema cannot say, before any job runs; raises ValueError
    naming the key and what is admissible.  Returns the resolved configuration."""
    limits = named("limits", settings_of, Limits, config.get("limits"))
    lengths, spelt = check_lengths(config, limits)
    check_widths(config, limits)
    check_piles(config, limits, lengths)
    resolved = resolve(config)
    check_physics(resolved)
    check_verification(resolved)
    check_figures(config, resolved, lengths, spelt)
    return resolved
