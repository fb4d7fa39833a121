"""The verification target's own settings: the one place their defaults are written."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class VerificationSettings:
    """``length``, ``piles``, ``widths``: the statistical-accuracy study (widths below,
    near and above the transition at L = 25); ``stiff_kn``, ``kt_over_kn``: the
    stiff contacts of the stability study; ``leaves_out_steps``,
    ``free_fall_length``, ``seeds``: the sizes of the leaves-out study;
    ``stop_rule_*``: the lengths, piles per length, neighbourhood margins and creep
    tolerances of the stop-rule study (at every width of the study's grid); ``dt_*``: the
    lengths, piles per length and steps (fractions of the stability bound, the
    finest is the reference) of the time-step study of every observable;
    ``dt_stage_safeties``: the steps of the two studies that give one stage its own
    step (the discharges of one bank; the relaxation after one rain), at the same
    lengths and piles; ``rain_stop_windows``: the stationary windows (layers) of the rain's stop
    rule compared at the same lengths and piles (the longest is the reference);
    ``pile_count_*``: the lengths, piles per length and choices of the pile-count study
    (N under each open choice of the deposition protocol); ``refine_*``: the lengths, piles per
    length and width grids of the study of what a refined grid buys (each grid as the
    configuration's ``widths``); ``scatter_*``: the lengths, piles per bank at each and seeds (one bank per
    seed and length) of the study of w_c's bootstrap error against the scatter of independent banks
    (the default study's pile counts at L = 25 and 50); ``batches``: the disjoint batches of consecutive
    piles the study's own bank splits into at every L, whose w_c measure its own error (batch means);
    ``sleep_bound_*``: the lengths, piles per
    length, speed and force thresholds, samples at rest before a grain may sleep and steps between
    samples of the study of what sleeping grains could save in the deposition."""

    length: float = 25.0
    piles: int = 8
    widths: tuple[float, ...] = (1.5, 2.0, 3.0)
    stiff_kn: tuple[float, ...] = (1.0e3, 1.0e4, 1.0e5, 1.0e6)
    kt_over_kn: tuple[float, ...] = (0.75, 1.0)
    leaves_out_steps: int = 20000
    free_fall_length: float = 25.0
    seeds: int = 24
    stop_rule_lengths: tuple[float, ...] = (25.0, 50.0, 75.0, 100.0, 125.0)
    stop_rule_piles: int = 6
    stop_rule_margins: tuple[float, ...] = (1.0, 2.0, 3.0, 5.0)
    stop_rule_creep: tuple[float, ...] = (1e-3, 3e-4, 1e-4)
    dt_lengths: tuple[float, ...] = (25.0, 50.0, 75.0)
    dt_piles: tuple[int, ...] = (32, 32, 6)
    dt_safeties: tuple[float, ...] = (0.04, 0.08, 0.16, 0.24, 0.32, 0.48)
    dt_stage_safeties: tuple[float, ...] = (0.04, 0.08, 0.12, 0.16, 0.24, 0.32)
    rain_stop_windows: tuple[int, ...] = (10, 7, 5)
    pile_count_lengths: tuple[float, ...] = (25.0, 50.0, 75.0)
    pile_count_piles: tuple[int, ...] = (32, 16, 8)
    pile_count_choices: tuple[str, ...] = (
        "default",
        "release_half_L",
        "release_2L",
        "layer_quarter_floor",
        "layer_whole_floor",
        "rain_half_rate",
        "rain_double_rate",
        "rain_stop_strict",
        "rain_stop_loose",
        "short_wait",
        "removal_shallow",
        "removal_deep",
        "clip_tensile",
        "sizes_narrow",
        "sizes_wide",
        "tangential_printed",
        "damping_lightest",
        "damping_heaviest",
        "dispersion_sd",
    )
    refine_lengths: tuple[float, ...] = (50.0, 75.0)
    refine_piles: tuple[int, ...] = (32, 16)
    scatter_lengths: tuple[float, ...] = (25.0, 50.0, 75.0)
    scatter_piles: tuple[int, ...] = (48, 32, 24)
    scatter_seeds: tuple[int, ...] = tuple(range(11, 27))
    batches: int = 5
    sleep_bound_lengths: tuple[float, ...] = (25.0, 50.0, 75.0, 100.0, 125.0)
    sleep_bound_piles: tuple[int, ...] = (2, 2, 1, 1, 1)
    sleep_bound_speeds: tuple[float, ...] = (1e-2, 1e-3, 1e-4)
    sleep_bound_forces: tuple[float, ...] = (1e-1, 1e-2, 1e-3)
    sleep_bound_rest_samples: int = 2
    sleep_bound_sample_steps: int = 200
    refine_grids: dict = field(
        default_factory=lambda: {
            "uniform_0.5": {"min": 1.0, "max": 7.0, "step": 0.5},
            "uniform_0.2": {"min": 1.0, "max": 7.0, "step": 0.2},
            "refined_1.0_0.2_1.0": {"min": 1.0, "max": 7.0, "step": 1.0, "refine": {"step": 0.2, "half_width": 1.0}},
            "refined_1.0_0.2_1.5": {"min": 1.0, "max": 7.0, "step": 1.0, "refine": {"step": 0.2, "half_width": 1.5}},
            "refined_0.5_0.25_1.0": {"min": 1.0, "max": 7.0, "step": 0.5, "refine": {"step": 0.25, "half_width": 1.0}},
            "refined_0.5_0.25_0.5": {"min": 1.0, "max": 7.0, "step": 0.5, "refine": {"step": 0.25, "half_width": 0.5}},
        }
    )


DEFAULTS = VerificationSettings()


#: the studies whose keys predate the prefix rule: the study's argument -> its verification key
STUDY_SETTINGS: dict[str, dict[str, str]] = {
    "stability": {"kns": "stiff_kn", "ratios": "kt_over_kn"},
    "leaves_out": {"steps": "leaves_out_steps", "length_free_fall": "free_fall_length", "seeds": "seeds"},
    "statistical_accuracy": {"length": "length", "piles": "piles", "widths": "widths"},
}


def of_study(verification: Mapping[str, Any], study: str) -> dict[str, Any]:
    """The settings of one study, by its own argument names: those :data:`STUDY_SETTINGS` lists, else
    the keys named by its prefix (``of_study(v, "rain_stop")`` is ``{"windows": v["rain_stop_windows"]}``).
    A rule passes this as ``params.settings`` and its adapter hands it on to the study by keyword, so a
    new setting reaches the study with no rule, script or adapter edit, and a change to it reruns that
    study alone."""
    if study in STUDY_SETTINGS:
        return {argument: verification[key] for argument, key in STUDY_SETTINGS[study].items()}
    prefix = f"{study}_"
    found = {key.removeprefix(prefix): value for key, value in verification.items() if key.startswith(prefix)}
    if not found:
        raise ValueError(f"no verification setting starts with {prefix!r}")
    return found
