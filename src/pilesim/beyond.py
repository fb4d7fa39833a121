"""Beyond the paper: the studies of ``snakemake beyond`` side by side.

A *study* is the base configuration or one of its named scenarios; each is given here as a dict
of its files (``banks``, ``discharges``: one per L; ``peaks``, ``critical``, ``heights``,
``config``: the resolved configuration it ran).  The functions read them, measure, and write one
table (and figure) per question: the critical width per study, crystalline order of the bank
piles, finite against vanishing critical width, and the blocking arches.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from .analysis import clogging, order, statistics
from .config import make_deposition, make_discharge, make_params
from .io import read_bank, read_json, read_table, read_tables, read_yaml, write_csv, write_text


def _label(name: str, cfg: dict) -> str:
    p = cfg["params"]
    spread = 0.5 * (p["diameter_max"] - p["diameter_min"]) / (0.5 * (p["diameter_max"] + p["diameter_min"]))
    return f"{name} (d ± {100 * spread:.0f} %)"


STAGES = ("rain", "relaxation", "discharge")


def stage_steps(cfg: dict) -> dict[str, float]:
    """Each stage's time step (rain, relaxation, discharge) in a resolved configuration: every stage
    runs at its own fraction of the stability bound (None: the base ``params.dt_safety``); an
    explicit ``params.dt`` sets them all."""
    params = make_params(cfg["params"])
    deposition, discharge = make_deposition(cfg.get("deposition")), make_discharge(cfg.get("discharge"))
    safeties = (deposition.rain_dt_safety, deposition.relax_dt_safety, discharge.dt_safety)
    return {stage: params.at_dt_safety(safety).time_step() for stage, safety in zip(STAGES, safeties)}


def shared_lengths(peaks: dict[str, pd.DataFrame]) -> list[float]:
    """The sizes at which every study located w_c(L) (``peaks``: study -> its peak table)."""
    located = [set(p.loc[p["ok"], "L"].astype(float)) for p in peaks.values()]
    return sorted(set.intersection(*located)) if located else []


def scenario_table(studies: dict[str, dict], confidence: float = statistics.CONFIDENCE) -> pd.DataFrame:
    """Per study and L: the size distribution, each stage's time step against the bound of the
    lightest grain, N, w_c(L); and w_c(inf), from all its sizes and from the sizes every study
    shares (``w_c_inf_shared``: the scenarios may run fewer sizes than the base, and an
    extrapolation from other sizes is not the same measurement)."""
    peak_tables = {name: read_table(files["peaks"]) for name, files in studies.items()}
    shared = shared_lengths(peak_tables)
    rows = []
    for name, files in studies.items():
        at_shared = statistics.critical_width_at_infinity(
            peak_tables[name], read_table(files["replicates"]), confidence, lengths=shared
        )
        cfg = read_yaml(files["config"])
        params = make_params(cfg["params"])
        steps = stage_steps(cfg)
        bound = params.stability_bound()
        peaks = peak_tables[name].set_index("L")
        crit = read_json(files["critical"])
        banks = read_tables(files["banks"])
        for length, g in banks.groupby("L"):
            pk = peaks.loc[length] if length in peaks.index else None
            rows.append(
                {
                    "study": name,
                    "label": _label(name, cfg),
                    "diameter_min": params.diameter_min,
                    "diameter_max": params.diameter_max,
                    "stability_bound": bound,
                    **{f"dt_{stage}": steps[stage] for stage in STAGES},
                    **{f"dt_{stage}_over_bound": steps[stage] / bound for stage in STAGES},
                    "L": float(length),
                    "piles": len(g),
                    "N_mean": float(g["N"].mean()),
                    "N_sd": float(g["N"].std(ddof=1)) if len(g) > 1 else 0.0,
                    "w_c": np.nan if pk is None else pk["w_c"],
                    "w_c_lo": np.nan if pk is None else pk["w_c_lo"],
                    "w_c_hi": np.nan if pk is None else pk["w_c_hi"],
                    "w_c_ok": False if pk is None else bool(pk["ok"]),
                    "w_c_inf": crit.get("w_c_inf", np.nan),
                    "w_c_inf_lo": crit.get("w_c_inf_lo", np.nan),
                    "w_c_inf_hi": crit.get("w_c_inf_hi", np.nan),
                    "shared_lengths": " ".join(f"{length:g}" for length in shared),
                    **{f"w_c_inf_shared{end}": at_shared.get(f"w_c_inf{end}", np.nan) for end in ("", "_lo", "_hi")},
                }
            )
    return pd.DataFrame(rows)


def order_table(studies: dict[str, dict]) -> tuple[pd.DataFrame, pd.DataFrame]:
    """|psi_6| of every bank pile (its mean over grains) and the per-grain values at each study's largest L."""
    piles, grains = [], []
    for name, files in studies.items():
        cfg = read_yaml(files["config"])
        largest = max(float(L) for L in cfg["lengths"])
        for path in files["bank_chunks"]:
            for pile in read_bank(path):
                g = pile.grains
                p6 = order.psi6(g["x"].to_numpy(), g["y"].to_numpy(), g["d"].to_numpy())
                piles.append(
                    {
                        "study": name,
                        "label": _label(name, cfg),
                        "L": pile.length,
                        "pile_id": pile.pile_id,
                        "grains": pile.n,
                        "psi6_mean": float(np.nanmean(p6)),
                        "ordered_share": float(np.nanmean(p6[np.isfinite(p6)] > 0.9)),
                    }
                )
                if pile.length == largest:
                    grains.append(pd.DataFrame({"study": name, "L": pile.length, "psi6": p6[np.isfinite(p6)]}))
    return pd.DataFrame(piles), pd.concat(grains, ignore_index=True)


def clogging_table(discharges: dict[str, pd.DataFrame], replicates: int, confidence: float, seed: int) -> pd.DataFrame:
    """Finite against vanishing critical width, per study (``discharges``: study -> its discharge rows)."""
    parts = []
    for name, d in discharges.items():
        t = clogging.compare_forms(d, replicates, confidence, seed)
        t.insert(0, "study", name)
        parts.append(t)
    return pd.concat(parts, ignore_index=True)


def arch_table(discharges: dict[str, pd.DataFrame]) -> pd.DataFrame:
    """Per study, L and w: clogged discharges, the share with a blocking arch, its grains and span."""
    rows = []
    for name, d in discharges.items():
        for (length, w), g in d.groupby(["L", "w"]):
            clogged = g[g["centre_height"] > 0]
            arched = clogged[clogged["arch_size"] > 0]
            span = arched["arch_span"].to_numpy(float) if "arch_span" in arched else np.zeros(0)
            rows.append(
                {
                    "study": name,
                    "L": float(length),
                    "w": float(w),
                    "discharges": len(g),
                    "clogged": len(clogged),
                    "with_arch": len(arched),
                    "arch_grains_mean": float(arched["arch_size"].mean()) if len(arched) else np.nan,
                    "arch_span_mean": float(np.mean(span)) if span.size else np.nan,
                    "arch_span_sd": float(np.std(span, ddof=1)) if span.size > 1 else np.nan,
                    "arch_span_over_w": float(np.mean(span) / w) if span.size else np.nan,
                }
            )
    return pd.DataFrame(rows)


def _critical_width_lines(scen: pd.DataFrame, piles: pd.DataFrame) -> list[str]:
    """w_c(inf), its value from the shared sizes, the bank piles' order and the steps, per study."""
    lines = [
        "## w_c(∞) and crystalline order of each study",
        "",
        "| study | w_c(∞) [95 %] | w_c(∞) from the shared sizes [95 %] | mean \\|ψ₆\\| of the bank piles "
        "| Δt / bound: rain, relaxation, discharge |",
    ]
    lines += ["|---|---|---|---|---|"]
    for study, g in scen.groupby("study", sort=False):
        p = piles[piles["study"] == study]["psi6_mean"]
        r = g.iloc[0]
        lines.append(
            f"| {r['label']} | {r['w_c_inf']:.2f} [{r['w_c_inf_lo']:.2f}, {r['w_c_inf_hi']:.2f}] | "
            f"{r['w_c_inf_shared']:.2f} [{r['w_c_inf_shared_lo']:.2f}, {r['w_c_inf_shared_hi']:.2f}] | "
            f"{p.mean():.3f} ± {p.std(ddof=1) / np.sqrt(max(len(p), 1)):.3f} ({len(p)} piles) | "
            + ", ".join(f"{r[f'dt_{stage}_over_bound']:.2f}" for stage in STAGES)
            + " |"
        )
    sizes = scen["shared_lengths"].iloc[0] if len(scen) else ""
    lines += [
        "",
        f"The shared sizes are the L at which every study located w_c(L): {sizes.replace(' ', ', ') or 'none'}.",
    ]
    return lines


def _form_lines(forms: pd.DataFrame) -> list[str]:
    """Finite or vanishing critical width, per (study, L, quantity), with the intervals that miss
    their own estimate flagged and counted."""
    lines = []
    lines += [
        "| study | L | quantity | verdict | Akaike weight of the finite form | finite w_c [95 %] |",
        "|---|---|---|---|---|---|",
    ]
    outside, unlocated, not_preferred = 0, 0, 0
    for (study, length, quantity), g in forms.groupby(["study", "L", "quantity"], sort=False):
        f = g[g["model"] == clogging.FINITE].iloc[0]
        # a percentile interval that misses its own estimate: the replicates' fits do not scatter
        # about the sample's (a fit the resampling pushes one way); flagged, not hidden
        mark = "" if f["w_c_lo"] <= f["w_c"] <= f["w_c_hi"] or np.isnan(f["w_c_lo"]) else " †"
        outside += bool(mark)
        unlocated += bool(mark) and not bool(f["finite_w_c_located"])
        not_preferred += bool(mark) and bool(f["finite_w_c_located"]) and f["preferred"] != clogging.FINITE
        lines.append(
            f"| {study} | {length:g} | {quantity} | {f['verdict']} | {f['finite_weight']:.3f} | "
            f"{f['w_c']:.2f} [{f['w_c_lo']:.2f}, {f['w_c_hi']:.2f}]{mark} |"
        )
    if outside:
        lines += [
            "",
            f"† {outside} bootstrap interval(s) miss their own estimate: the replicates' fits of the finite "
            "form do not scatter about the sample's. "
            + " ".join(
                part
                for count, part in (
                    (
                        unlocated,
                        f"{unlocated} of them locate no w_c (it runs off beyond the widths, where the "
                        "likelihood is flat).",
                    ),
                    (not_preferred, f"{not_preferred} of them belong to a finite form the data do not prefer."),
                    (
                        outside - unlocated - not_preferred,
                        f"{outside - unlocated - not_preferred} of them are "
                        "preferred and located: read their interval, not their value.",
                    ),
                )
                if count
            ),
        ]
    return lines


def _arch_lines(arches: pd.DataFrame) -> list[str]:
    """The share of clogged discharges stopped on a blocking arch, and the arches' span."""
    lines = []
    a = arches[arches["clogged"] > 0]
    if len(a):
        share = a["with_arch"].sum() / a["clogged"].sum()
        lines.append(
            f"{100 * share:.1f} % of {int(a['clogged'].sum())} clogged discharges stopped on a blocking arch "
            "found by the detector."
        )
        span = a.dropna(subset=["arch_span_over_w"])
        if len(span):
            lines.append(
                f"Its span exceeds the hole: span / w from {span['arch_span_over_w'].min():.2f} to "
                f"{span['arch_span_over_w'].max():.2f} over the (L, w) with arches."
            )
    return lines


def findings(scen: pd.DataFrame, piles: pd.DataFrame, forms: pd.DataFrame, arches: pd.DataFrame) -> str:
    """The answers, in words, from the tables (results/beyond/findings.md)."""
    lines = ["# Beyond the paper: findings of this model at this sample size", ""]
    lines += _critical_width_lines(scen, piles)
    lines += ["", "## Finite or vanishing critical width", ""] + _form_lines(forms)
    lines += ["", "## Blocking arches", ""] + _arch_lines(arches)
    return "\n".join(lines) + "\n"


def write_all(
    studies: dict[str, dict],
    replicates: int,
    confidence: float,
    seed: int,
    out: dict[str, str],
    figures: dict[str, Sequence[str]],
    style: dict,
) -> None:
    from .plots import beyond as plots

    discharges = {name: read_tables(files["discharges"]) for name, files in studies.items()}  # read once
    scen = scenario_table(studies, confidence)
    piles, grains = order_table(studies)
    forms = clogging_table(discharges, replicates, confidence, seed)
    arches = arch_table(discharges)
    write_csv(scen, out["scenarios"])
    write_csv(piles, out["order"])
    write_csv(forms, out["clogging"])
    write_csv(arches, out["arches"])
    write_text(findings(scen, piles, forms, arches), out["findings"])
    heights = {name: read_table(files["heights"]) for name, files in studies.items()}
    plots.critical_width(scen, figures["critical_width"], style)
    plots.mean_height(heights, scen, figures["mean_height"], style)
    plots.order(grains, scen, figures["order"], style)
    plots.clogging(discharges, forms, figures["clogging"], style)
    plots.arches(arches, figures["arches"], style)
