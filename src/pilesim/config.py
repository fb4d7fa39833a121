"""From a workflow configuration (plain dicts) to typed values, and the naming
helpers the rules share.

Every default has one source: the dataclass that uses it (``Params``,
``DepositionProtocol``, ``DischargeProtocol``, and below ``StatisticsSettings``,
the figure settings and ``VerificationSettings``).  The JSON schema checks types
and ranges only; ``config/config.yaml`` states the study's own choices;
:func:`resolve` fills in the rest, and the workflow reads only the resolved
configuration (recorded as ``results/config_used.yaml``).  Its dicts have
sorted keys, so that the same values always have the same spelling.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from .analysis import fits, statistics
from .analysis.refinement import check_refinement, width_grid
from .core.compile import MODES
from .deposition import DepositionProtocol
from .discharge import DischargeProtocol
from .params import Params
from .verification.settings import VerificationSettings


@dataclass(frozen=True)
class StatisticsSettings:
    """Bootstrap replicates and confidence of every interval; the peak model and
    fit window of sigma_h(w); how much wider than its pile bootstrap a w_c(L) interval is
    (``w_c_error_scale``, measured by the verification study critical_width_scatter); what the
    peak fits weight sigma_h(w) by (``peak_weights``)."""

    bootstrap: int = statistics.BOOTSTRAP_REPLICATES
    confidence: float = statistics.CONFIDENCE
    peak: str = fits.PEAK_MODEL
    peak_window: float | None = fits.PEAK_WINDOW
    w_c_error_scale: float | dict = dataclasses.field(default_factory=lambda: dict(fits.W_C_ERROR_SCALE))
    peak_weights: str = fits.PEAK_WEIGHTS

    def __post_init__(self) -> None:
        if self.peak not in fits.PEAKS:
            raise ValueError(f"peak must be one of {sorted(fits.PEAKS)}, got {self.peak!r}")
        if self.peak_weights not in ("bootstrap", "delta"):
            raise ValueError(f"peak_weights must be 'bootstrap' or 'delta', got {self.peak_weights!r}")
        scale = self.w_c_error_scale
        values = list(scale.values()) if isinstance(scale, dict) else [scale]
        if not values or not all(isinstance(v, (int, float)) and math.isfinite(v) and v >= 1.0 for v in values):
            raise ValueError(f"w_c_error_scale must be a number >= 1 or one per L, got {scale!r}")
        if isinstance(scale, dict) and not all(_positive_number(k) for k in scale):
            raise ValueError(
                f"w_c_error_scale: every key must be an L (a positive number), got {sorted(map(str, scale))}"
            )


def _positive_number(text) -> bool:
    try:
        return math.isfinite(float(text)) and float(text) > 0
    except (TypeError, ValueError):
        return False


FIG1_OUTCOMES = ("clog", "collapse")
#: the paper's Figs 1 and 2 show L = 75
PAPER_FIGURE_LENGTH = 75.0


def figure_length(wanted: float | None, lengths) -> float:
    """The L a figure shows: ``wanted`` if given, else the paper's L = 75 if it is run, else the largest run."""
    if wanted is not None:
        return float(wanted)
    run = [float(length) for length in lengths]
    return PAPER_FIGURE_LENGTH if PAPER_FIGURE_LENGTH in run else max(run)


@dataclass(frozen=True)
class Fig1Settings:
    """The pile shown before and after discharges at ``widths`` (the paper: L = 75,
    w = 2.2, 4.2, 5.2); ``length`` None: L = 75 if it is run, else the largest L run.

    ``pile`` None: the shown pile is chosen by rule -- the first of bank piles
    0 .. ``candidates`` - 1 whose discharges end as ``outcomes`` says, one per
    width ("clog": stopped by a blocking arch with grains over the centre;
    "collapse": nothing left on x = 0), as in the paper's panels (b) clog,
    (c) clog, (d) collapse; a study with fewer piles tries them all.  Every
    candidate is discharged, so that how often a pile matches is measured too.
    An integer ``pile`` shows that pile."""

    length: float | None = None
    widths: tuple[float, ...] = (2.2, 4.2, 5.2)
    outcomes: tuple[str, ...] = ("clog", "clog", "collapse")
    candidates: int = 8
    pile: int | None = None
    style: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Fig2Settings:
    """F(s) at ``length`` (None: L = 75 if it is run, else the largest) for ``widths`` (None: every width run)."""

    length: float | None = None
    widths: tuple[float, ...] | None = None
    style: dict = field(default_factory=dict)


@dataclass(frozen=True)
class FigureStyle:
    """Figs 3-5: matplotlib rcParams for that figure only."""

    style: dict = field(default_factory=dict)


@dataclass(frozen=True)
class Limits:
    """Sane upper bounds that stop a mistyped value before it runs for days
    (or hangs building the job graph); raise them under ``limits:`` to lift them."""

    max_length: float = 1000.0
    max_widths: int = 400
    max_piles: int = 100_000


@dataclass(frozen=True)
class BeyondSettings:
    """``snakemake beyond``: bootstrap replicates of the finite-or-vanishing fits, and the
    matplotlib rcParams of its figures."""

    bootstrap: int = 100
    style: dict = field(default_factory=dict)


FIGURES = {"fig1": Fig1Settings, "fig2": Fig2Settings, "fig3": FigureStyle, "fig4": FigureStyle, "fig5": FigureStyle}


def format_width(w: float) -> str:
    """One spelling per width: at least one decimal, at most four ('3.0', '2.2', '4.25')."""
    text = f"{round(float(w), 4):.4f}".rstrip("0")
    return text + "0" if text.endswith(".") else text


def format_length(length: float) -> str:
    return format_width(length).removesuffix(".0")


def pile_chunks(piles: int, chunk_size: int) -> list[list[int]]:
    """Pile ids per chunk: chunk k holds [k c, (k + 1) c)."""
    return [list(range(k, min(k + chunk_size, piles))) for k in range(0, piles, chunk_size)]


def _at_length(table: dict, length: float, key: str, hint: str = "") -> int:
    """The entry of an L -> count mapping at L (keys spelt as numbers or as text)."""
    for k, value in table.items():
        if float(k) == float(length):
            return int(value)
    raise ValueError(f"{key}: no entry for L = {length:g}{hint}")


def piles_for(config: dict[str, Any], length: float) -> int:
    return _at_length(config["piles"], length, "piles")


def chunk_size_for(config: dict[str, Any], length: float) -> int:
    """Piles per deposition and per discharge job at L: ``chunk_size``, one number for every L or
    one per L. Per L, a job can carry about the same work at every size: a discharge at L = 25 costs
    a fiftieth of one at L = 125, and a job's start-up (interpreter, imports, kernel cache) costs
    more than eight of them."""
    size = config["chunk_size"]
    if not isinstance(size, dict):
        return int(size)
    return _at_length(size, length, "chunk_size", " (give one number, or one per L)")


def length_chunks(config: dict[str, Any], length: float) -> list[list[int]]:
    """The pile ids of each job at L."""
    return pile_chunks(piles_for(config, length), chunk_size_for(config, length))


def make_params(values: dict[str, Any] | None) -> Params:
    return Params.from_dict(dict(values or {}))


def make_deposition(values: dict[str, Any] | None) -> DepositionProtocol:
    return DepositionProtocol.from_dict(dict(values or {}))


def make_discharge(values: dict[str, Any] | None) -> DischargeProtocol:
    return DischargeProtocol.from_dict(dict(values or {}))


def _settings(cls, values: dict[str, Any] | None):
    values = dict(values or {})
    unknown = set(values) - {f.name for f in dataclasses.fields(cls)}
    if unknown:
        raise ValueError(f"unknown key(s) {sorted(unknown)}")
    for f in dataclasses.fields(cls):  # lists from YAML are tuples in the settings
        if isinstance(values.get(f.name), list):
            values[f.name] = tuple(values[f.name])
    return cls(**values)


def _plain(value):
    """Sorted-key dicts and lists of plain values: one spelling per configuration."""
    if dataclasses.is_dataclass(value):
        value = dataclasses.asdict(value)
    if isinstance(value, dict):
        return {str(k): _plain(value[k]) for k in sorted(value, key=str)}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    return value


def _named(key, fn, *args):
    try:
        return fn(*args)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"config key '{key}': {exc}") from exc


def resolve(config: dict[str, Any]) -> dict[str, Any]:
    """The whole configuration with every default filled in from its one source."""
    out = {k: config[k] for k in ("lengths", "widths", "piles", "chunk_size", "seed")}
    out["widths"] = {**config["widths"], "refine": config["widths"].get("refine")}  # None: the coarse grid only
    out["numerics"] = numerics(config.get("numerics"))
    out["params"] = _named("params", make_params, config.get("params"))
    out["deposition"] = _named("deposition", make_deposition, config.get("deposition"))
    out["discharge"] = _named("discharge", make_discharge, config.get("discharge"))
    out["statistics"] = _named("statistics", _settings, StatisticsSettings, config.get("statistics"))
    out["verification"] = _named("verification", _settings, VerificationSettings, config.get("verification"))
    out["limits"] = _named("limits", _settings, Limits, config.get("limits"))
    out["beyond"] = _named("beyond", _settings, BeyondSettings, config.get("beyond"))
    figures = config.get("figures") or {}
    out["figures"] = {
        name: _named(f"figures.{name}", _settings, cls, figures.get(name)) for name, cls in FIGURES.items()
    }
    return _plain(out)


def numerics(value: str | None) -> str:
    """The kernels' numerics (``pilesim.core.compile``): ``portable`` (default), ``native`` or
    ``fast``; each is described in :mod:`pilesim.core.compile`."""
    if value is None:
        return MODES[0]
    if value not in MODES:
        raise ValueError(f"config key 'numerics': expected one of {', '.join(MODES)}, got {value!r}")
    return value


def _merged(base: dict, changes: dict) -> dict:
    out = dict(base)
    for key, value in changes.items():
        out[key] = _merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def scenario_names(config: dict[str, Any]) -> list[str]:
    """The scenarios of a configuration, sorted; refused unless each name can be a folder and a rule prefix."""
    names = sorted((config.get("scenarios") or {}).keys())
    for name in names:
        if not (isinstance(name, str) and name.replace("_", "").isalnum() and name[0].isalpha()):
            raise ValueError(
                f"config key 'scenarios.{name}': a scenario's name must be letters, digits and '_', "
                "starting with a letter (it names a folder and prefixes rule names)"
            )
    return names


def scenario_config(config: dict[str, Any], name: str) -> dict[str, Any]:
    """The configuration of scenario ``name``: the study's, with the scenario's overrides merged in
    key by key, and no scenarios of its own."""
    # one spelling of every key on both sides ({25: 32} must replace the resolved {'25': 48})
    changes = _plain((config.get("scenarios") or {})[name] or {})
    if "numerics" in changes and changes["numerics"] != config.get("numerics", MODES[0]):
        raise ValueError(
            f"config key 'scenarios.{name}.numerics': the numerics are the whole run's (one compile for every job); "
            "set the top-level 'numerics' instead"
        )
    merged = _merged(_plain({k: v for k, v in config.items() if k != "scenarios"}), changes)
    merged["scenarios"] = {}
    return merged


def numbers_from_text(value):
    """Numbers spelt as text read as numbers, everywhere in a configuration.

    ``snakemake --config lengths=[10]`` hands the workflow ``['10']``: the
    items of a list or mapping given on the command line arrive as strings."""
    if isinstance(value, dict):
        return {k: numbers_from_text(v) for k, v in value.items()}
    if isinstance(value, list):
        return [numbers_from_text(v) for v in value]
    if isinstance(value, str):
        for kind in (int, float):
            try:
                return kind(value)
            except ValueError:
                pass
    return value


def _finite_number(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"config key '{key}': must be a finite number, got {value!r}")
    return float(value)


def _refinement(key: str, coarse_step: float, refine: dict) -> tuple[float, float]:
    """(step, half_width) of a refinement block the coarse grid allows; ValueError naming ``key``."""
    fine, half = (_finite_number(f"{key}.{k}", refine[k]) for k in ("step", "half_width"))
    try:
        check_refinement(coarse_step, fine, half)
    except ValueError as exc:
        # a configfile that sets its own widths still inherits the default study's refinement
        hint = " (widths.refine: null for the coarse grid alone)" if key == "widths.refine" else ""
        raise ValueError(f"config key '{key}': {exc}{hint}") from None
    return fine, half


def check_config(config: dict[str, Any]) -> dict[str, Any]:
    """Everything the schema cannot say, before any job runs; raises ValueError
    naming the key and what is admissible.  Returns the resolved configuration."""
    limits = _named("limits", _settings, Limits, config.get("limits"))
    lift = "raise it under 'limits:' in the configuration if you mean it"
    # lengths: finite, positive, within the limit, one spelling each
    lengths = [_finite_number("lengths", length) for length in config["lengths"]]
    for length in lengths:
        if length <= 0:
            raise ValueError(f"config key 'lengths': L must be > 0, got {length!r}")
        if length > limits.max_length:
            raise ValueError(
                f"config key 'lengths': L = {length:g} is above limits.max_length = {limits.max_length:g} "
                f"(a deposit grows as L^2 grains and L^3 time; the paper's largest is 125); {lift}"
            )
    spelt = [format_length(length) for length in lengths]
    for name in set(spelt):
        same = [length for length, s in zip(lengths, spelt) if s == name]
        if len(same) > 1:
            raise ValueError(
                f"config key 'lengths': {same} would all be run as L{name} (lengths are named to 4 decimals); "
                "give lengths that differ by at least 1e-4"
            )
    # widths: finite, counted before any grid is built
    w = config["widths"]
    lo, hi, step = (_finite_number(f"widths.{k}", w[k]) for k in ("min", "max", "step"))
    if step <= 0 or hi < lo or lo < 0:
        raise ValueError(f"config key 'widths': need 0 <= min <= max and step > 0, got {w!r}")
    count = int(math.floor((hi - lo) / step + 1e-9)) + 1
    if count > limits.max_widths:
        raise ValueError(
            f"config key 'widths': {count} widths from {lo:g} to {hi:g} in steps of {step:g} is above "
            f"limits.max_widths = {limits.max_widths} (the paper's grid has 31); {lift}"
        )
    names = [format_width(x) for x in width_grid(w)]
    if len(set(names)) != len(names):
        raise ValueError("config key 'widths': the step is finer than 1e-4, widths would share a name")
    refine = w.get("refine")
    if refine is not None:
        fine, half = _refinement("widths.refine", step, refine)
        most = count + int(math.floor(2 * half / fine + 1e-9)) + 1
        if most > limits.max_widths:
            raise ValueError(
                f"config key 'widths.refine': up to {most} widths per L with the refinement is above "
                f"limits.max_widths = {limits.max_widths}; {lift}"
            )
        if fine < 1e-4:
            raise ValueError("config key 'widths.refine.step': finer than 1e-4, widths would share a name")
    # piles: whole chunks, within the limit
    for length in lengths:
        n = _named("piles", piles_for, config, length)
        chunk = _named("chunk_size", chunk_size_for, config, length)
        if n % chunk:
            raise ValueError(
                f"config key 'piles': {n} piles for L = {length:g} is not a multiple of chunk_size = "
                f"{chunk} (whole chunks keep existing piles unchanged when piles are added)"
            )
        if n > limits.max_piles:
            raise ValueError(
                f"config key 'piles': {n} piles for L = {length:g} is above limits.max_piles = "
                f"{limits.max_piles} (the paper's largest count is 10 000); {lift}"
            )
    resolved = resolve(config)
    # physics the workflow cannot run: no gravity to rain with, a step beyond the stability bound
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
    verify = resolved["verification"]
    # every study that pairs its lengths with pile counts: one count per length
    for study in ("dt", "refine", "pile_count", "scatter"):
        study_lengths, study_piles = verify[f"{study}_lengths"], verify[f"{study}_piles"]
        if len(study_lengths) != len(study_piles):
            raise ValueError(
                f"config key 'verification.{study}_piles': {len(study_piles)} entries for "
                f"{len(study_lengths)} {study}_lengths; give one pile count per length"
            )
    for name, grid in verify["refine_grids"].items():
        if grid.get("refine"):
            _refinement(f"verification.refine_grids.{name}", float(grid["step"]), grid["refine"])
    # figures: the L they show must be run, the pile must exist
    for name in ("fig1", "fig2"):
        wanted = resolved["figures"][name]["length"]
        if wanted is not None and format_length(_finite_number(f"figures.{name}.length", wanted)) not in spelt:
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
        if _finite_number("figures.fig1.widths", x) < 0:
            raise ValueError(f"config key 'figures.fig1.widths': widths must be >= 0, got {x!r}")
    return resolved
