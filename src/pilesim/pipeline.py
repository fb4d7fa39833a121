"""What the workflow's scripts call: one function per rule, plain values in,
files out (written atomically).  The scripts only unpack ``snakemake``."""

from __future__ import annotations

import logging
import os
import platform
import time
from collections.abc import Sequence
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pandas as pd

from .analysis import fits, statistics
from .config import make_deposition, make_discharge, make_params
from .deposition import deposit
from .discharge import discharge
from .io import (
    fixture_path,
    read_bank,
    read_json,
    read_pile,
    read_table,
    read_tables,
    write_bank,
    write_csv,
    write_json,
    write_table,
    write_text,
)
from .params import Floor

log = logging.getLogger("pilesim")


@contextmanager
def logged(path: str | None):
    """Log to the job's log file; an exception leaves its traceback there before it propagates
    (on a cluster the log is the only place a failure can be read)."""
    setup_logging(path)
    try:
        yield
    except BaseException:
        log.exception("the job failed")
        logging.shutdown()
        raise


def setup_logging(path: str | None) -> None:
    handlers = [logging.FileHandler(path, mode="w")] if path else [logging.StreamHandler()]
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s", handlers=handlers, force=True)
    logging.captureWarnings(True)


def compile_kernels(out: str, machine_out: str | None = None) -> None:
    """Compile (or load) every kernel once, before jobs fan out, so they do not race on the cache;
    the machine the run starts on goes to ``machine_out`` (benchmarks/, apart from the results)."""
    from .core import kernel_hash
    from .core.compile import compile_target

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

    from . import __version__
    from .bench import cpu_model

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


def discharge_chunk(bank: str, w: float, physics: dict, protocol: dict, out: str, timing_out: str) -> None:
    """One discharge per bank pile at width w; their wall times go to ``timing_out``, apart from the results."""
    params, proto = make_params(physics), make_discharge(protocol)
    piles = read_bank(bank)
    rows, timing = [], []
    for done, pile in enumerate(piles, start=1):
        r = discharge(pile, w, params, proto)
        rows.append(r.row())
        timing.append(r.timing_row())
        log.info(
            "L=%g w=%g pile %d: s=%d, h/L=%.4f, %s after %d steps -- piles done %d/%d",
            pile.length,
            w,
            pile.pile_id,
            r.avalanche_size,
            r.centre_height_over_length,
            r.stopped_by,
            r.steps,
            done,
            len(piles),
        )
        if r.stopped_by != "equilibrium":
            log.warning("L=%g w=%g pile %d stopped by the time cap", pile.length, w, pile.pile_id)
    write_table(pd.DataFrame(rows), out)
    write_table(pd.DataFrame(timing), timing_out)


def contact_segments(frame) -> pd.DataFrame:
    """The open contacts of a frame as segments between the centres (floor: to the floor disk),
    with their normal and tangential forces: what a force-chain drawing needs."""
    c = frame.contacts
    i, j, k = c["pair_i"], c["pair_j"], c["floor_i"]
    site_x = Floor(frame.length, frame.hole_width, frame.floor_d).site_x()[np.asarray(c["floor_site"], np.int64)]
    return pd.DataFrame(
        {
            "x0": np.concatenate([frame.x[i], frame.x[k]]),
            "y0": np.concatenate([frame.y[i], frame.y[k]]),
            "x1": np.concatenate([frame.x[j], site_x]),
            "y1": np.concatenate([frame.y[j], np.zeros(k.size)]),
            "fn": np.concatenate([c["pair_fn"], c["floor_fn"]]),
            "ft": np.concatenate([c["pair_ft"], c["floor_ft"]]),
            "floor": np.concatenate([np.zeros(i.size, bool), np.ones(k.size, bool)]),
        }
    )


def snapshot(pile, w: float, physics: dict, protocol: dict) -> tuple[pd.DataFrame, pd.DataFrame, str]:
    """A discharge whose final grains and arch are kept (Fig. 1), its contact forces (force
    chains), and how it ended: "clog" (a blocking arch, grains over the centre), "collapse"
    (nothing left on x = 0) or "stopped" (grains over the centre, no arch found)."""
    from .export import frame_of

    pile_id = pile.pile_id
    final = {}
    r = discharge(
        pile,
        w,
        make_params(physics),
        make_discharge({**protocol, "detect_arch": True}),
        on_check=lambda sim, floor: final.update(sim=sim, floor=floor),  # the same scene, to its end
    )
    contacts = contact_segments(frame_of(final["sim"], final["floor"], with_arch=False))
    outcome = "collapse" if r.centre_height == 0.0 else ("clog" if r.arch is not None else "stopped")
    g = r.grains.copy()
    g["in_arch"] = g["grain"].isin(r.arch if r.arch is not None else [])
    g.attrs = {}
    df = g.assign(w=w, avalanche_size=r.avalanche_size, centre_height=r.centre_height, pile_id=pile_id)
    if df.empty:
        df = pd.DataFrame(
            [
                {
                    "grain": -1,
                    "x": np.nan,
                    "y": np.nan,
                    "d": np.nan,
                    "in_arch": False,
                    "w": w,
                    "avalanche_size": r.avalanche_size,
                    "centre_height": r.centre_height,
                    "pile_id": pile_id,
                }
            ]
        )
    return df, contacts, outcome


def fig1_pile(
    banks: Sequence[str],
    pile_id: int | None,
    candidates: int,
    widths: Sequence[float],
    outcomes: Sequence[str],
    physics: dict,
    protocol: dict,
    out: str,
    grain_outs: Sequence[str],
    contact_outs: Sequence[str],
) -> None:
    """Fig. 1's pile, chosen by rule: the first candidate whose discharges end as ``outcomes``
    (or the given ``pile_id``); writes the choice, how often candidates match, and its snapshots."""
    from scipy.stats import binomtest

    bank = [p for path in banks for p in read_bank(path)]
    ids = [pile_id] if pile_id is not None else list(range(candidates))
    seen, chosen, best = {}, None, (-1, None)
    for k in ids:
        pile = next(p for p in bank if p.pile_id == k)
        shots = [snapshot(pile, float(w), physics, protocol) for w in widths]
        seen[k] = [s[2] for s in shots]
        score = sum(a == b for a, b in zip(seen[k], outcomes))
        if pile_id is None and score == len(widths) and chosen is None:
            chosen = (k, shots)
        if score > best[0]:
            best = (score, (k, shots))
        log.info("Fig. 1 candidate pile %d: %s", k, ", ".join(f"w={w:g} {o}" for w, o in zip(widths, seen[k])))
    matched = chosen is not None or pile_id is not None
    k, shots = chosen or best[1]
    matches = sum(all(a == b for a, b in zip(v, outcomes)) for v in seen.values())
    interval = binomtest(matches, len(seen)).proportion_ci(0.95, method="wilson")
    rule = (
        f"pile {pile_id} as configured"
        if pile_id is not None
        else f"the first of piles 0..{candidates - 1} whose discharges end as {list(outcomes)}"
        + ("" if chosen else "; none did, so the pile matching most widths is shown")
    )
    for (grains, contacts, _), g_out, c_out in zip(shots, grain_outs, contact_outs):
        write_table(grains, g_out)
        write_table(contacts, c_out)
    write_json(
        {
            "L": float(bank[0].length),
            "pile_id": int(k),
            "rule": rule,
            "matched": bool(matched),
            "widths": [float(w) for w in widths],
            "wanted": list(outcomes),
            "outcomes": {str(p): v for p, v in seen.items()},
            "candidates": len(seen),
            "matches": int(matches),
            "match_share": matches / len(seen),
            "match_share_lo": float(interval.low),
            "match_share_hi": float(interval.high),
        },
        out,
    )


def concat_tables(inputs: Sequence[str], out: str) -> None:
    write_table(read_tables(inputs), out)


def refine_widths(coarse: dict[str, Sequence[str]], widths: dict, outs: Sequence[str]) -> None:
    """For every L (``coarse``: its coarse discharge tables, by L, in the order of ``outs``), the
    widths added inside its peak window, from sigma_h(w) on the coarse grid (``widths``: the
    configuration's, with its ``refine``); one JSON record of the choice per L."""
    from .analysis import refinement

    refine = widths.get("refine") or {"step": None, "half_width": None}  # None: the coarse grid only
    for (length, tables), out in zip(coarse.items(), outs, strict=True):
        w, sigma, top, added = refinement.refine_grid(read_tables(tables), float(length), widths)
        log.info("L = %s: coarse sigma_h/L largest at w = %s; %d widths added: %s", length, top, len(added), added)
        write_json(
            {
                "L": float(length),
                "coarse_widths": [float(x) for x in w],
                "coarse_sigma_h_over_L": [float(x) for x in sigma],
                "peak_w": top,
                "step": None if refine["step"] is None else float(refine["step"]),
                "half_width": None if refine["half_width"] is None else float(refine["half_width"]),
                "added": added,
            },
            out,
        )


def cdf(discharges: Sequence[str], out: str) -> None:
    d = read_tables(discharges)
    write_table(statistics.cdf_table(d), out)


def heights(discharges: Sequence[str], replicates: int, confidence: float, seed: int, out: str, out_reps: str) -> None:
    d = read_tables(discharges)
    table, reps = statistics.height_statistics(d, replicates, confidence, seed)
    write_table(table, out)
    write_table(statistics.replicate_table(table, reps), out_reps)


def regimes(
    discharges: Sequence[str], replicates: int, confidence: float, seed: int, out: str, out_boundaries: str
) -> None:
    """The avalanche regime of every (L, w), the collapse probability, and the boundaries w1(L), w2(L)."""
    from .analysis import regimes as rg

    per_width, per_length = rg.regimes(read_tables(discharges), replicates, confidence, seed)
    write_table(per_width, out)
    write_csv(per_length, out_boundaries)


def paper_comparison(
    paper_values: str,
    banks: Sequence[str],
    discharges: Sequence[str],
    height_table: str,
    sigma_table: str,
    peak_table: str,
    critical_json: str,
    boundaries: str,
    replicates: int,
    confidence: float,
    seed: int,
    out_csv: str,
    out_md: str,
) -> None:
    """Every number the paper reports against pilesim's (results/paper_comparison.csv and .md)."""
    from .analysis import comparison
    from .io import read_yaml

    paper = read_yaml(paper_values)
    table = comparison.paper_comparison(
        paper,
        read_tables(banks),
        read_tables(discharges),
        read_table(height_table),
        read_table(sigma_table),
        read_table(peak_table),
        read_json(critical_json),
        pd.read_csv(boundaries),
        replicates,
        confidence,
        seed,
    )
    write_csv(table, out_csv)
    write_text(comparison.comparison_markdown(table, paper, confidence), out_md)


def peaks(
    height_table: str,
    replicates_table: str,
    model: str,
    window: float | None,
    confidence: float,
    out: str,
    out_reps: str,
    workers: int = 1,
    error_scale: float | dict = fits.W_C_ERROR_SCALE,
    weights: str = fits.PEAK_WEIGHTS,
) -> None:
    """w_c(L): the peak of sigma_h(w), with a bootstrap interval from the pile-resampled replicates,
    each fit weighted as ``weights`` says (``statistics.peak_weights``:
    :func:`pilesim.analysis.statistics.fit_weights`), widened about the estimate by ``error_scale``
    (``statistics.w_c_error_scale``, a number or one per L; the replicate table holds the widened centres, so w_c(inf)
    inherits them). ``w_c_bootstrap_se`` keeps the bootstrap's own error.

    The replicates' fits (nearly all of the work) run on ``workers`` processes; the result
    does not depend on how many.
    """
    h = read_table(height_table)
    reps = read_table(replicates_table)
    rows, rep_rows = [], []
    curves = {}
    for length in sorted(h["L"].unique()):
        t = h[h["L"] == length].sort_values("w")
        w = t["w"].to_numpy()
        r = reps[reps["L"] == length].pivot(index="replicate", columns="w", values="sigma_h_over_L")[w].to_numpy()
        curves[length] = (w, t["sigma_h_over_L"].to_numpy(), statistics.fit_weights(t, weights), r)
    tasks = {length: (w, r, err) for length, (w, _, err, r) in curves.items()}
    centres = fits.bootstrap_centres_in_parallel(tasks, model, window, workers)
    for length, (w, sigma, err, r) in curves.items():
        scale = fits.error_scale_at(error_scale, length)
        c = fits.critical_width(w, sigma, err, r, model, window, confidence, centres=centres[length], error_scale=scale)
        f = c.fit
        rows.append(
            {
                "L": float(length),
                "model": model,
                "window": window,
                "w_c": f.centre,
                "w_c_lo": c.lo,
                "w_c_hi": c.hi,
                "w_c_se": c.se,
                "w_c_bootstrap_se": c.bootstrap_se,
                "error_scale": scale,  # as configured for this L; applied where the fit has a centre
                "weights": weights,
                "amplitude": f.amplitude,
                "width": f.width,
                "base": f.base,
                "chi2_per_dof": f.chi2_per_dof,
                "fit_w_lo": f.w_lo,
                "fit_w_hi": f.w_hi,
                "ok": c.ok,
                "flag": c.flag,
                "bootstrap_ok_fraction": c.ok_fraction,
            }
        )
        rep_rows.append(pd.DataFrame({"L": float(length), "replicate": np.arange(c.centres.size), "w_c": c.centres}))
    write_table(pd.DataFrame(rows), out)
    write_table(pd.concat(rep_rows, ignore_index=True), out_reps)


def critical_width(peak_table: str, replicates_table: str, confidence: float, out: str) -> None:
    """results/statistics/critical_width.json: w_c(inf) from every located w_c(L)."""
    estimate = statistics.critical_width_at_infinity(read_table(peak_table), read_table(replicates_table), confidence)
    write_json(estimate, out)


def summary(bank_tables: Sequence[str], peak_table: str, critical_json: str, out_csv: str, out_md: str) -> None:
    banks = read_tables(bank_tables)
    p = read_table(peak_table).set_index("L")
    crit = read_json(critical_json)
    rows = []
    for length, g in banks.groupby("L"):
        pk = p.loc[length] if length in p.index else None
        rows.append(
            {
                "L": length,
                "piles": len(g),
                "N_mean": g["N"].mean(),
                "N_sd": g["N"].std(ddof=1) if len(g) > 1 else 0.0,
                "piles_not_at_equilibrium": int((~g["equilibrium"]).sum()),
                "w_c": None if pk is None else pk["w_c"],
                "w_c_lo": None if pk is None else pk["w_c_lo"],
                "w_c_hi": None if pk is None else pk["w_c_hi"],
                "peak_chi2_per_dof": None if pk is None else pk["chi2_per_dof"],
                "peak_fit_ok": None if pk is None else bool(pk["ok"]),
                "peak_flag": None if pk is None else pk["flag"],
            }
        )
    table = pd.DataFrame(rows)
    if crit.get("ok"):
        extra = {
            "L": "inf",
            "w_c": crit["w_c_inf"],
            "w_c_lo": crit["w_c_inf_lo"],
            "w_c_hi": crit["w_c_inf_hi"],
            "peak_chi2_per_dof": crit["chi2_per_dof"],
        }
        table = pd.concat([table, pd.DataFrame([extra])], ignore_index=True)
    write_csv(table, out_csv)
    lines = ["| L | piles | N (mean ± sd) | w_c (CI) | peak fit χ²/dof |", "|---|---|---|---|---|"]
    for _, r in table.iterrows():
        if r["L"] == "inf":
            lines.append(
                f"| ∞ (fit in 1/L) | | | {r['w_c']:.3f} [{r['w_c_lo']:.3f}, {r['w_c_hi']:.3f}] | "
                f"{r['peak_chi2_per_dof']:.2f} (linear fit) |"
            )
        else:
            wc = (
                f"{r['w_c']:.3f} [{r['w_c_lo']:.3f}, {r['w_c_hi']:.3f}]"
                if r["peak_fit_ok"]
                else "not a w_c: " + (r["peak_flag"] or "no peak fitted")
            )
            lines.append(
                f"| {r['L']:g} | {int(r['piles'])} | {r['N_mean']:.1f} ± {r['N_sd']:.1f} | {wc} | "
                f"{r['peak_chi2_per_dof']:.2f} |"
            )
    if not crit.get("ok"):
        lines.append("")
        lines.append("w_c(∞): not extrapolated (fewer than two lengths with a fitted peak).")
    lines.append("")
    lines.append(f"Intervals: {100 * crit['confidence']:.0f} % bootstrap over piles{widening_note(p)}.")
    write_text("\n".join(lines) + "\n", out_md)


def widening_note(peaks: pd.DataFrame) -> str:
    """How the summary says w_c's intervals were widened (``peaks`` indexed by L, with the
    ``error_scale`` each L got): one factor, or each factor with its L; empty if none widened."""
    scales = sorted({float(s) for s in peaks["error_scale"]}) if "error_scale" in peaks and len(peaks) else [1.0]
    if max(scales) <= 1.0:
        return ""
    if len(scales) == 1:
        how = f"{scales[0]:g}x"
    else:
        at = {s: ", ".join(f"{x:g}" for x in peaks.index[peaks["error_scale"] == s]) for s in scales}
        how = ", ".join(f"{s:g}x at L = {at[s]}" for s in scales)
    return (
        f", those of w_c widened {how} about each estimate (statistics.w_c_error_scale: independent banks "
        "scatter that much more than their pile bootstrap says)"
    )


# ---------------------------------------------------------------------- verification: one function per rule
def _verification_table(name: str, table: pd.DataFrame, out: str) -> None:
    log.info("%s: %d rows\n%s", name, len(table), table.to_string())
    write_csv(table, out)


def verification_work_precision(out: str) -> None:
    from .verification import work_precision

    _verification_table("work_precision", work_precision(), out)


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
    from .analysis.refinement import width_grid
    from .verification.critical_width_scatter import bank_discharges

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
    from .verification.critical_width_scatter import critical_width_of_bank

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
    from .verification.critical_width_scatter import scatter_summary

    if workers <= 1:
        rows = [_bank_critical_width(path, replicates, statistics) for path in banks]
    else:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=workers) as pool:
            rows = list(pool.map(_bank_critical_width, banks, [replicates] * len(banks), [statistics] * len(banks)))
    table = pd.DataFrame(rows).sort_values(["L", "seed"], ignore_index=True)
    _verification_table("critical_width_scatter", table, out)
    summary = scatter_summary(table, statistics["w_c_error_scale"])
    _verification_table("critical_width_scatter_summary", summary, summary_out)


def verification_statistical_accuracy(length: float, piles: int, widths: Sequence[float], seed: int, out: str) -> None:
    from .verification import statistical_accuracy

    _verification_table("statistical_accuracy", statistical_accuracy(float(length), int(piles), widths, int(seed)), out)


def verification_critical_width_vs_piles(
    discharges: Sequence[str],
    deposit_times: Sequence[str],
    discharge_times: Sequence[str],
    model: str,
    window: float | None,
    seed: int,
    out: str,
) -> None:
    from .verification import critical_width_vs_piles

    table = critical_width_vs_piles(
        read_tables(discharges),
        read_tables(deposit_times),
        read_tables(discharge_times),
        model=model,
        window=window,
        seed=int(seed),
    )
    _verification_table("critical_width_vs_piles", table, out)


def verification_stability(kns: Sequence[float], ratios: Sequence[float], out: str) -> None:
    from .verification import stability

    _verification_table("stability", stability(kns, ratios), out)


def verification_extreme_cases(out: str) -> None:
    from .verification import extreme_cases

    _verification_table("extreme_cases", extreme_cases(), out)


def verification_leaves_out(steps: int, free_fall_length: float, seeds: int, out: str) -> None:
    from .verification import leaves_out

    table = leaves_out(
        read_pile(fixture_path()), steps=int(steps), length_free_fall=float(free_fall_length), seeds=int(seeds)
    )
    _verification_table("leaves_out", table, out)


def verification_stop_rule(
    lengths: Sequence[float],
    widths: Sequence[float],
    piles: int,
    margins: Sequence[float],
    creep: Sequence[float],
    seed: int,
    protocol: dict,
    out: str,
    summary_out: str,
    bound_out: str,
) -> None:
    from .verification.stop_rule import bound_by_length, stop_rule_study, summary

    table = stop_rule_study(
        lengths, widths, int(piles), int(seed), tuple(margins), make_discharge(protocol), tuple(creep)
    )
    write_csv(table, out)
    _verification_table("stop_rule_summary", summary(table), summary_out)
    _verification_table("stop_rule_bound", bound_by_length(table), bound_out)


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
    from .verification.dt_observables import dt_observables

    table = dt_observables(
        {float(length): int(piles)}, widths, dt_safeties, int(seed), int(replicates), make_discharge(protocol)
    )
    _verification_table(f"dt_observables L={length:g}", table, out)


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
    from .verification.dt_observables import defaults_dt_observables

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
    _verification_table(f"dt_defaults L={length:g}", table, out)


def _gathered(tables: Sequence[str], text_column: str) -> pd.DataFrame:
    """The per-L tables of a study, one after the other; ``text_column``'s empty strings, which CSV
    reads back as NaN, are empty strings again."""
    table = pd.concat([pd.read_csv(t, keep_default_na=True) for t in tables], ignore_index=True)
    table[text_column] = table[text_column].fillna("").astype(str)
    return table


def verification_dt_defaults(tables: Sequence[str], out: str, verdict_out: str) -> None:
    """The defaults study of every L: the whole table and its verdict (reference, defaults)."""
    from .verification.dt_observables import verdict

    table = _gathered(tables, "unstable")
    write_csv(table, out)
    _verification_table(Path(verdict_out).stem, verdict(table, by="setting"), verdict_out)


def verification_dt_observables(
    tables: Sequence[str], out: str, verdict_out: str, figure_outputs: Sequence[str], cpu: str = "cpu_s_per_discharge"
) -> None:
    """A time-step study of every L: the whole table, the verdict per step, the figure (``cpu``: the
    column of what one unit of work cost)."""
    from .plots import verification as vp
    from .verification.dt_observables import verdict

    table = _gathered(tables, "unstable")
    write_csv(table, out)
    _verification_table(Path(verdict_out).stem, verdict(table, cpu), verdict_out)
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
    from .verification.dt_observables import (
        discharge_dt_observables,
        rain_dt_observables,
        relaxation_dt_observables,
    )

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
    _verification_table(f"dt_{stage} L={length:g}", table, out)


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
    windows: Sequence[int],
    seed: int,
    replicates: int,
    physics: dict,
    deposition: dict,
    protocol: dict,
    out: str,
) -> None:
    """The rain's stop rule at one L: one bank per stationary window, each discharged at every
    width, against the longest window's (:mod:`pilesim.verification.rain_stop`)."""
    from .verification.rain_stop import rain_stop_observables

    table = rain_stop_observables(
        {float(length): int(piles)},
        widths,
        windows,
        int(seed),
        int(replicates),
        make_params(physics),
        make_deposition(deposition),
        make_discharge(protocol),
    )
    _verification_table(f"rain_stop L={length:g}", table, out)


def verification_rain_stop(tables: Sequence[str], out: str, summary_out: str, figures: Sequence[str]) -> None:
    """The rain's stop rule at every L: the whole table, its summary per window and L, the figure."""
    from .plots import verification as vp
    from .verification.rain_stop import rain_stop_summary

    table = _gathered(tables, "unstable")
    write_csv(table, out)
    _verification_table(Path(summary_out).stem, rain_stop_summary(table), summary_out)
    vp.dt_observables(table, figures, "cpu_s_per_pile", by="stationary_window", reference="longest window")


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
    from .verification.refinement import refinement_study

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
    _verification_table(f"refinement L={length:g}", table, out)


def verification_refinement(tables: Sequence[str], out_csv: str, out_md: str) -> None:
    from .verification.refinement import refinement_markdown

    table = _gathered(tables, "flag")
    write_csv(table, out_csv)
    write_text(refinement_markdown(table), out_md)


def verification_pile_count(
    lengths: Sequence[float], piles: Sequence[int], seed: int, paper_values: str, out_csv: str, out_md: str
) -> None:
    """N_L under each named open choice of the deposition protocol, paired with the default piles."""
    from .io import read_yaml
    from .verification.pile_count import pile_count_markdown, pile_count_study

    table = pile_count_study(lengths, piles, seed=seed)
    paper = {float(e["L"]): float(e["value"]) for e in read_yaml(paper_values)["grains_per_pile"]}
    write_csv(table, out_csv)
    write_text(pile_count_markdown(table, paper), out_md)


def verification_figures(work_precision: str, statistical: str, piles: str, outputs: Sequence[str]) -> None:
    from .plots import verification as vp

    by_name = {Path(o).stem: [p for p in outputs if Path(p).stem == Path(o).stem] for o in outputs}
    vp.work_precision(pd.read_csv(work_precision), by_name["work_precision"])
    vp.statistical_accuracy(pd.read_csv(statistical), by_name["statistical_accuracy"])
    vp.critical_width_vs_piles(pd.read_csv(piles), by_name["critical_width_vs_piles"])


def beyond_analysis(
    studies: dict, replicates: int, confidence: float, seed: int, out: dict, figures: dict, style: dict
) -> None:
    """The studies of ``snakemake beyond`` side by side (results/beyond/, figures/beyond/)."""
    from . import beyond

    beyond.write_all(studies, replicates, confidence, seed, out, figures, style)


# ---------------------------------------------------------------------- figures and the record of the run
def _chosen_pile(banks: Sequence[str], choice: str):
    """Fig. 1's pile: the one its choice file names, from whichever bank chunk holds it."""
    wanted = read_json(choice)["pile_id"]
    for path in banks:
        for p in read_bank(path):
            if p.pile_id == wanted:
                return p
    raise ValueError(f"{choice} names pile {wanted}, which none of {list(banks)} holds")


def fig1(
    banks: Sequence[str], choice: str, snapshot_tables: Sequence[str], outputs: Sequence[str], style: dict
) -> None:
    from .plots import figures

    pile = _chosen_pile(banks, choice)
    snapshots = []
    for path in snapshot_tables:
        s = read_table(path)
        grains = s[s["grain"] >= 0]
        arch = grains.loc[grains["in_arch"], "grain"].to_numpy()
        snapshots.append(
            {
                "w": float(s["w"].iloc[0]),
                "grains": grains,
                "arch": arch if arch.size else None,
                "avalanche_size": int(s["avalanche_size"].iloc[0]),
                "centre_height": float(s["centre_height"].iloc[0]),
            }
        )
    figures.fig1(pile, snapshots, outputs, style)


def fig1_forces(
    banks: Sequence[str],
    choice: str,
    contact_tables: Sequence[str],
    widths: Sequence[float],
    outputs: Sequence[str],
    style: dict,
) -> None:
    """Force chains of Fig. 1's piles: the bank pile at rest, then after each discharge."""
    from .export import pile_frame
    from .plots import figures

    pile = _chosen_pile(banks, choice)
    panels = [(f"(a) L = {pile.length:g}, before discharge", contact_segments(pile_frame(pile)), 0.0)]
    for k, (path, w) in enumerate(zip(contact_tables, widths)):
        panels.append((f"({chr(98 + k)}) after the discharge at w = {w:g}", read_table(path), float(w)))
    figures.force_chains(pile.length, panels, outputs, style)


def fig2(
    cdf_table: str,
    regime_table: str,
    length: float,
    widths: Sequence[float] | None,
    outputs: Sequence[str],
    style: dict,
) -> None:
    from .plots import figures

    figures.fig2(read_table(cdf_table), length, widths, outputs, style, read_table(regime_table))


def collapse_probability(regime_table: str, outputs: Sequence[str], style: dict) -> None:
    from .plots import figures

    figures.collapse_probability(read_table(regime_table), outputs, style)


def fig3(height_table: str, outputs: Sequence[str], style: dict) -> None:
    from .plots import figures

    figures.fig3(read_table(height_table), outputs, style)


def fig4(height_table: str, peak_table: str, outputs: Sequence[str], style: dict) -> None:
    from .plots import figures

    figures.fig4(read_table(height_table), read_table(peak_table), outputs, style)


def fig5(peak_table: str, critical_json: str, outputs: Sequence[str], style: dict) -> None:
    from .plots import figures

    figures.fig5(read_table(peak_table), read_json(critical_json), outputs, style)


def config_used(resolved: dict, out: str) -> None:
    """The resolved configuration as run, key-sorted YAML."""
    import yaml

    write_text(yaml.safe_dump(dict(resolved), sort_keys=True), out)


def movie(bank: str, pile_id: int, w: float, physics: dict, protocol: dict, out: str) -> None:
    """The frames of one discharge drawn as a movie (frames are recorded here only)."""
    from .export import discharge_frames
    from .plots.movie import movie as draw

    pile = read_pile(bank, pile_id=pile_id)
    frames, r = discharge_frames(pile, w, make_params(physics), make_discharge(protocol))
    drawn = draw(frames, out)
    log.info(
        "L=%g w=%g pile %d: %d frames recorded, %d drawn; s=%d, arch: %s",
        pile.length,
        w,
        pile_id,
        len(frames),
        drawn,
        r.avalanche_size,
        frames[-1].arch is not None,
    )
