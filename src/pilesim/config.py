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
from .analysis.refinement import width_grid as width_grid  # the grid a configuration names (for the rules)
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
    peak fits weight sigma_h(w) by (``peak_weights``); the link of the collapse probability's fits
    (``collapse_link``: ``aic``, the rule of docs/model.md, or one link named)."""

    bootstrap: int = statistics.BOOTSTRAP_REPLICATES
    confidence: float = statistics.CONFIDENCE
    peak: str = fits.PEAK_MODEL
    peak_window: float | None = fits.PEAK_WINDOW
    w_c_error_scale: float | dict = dataclasses.field(default_factory=lambda: dict(fits.W_C_ERROR_SCALE))
    peak_weights: str = fits.PEAK_WEIGHTS
    collapse_link: str = "aic"

    def __post_init__(self) -> None:
        from .analysis.binomial import LINKS

        if self.collapse_link not in ("aic", *LINKS):
            raise ValueError(f"collapse_link must be 'aic' or one of {LINKS}, got {self.collapse_link!r}")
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


def widths_at_length(widths: dict[str, Any], length: float) -> dict[str, Any]:
    """The widths discharged at L: the configuration's grid, or, where ``widths.per_length`` names L,
    the same grid's points (same step, same refinement) between that entry's min and max only, with
    its ``anchors`` (widths outside them: a clogged and a collapsed end) in ``anchors``."""
    own = {}
    for key, value in (widths.get("per_length") or {}).items():
        if math.isclose(float(key), float(length), abs_tol=1e-9):
            own = value
    out = {k: v for k, v in widths.items() if k != "per_length"}
    out.update({k: float(own[k]) for k in ("min", "max") if k in own})
    if own.get("anchors"):
        out["anchors"] = sorted(float(x) for x in own["anchors"])
    return out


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


def settings_of(cls, values: dict[str, Any] | None):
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


def named(key, fn, *args):
    try:
        return fn(*args)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"config key '{key}': {exc}") from exc


def resolve(config: dict[str, Any]) -> dict[str, Any]:
    """The whole configuration with every default filled in from its one source."""
    out = {k: config[k] for k in ("lengths", "widths", "piles", "chunk_size", "seed")}
    out["widths"] = {**config["widths"], "refine": config["widths"].get("refine")}  # None: the coarse grid only
    out["numerics"] = numerics(config.get("numerics"))
    out["params"] = named("params", make_params, config.get("params"))
    out["deposition"] = named("deposition", make_deposition, config.get("deposition"))
    out["discharge"] = named("discharge", make_discharge, config.get("discharge"))
    out["statistics"] = named("statistics", settings_of, StatisticsSettings, config.get("statistics"))
    out["verification"] = named("verification", settings_of, VerificationSettings, config.get("verification"))
    out["limits"] = named("limits", settings_of, Limits, config.get("limits"))
    out["beyond"] = named("beyond", settings_of, BeyondSettings, config.get("beyond"))
    figures = config.get("figures") or {}
    out["figures"] = {
        name: named(f"figures.{name}", settings_of, cls, figures.get(name)) for name, cls in FIGURES.items()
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
