"""Stage 3, statistics: F(s), <h>/L and sigma_h/L with their bootstrap, the regimes, the peak fits, w_c."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from ..analysis import fits, scaling, statistics
from ..io import (
    read_csv_tables,
    read_json,
    read_table,
    read_tables,
    write_csv,
    write_json,
    write_table,
    write_text,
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
    from ..analysis import regimes as rg

    per_width, per_length = rg.regimes(read_tables(discharges), replicates, confidence, seed)
    write_table(per_width, out)
    write_csv(per_length, out_boundaries)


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


def summary(
    bank_tables: Sequence[str],
    peak_table: str,
    critical_json: str,
    out_csv: str,
    out_md: str,
    collapse_sizes: str | None = None,
    collapse_joint: str | None = None,
    collapse_quantities: str | None = None,
) -> None:
    """results/summary.csv and .md: N per L; w_c(L) as the paper defines it (the sigma_h peak) and
    w_half(L) from every discharge; w_c(inf) from the peaks' linear fit in 1/L and from the joint fit
    of the collapse probability (docs/model.md, "The collapse probability")."""
    banks = read_tables(bank_tables)
    p = read_table(peak_table).set_index("L")
    crit = read_json(critical_json)
    sizes = read_csv_tables([collapse_sizes], "why_not").set_index("L") if collapse_sizes else None
    joint = read_json(collapse_joint) if collapse_joint else {}
    quantities = pd.read_csv(collapse_quantities) if collapse_quantities else pd.DataFrame()
    rows = []
    for length, g in banks.groupby("L"):
        pk = p.loc[length] if length in p.index else None
        row = {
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
        if sizes is not None and length in sizes.index:
            sz = sizes.loc[length]
            row.update({k: sz.get(k, np.nan) for k in ("w_half", "w_half_lo", "w_half_hi")})
            row["w_half_why_not"] = sz["why_not"]
        rows.append(row)
    table = pd.DataFrame(rows)
    inverse = _quantity(quantities, "inverse_L", "w_inf")
    if crit.get("ok") or inverse is not None:
        extra = {"L": "inf"}
        if crit.get("ok"):
            extra.update(
                {
                    "w_c": crit["w_c_inf"],
                    "w_c_lo": crit["w_c_inf_lo"],
                    "w_c_hi": crit["w_c_inf_hi"],
                    "peak_chi2_per_dof": crit["chi2_per_dof"],
                }
            )
        if inverse is not None:
            extra.update({"w_half": inverse["estimate"], "w_half_lo": inverse["lo"], "w_half_hi": inverse["hi"]})
        table = pd.concat([table, pd.DataFrame([extra])], ignore_index=True)
    write_csv(table, out_csv)
    write_text(_summary_markdown(table, crit, p, sizes is not None, joint, quantities), out_md)


def _quantity(quantities: pd.DataFrame, form: str, name: str):
    if quantities.empty:
        return None
    hit = quantities[(quantities["form"] == form) & (quantities["quantity"] == name)]
    return None if hit.empty else hit.iloc[0]


def _interval(value, lo, hi) -> str:
    return f"{value:.3f} [{lo:.3f}, {hi:.3f}]"


def _summary_markdown(table, crit, peaks, with_half: bool, joint: dict, quantities: pd.DataFrame) -> str:
    head = "| L | piles | N (mean ± sd) | w_c: σ_h peak (CI) | peak fit χ²/dof |"
    rule = "|---|---|---|---|---|"
    if with_half:
        head, rule = head + " w_½: P_c = ½ (CI) |", rule + "---|"
    lines = [head, rule]
    for _, r in table.iterrows():
        if r["L"] == "inf":
            if pd.notna(r.get("w_c")):
                cells = f"| ∞ (peaks, linear in 1/L) | | | {_interval(r['w_c'], r['w_c_lo'], r['w_c_hi'])} | "
                cells += f"{r['peak_chi2_per_dof']:.2f} (linear fit) |"
                lines.append(cells + (" |" if with_half else ""))
            continue
        wc = (
            _interval(r["w_c"], r["w_c_lo"], r["w_c_hi"])
            if r["peak_fit_ok"]
            else "not a w_c: " + (r["peak_flag"] or "no peak fitted")
        )
        cells = f"| {r['L']:g} | {int(r['piles'])} | {r['N_mean']:.1f} ± {r['N_sd']:.1f} | {wc} | "
        cells += f"{r['peak_chi2_per_dof']:.2f} |"
        if with_half:
            located = pd.notna(r.get("w_half"))
            half = _interval(r["w_half"], r["w_half_lo"], r["w_half_hi"]) if located else "none: " + r["w_half_why_not"]
            cells += f" {half} |"
        lines.append(cells)
    if not crit.get("ok"):
        lines += ["", "w_c(∞) of the peaks: not extrapolated (fewer than two lengths with a fitted peak)."]
    lines += ["", f"Intervals: {100 * crit['confidence']:.0f} % bootstrap over piles{widening_note(peaks)}."]
    if joint:
        lines += ["", *_joint_lines(joint, quantities)]
    return "\n".join(lines) + "\n"


def _joint_lines(joint: dict, quantities: pd.DataFrame) -> list[str]:
    """The joint fit of every discharge in a few lines: w_inf under the two finite forms, theta, the
    forms' AIC and what they say about a finite limit."""
    if "forms" not in joint:
        return [f"Joint fit of the collapse probability: none ({joint.get('why_not', 'not run')})."]
    used = ", ".join(f"{x:g}" for x in joint["lengths"])
    out = [
        f"Joint fit of every discharge ({joint['link']} link; L = {used}; studentised pile-bootstrap intervals):",
        "",
    ]
    out += ["| form of w_c(L) | w_∞ (CI) | θ (CI) | ΔAIC |", "|---|---|---|---|"]
    best = min(v["aic"] for v in joint["forms"].values())
    for form, v in joint["forms"].items():
        w_inf, theta = _quantity(quantities, form, "w_inf"), _quantity(quantities, form, "theta")
        limit = (
            _interval(w_inf["estimate"], w_inf["lo"], w_inf["hi"]) if w_inf is not None else "none (no finite limit)"
        )
        th = _interval(theta["estimate"], theta["lo"], theta["hi"]) if theta is not None else ""
        out.append(f"| {FORM_NAMES[form]} | {limit} | {th} | {v['aic'] - best:.1f} |")
    gap = joint["aic_finite_minus_unbounded"]
    verdict = scaling.finite_limit(gap)
    out += [
        "",
        f"w_c(L → ∞) by the AIC rule of docs/model.md: {verdict} (best finite minus best unbounded: {gap:.1f}).",
    ]
    return out


FORM_NAMES = {
    "inverse_L": "w_∞ − a/L (the paper's)",
    "power_L": "w_∞ − A L^(−1/ν)",
    "log_L": "a + c ln L",
    "power_growth": "a L^κ",
}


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
