"""The verification studies' adapters, but those of the time steps and the rain's stop rule (:mod:`.time_step`)."""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from ...config import make_deposition, make_discharge, make_params
from ...io import fixture_path, read_csv_tables, read_pile, read_table, read_tables, write_csv, write_table, write_text

log = logging.getLogger("pilesim")


def verification_table(name: str, table: pd.DataFrame, out: str) -> None:
    log.info("%s: %d rows\n%s", name, len(table), table.to_string())
    write_csv(table, out)


def verification_work_precision(out: str) -> None:
    from ...verification import work_precision

    verification_table("work_precision", work_precision(), out)


def verification_critical_width_scatter_bank(
    length: float,
    piles: int,
    seed: int,
    widths: dict,
    physics: dict,
    deposition: dict,
    protocol: dict,
    out: str,
) -> None:
    """One independent bank of the scatter study, discharged at every width of the configuration's
    ``widths`` ({min, max, step, refine}) and at those its refinement adds: its discharge rows."""
    from ...analysis.refinement import width_grid
    from ...verification.critical_width_scatter import bank_discharges

    d = bank_discharges(
        float(length),
        int(piles),
        int(seed),
        width_grid(widths),
        make_params(physics),
        make_deposition(deposition),
        make_discharge(protocol),
        widths,
    )
    log.info("critical_width_scatter L=%g seed=%d: %d discharges", length, seed, len(d))
    write_table(d, out)


def _bank_critical_width(path: str, replicates: int, statistics: dict) -> dict:
    from ...verification.critical_width_scatter import critical_width_of_bank

    return critical_width_of_bank(
        read_tables([path]), int(replicates), statistics["peak"], statistics["peak_window"], statistics["peak_weights"]
    )


def verification_critical_width_scatter(
    banks: Sequence[str], replicates: int, statistics: dict, out: str, summary_out: str, workers: int = 1
) -> None:
    """Each bank's w_c with its bootstrap error (as the statistics stage reads a bank), and their scatter
    against those errors, as they are and widened by ``statistics.w_c_error_scale``. The w_c are read
    here, from the stored discharges, so a change of the estimator reruns this step alone; the banks
    on ``workers`` processes (each bank's w_c depends on that bank alone: the same for any count)."""
    from ...verification.critical_width_scatter import scatter_summary

    if workers <= 1:
        rows = [_bank_critical_width(path, replicates, statistics) for path in banks]
    else:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(_bank_critical_width, banks, [replicates] * len(banks), [statistics] * len(banks)))
    table = pd.DataFrame(rows).sort_values(["L", "seed"], ignore_index=True)
    verification_table("critical_width_scatter", table, out)
    summary = scatter_summary(table, statistics["w_c_error_scale"])
    verification_table("critical_width_scatter_summary", summary, summary_out)


def verification_critical_width_batches(
    discharges: Sequence[str],
    peaks: str,
    centres: str,
    batches: int,
    replicates: int,
    seed: int,
    statistics: dict,
    out: str,
    summary_out: str,
    extrapolation_out: str,
) -> None:
    """The study's bank in ``batches`` disjoint batches of consecutive piles per L: each batch's w_c, their
    scatter against the whole bank's bootstrap error and their own, and w_c(inf) under each widening
    (:mod:`pilesim.verification.critical_width_batches`; ``centres``: the statistics stage's w_c(L) replicates)."""
    from ...verification.critical_width_batches import batch_study

    tables = batch_study(
        read_tables(discharges), read_table(peaks), read_table(centres), batches, replicates, seed, statistics
    )
    for name, table, out_path in zip(("", "_summary", "_extrapolation"), tables, (out, summary_out, extrapolation_out)):
        verification_table(f"critical_width_batches{name}", table, out_path)


def verification_collapse_batches(
    discharges: Sequence[str],
    sizes: str,
    joint_summary: str,
    batches: int,
    replicates: int,
    seed: int,
    confidence: float,
    out: str,
    summary_out: str,
) -> None:
    """The study's bank in ``batches`` disjoint batches of consecutive piles per L: each batch's
    w_half(L) by the collapse stage's link (``joint_summary``: its collapse_joint.json), and their
    scatter against the errors their intervals and the whole bank's (``sizes``) claim, with no
    widening (:mod:`pilesim.verification.collapse_batches`)."""
    from ...io import read_json
    from ...verification.collapse_batches import batch_study

    link = read_json(joint_summary)["link"]
    whole = read_csv_tables([sizes], "why_not")
    table, summary = batch_study(read_tables(discharges), whole, link, batches, replicates, seed, confidence)
    verification_table("collapse_batches", table, out)
    verification_table("collapse_batches_summary", summary, summary_out)


def verification_statistical_accuracy(settings: dict, seed: int, out: str) -> None:
    """The observables against the numerical knobs and the piles; ``settings``: its own (of_study)."""
    from ...verification import statistical_accuracy

    verification_table("statistical_accuracy", statistical_accuracy(seed=int(seed), **settings), out)


def verification_critical_width_vs_piles(
    discharges: Sequence[str],
    deposit_times: Sequence[str],
    discharge_times: Sequence[str],
    model: str,
    window: float | None,
    seed: int,
    out: str,
) -> None:
    from ...verification import critical_width_vs_piles

    table = critical_width_vs_piles(
        read_tables(discharges),
        read_tables(deposit_times),
        read_tables(discharge_times),
        model=model,
        window=window,
        seed=int(seed),
    )
    verification_table("critical_width_vs_piles", table, out)


def verification_stability(settings: dict, out: str) -> None:
    """Stiff contacts and the measured stability bound; ``settings``: its own (of_study)."""
    from ...verification import stability

    verification_table("stability", stability(**settings), out)


def verification_extreme_cases(out: str) -> None:
    from ...verification import extreme_cases

    verification_table("extreme_cases", extreme_cases(), out)


def verification_leaves_out(settings: dict, out: str) -> None:
    """What each scene leaves out, on the fixture pile; ``settings``: its own (of_study)."""
    from ...verification import leaves_out

    table = leaves_out(read_pile(fixture_path()), **settings)
    verification_table("leaves_out", table, out)


def verification_stop_rule(
    settings: dict,
    widths: Sequence[float],
    seed: int,
    protocol: dict,
    out: str,
    summary_out: str,
    bound_out: str,
) -> None:
    """The stop-rule study at every width; ``settings``: its own (lengths, piles, margins, creep)."""
    from ...verification.stop_rule import bound_by_length, stop_rule_study, summary

    table = stop_rule_study(widths=widths, seed=int(seed), protocol=make_discharge(protocol), **settings)
    write_csv(table, out)
    verification_table("stop_rule_summary", summary(table), summary_out)
    verification_table("stop_rule_bound", bound_by_length(table), bound_out)


def verification_refinement_length(
    length: float,
    piles: int,
    grids: dict,
    seed: int,
    replicates: int,
    confidence: float,
    protocol: dict,
    statistics: dict,
    out: str,
) -> None:
    """What a refined width grid buys at one L (:mod:`pilesim.verification.refinement`)."""
    from ...verification.refinement import refinement_study

    table = refinement_study(
        {float(length): int(piles)},
        grids,
        int(seed),
        int(replicates),
        float(confidence),
        protocol=make_discharge(protocol),
        model=statistics["peak"],
        window=statistics["peak_window"],
    )
    verification_table(f"refinement L={length:g}", table, out)


def verification_refinement(tables: Sequence[str], out_csv: str, out_md: str) -> None:
    from ...verification.refinement import refinement_markdown

    table = read_csv_tables(tables, "flag")
    write_csv(table, out_csv)
    write_text(refinement_markdown(table), out_md)


def verification_pile_count(settings: dict, seed: int, paper_values: str, out_csv: str, out_md: str) -> None:
    """N_L under each named open choice of the deposition protocol, paired with the default piles;
    ``settings``: its own (lengths, piles)."""
    from ...io import read_yaml
    from ...verification.pile_count import pile_count_markdown, pile_count_study

    table = pile_count_study(seed=seed, **settings)
    paper = {float(e["L"]): float(e["value"]) for e in read_yaml(paper_values)["grains_per_pile"]}
    write_csv(table, out_csv)
    write_text(pile_count_markdown(table, paper), out_md)


def verification_sleep_bound(settings: dict, physics: dict, protocol: dict, seed: int, out: str) -> None:
    """The still grains' share of the study's depositions (the bound on sleeping grains' saving)."""
    from ...verification.sleep_bound import sleep_bound

    table = sleep_bound(make_params(physics), make_deposition(protocol), seed=seed, **settings)
    verification_table("sleep_bound", table, out)


def verification_figures(work_precision: str, statistical: str, piles: str, outputs: Sequence[str]) -> None:
    from ...plots import verification as vp

    by_name = {Path(o).stem: [p for p in outputs if Path(p).stem == Path(o).stem] for o in outputs}
    vp.work_precision(pd.read_csv(work_precision), by_name["work_precision"])
    vp.statistical_accuracy(pd.read_csv(statistical), by_name["statistical_accuracy"])
    vp.critical_width_vs_piles(pd.read_csv(piles), by_name["critical_width_vs_piles"])
