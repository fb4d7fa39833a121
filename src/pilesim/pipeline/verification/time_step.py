"""The adapters of the time-step studies (one stage's own step, the defaults, every observable) and the
rain's stop rule: one job per L, then one that gathers the L."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ...config import make_deposition, make_discharge, make_params
from ...io import read_csv_tables, write_csv
from .studies import verification_table


def verification_dt_observables_length(
    length: float,
    piles: int,
    widths: Sequence[float],
    dt_safeties: Sequence[float],
    seed: int,
    replicates: int,
    protocol: dict,
    out: str,
) -> None:
    """The time-step study at one L (one job per L, so they run side by side)."""
    from ...verification.time_step import dt_observables

    table = dt_observables(
        {float(length): int(piles)}, widths, dt_safeties, int(seed), int(replicates), make_discharge(protocol)
    )
    verification_table(f"dt_observables L={length:g}", table, out)


def verification_dt_defaults_length(
    length: float,
    piles: int,
    widths: Sequence[float],
    reference_safety: float,
    seed: int,
    replicates: int,
    physics: dict,
    deposition: dict,
    protocol: dict,
    out: str,
) -> None:
    """The chosen defaults (every stage at its own step) against every stage at the reference step, at one L."""
    from ...verification.time_step import defaults_dt_observables

    table = defaults_dt_observables(
        {float(length): int(piles)},
        widths,
        float(reference_safety),
        int(seed),
        int(replicates),
        make_params(physics),
        make_deposition(deposition),
        make_discharge(protocol),
    )
    verification_table(f"dt_defaults L={length:g}", table, out)


def verification_dt_defaults(tables: Sequence[str], out: str, verdict_out: str) -> None:
    """The defaults study of every L: the whole table and its verdict (reference, defaults)."""
    from ...verification.compare import verdict

    table = read_csv_tables(tables, "unstable")
    write_csv(table, out)
    verification_table(Path(verdict_out).stem, verdict(table, by="setting"), verdict_out)


def verification_dt_observables(
    tables: Sequence[str], out: str, verdict_out: str, figure_outputs: Sequence[str], cpu: str = "cpu_s_per_discharge"
) -> None:
    """A time-step study of every L: the whole table, the verdict per step, the figure (``cpu``: the
    column of what one unit of work cost)."""
    from ...plots import verification as vp
    from ...verification.compare import verdict

    table = read_csv_tables(tables, "unstable")
    write_csv(table, out)
    verification_table(Path(verdict_out).stem, verdict(table, cpu), verdict_out)
    vp.dt_observables(table, figure_outputs, cpu)


def verification_dt_stage_length(
    stage: str,
    length: float,
    piles: int,
    widths: Sequence[float],
    dt_safeties: Sequence[float],
    seed: int,
    replicates: int,
    physics: dict,
    deposition: dict,
    protocol: dict,
    out: str,
) -> None:
    """One stage's own time step at one L: "discharge" (one bank, its discharges at every step) or
    "relaxation" (one rain, relaxed at every step) or "rain" (independent rains, each relaxed at its
    default); the banks of the last two are discharged at every width, at the discharges' default step."""
    from ...verification.time_step import discharge_dt_observables, rain_dt_observables, relaxation_dt_observables

    lengths = {float(length): int(piles)}
    if stage == "discharge":
        table = discharge_dt_observables(
            lengths,
            widths,
            dt_safeties,
            int(seed),
            int(replicates),
            make_discharge(protocol),
            bank_params=make_params(physics),
        )
    else:
        # every bank is discharged at every width too: a bank's N and h can agree while it clogs differently
        study = relaxation_dt_observables if stage == "relaxation" else rain_dt_observables
        table = study(
            lengths,
            dt_safeties,
            int(seed),
            int(replicates),
            make_params(physics),
            make_deposition(deposition),
            widths,
            make_discharge(protocol),
        )
    verification_table(f"dt_{stage} L={length:g}", table, out)


def verification_dt_stage(
    stage: str, tables: Sequence[str], out: str, verdict_out: str, figures: Sequence[str]
) -> None:
    """One stage's time-step study of every L: as :func:`verification_dt_observables`, its cost per
    discharge or per pile."""
    cpu = "cpu_s_per_discharge" if stage == "discharge" else "cpu_s_per_pile"
    verification_dt_observables(tables, out, verdict_out, figures, cpu)


def verification_rain_stop_length(
    length: float,
    piles: int,
    widths: Sequence[float],
    settings: dict,
    seed: int,
    replicates: int,
    physics: dict,
    deposition: dict,
    protocol: dict,
    out: str,
) -> None:
    """The rain's stop rule at one L: one bank per stationary window, each discharged at every
    width, against the longest window's (:mod:`pilesim.verification.rain_stop`); ``settings``: its
    own (``of_study(verification, "rain_stop")``)."""
    from ...verification.rain_stop import rain_stop_observables

    table = rain_stop_observables(
        {float(length): int(piles)},
        widths,
        seed=int(seed),
        replicates=int(replicates),
        params=make_params(physics),
        deposition=make_deposition(deposition),
        protocol=make_discharge(protocol),
        **settings,
    )
    verification_table(f"rain_stop L={length:g}", table, out)


def verification_rain_stop(tables: Sequence[str], out: str, summary_out: str, figures: Sequence[str]) -> None:
    """The rain's stop rule at every L: the whole table, its summary per window and L, the figure."""
    from ...plots import verification as vp
    from ...verification.rain_stop import rain_stop_summary

    table = read_csv_tables(tables, "unstable")
    write_csv(table, out)
    verification_table(Path(summary_out).stem, rain_stop_summary(table), summary_out)
    vp.dt_observables(table, figures, "cpu_s_per_pile", by="stationary_window", reference="longest window")
