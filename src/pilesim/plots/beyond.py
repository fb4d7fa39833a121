"""Figures of the studies beyond the paper (figures/beyond/)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from ..analysis import clogging as cl
from .figures import COLUMN_WIDTH, STYLE, save


def _colours(names):
    return dict(zip(names, plt.cm.viridis(np.linspace(0, 0.85, max(len(names), 1)))))


def critical_width(scen: pd.DataFrame, outputs, style=None) -> None:
    """w_c(L) against 1/L per study, with each study's w_c(inf)."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        colours = _colours(list(dict.fromkeys(scen["study"])))
        for study, g in scen.groupby("study", sort=False):
            ok = g[g["w_c_ok"]]
            c = colours[study]
            ax.errorbar(
                1 / ok["L"],
                ok["w_c"],
                yerr=[ok["w_c"] - ok["w_c_lo"], ok["w_c_hi"] - ok["w_c"]],
                fmt="o",
                color=c,
                capsize=2,
                label=g["label"].iloc[0],
            )
            r = g.iloc[0]
            if np.isfinite(r["w_c_inf"]):
                ax.errorbar(
                    [0],
                    [r["w_c_inf"]],
                    yerr=[[r["w_c_inf"] - r["w_c_inf_lo"]], [r["w_c_inf_hi"] - r["w_c_inf"]]],
                    fmt="s",
                    color=c,
                    capsize=2,
                )
        ax.set_xlabel(r"$1/L$")
        ax.set_ylabel(r"$w_c/\bar d$")
        ax.set_xlim(left=-0.003)
        ax.legend(frameon=False, fontsize=6)
        save(fig, outputs)


def mean_height(heights: dict[str, pd.DataFrame], scen: pd.DataFrame, outputs, style=None) -> None:
    """<h>/L against w at each study's largest L."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        colours = _colours(list(heights))
        labels = scen.groupby("study")["label"].first()
        for study, h in heights.items():
            t = h[h["L"] == h["L"].max()].sort_values("w")
            ax.errorbar(
                t["w"],
                t["mean_h_over_L"],
                yerr=[t["mean_h_over_L"] - t["mean_lo"], t["mean_hi"] - t["mean_h_over_L"]],
                fmt="o-",
                ms=3,
                lw=0.7,
                color=colours[study],
                label=f"{labels[study]}, L = {t['L'].iloc[0]:g}",
            )
        ax.set_xlabel(r"outlet width $w/\bar d$")
        ax.set_ylabel(r"$\langle h\rangle / L$")
        ax.legend(frameon=False, fontsize=6)
        save(fig, outputs)


def order(grains: pd.DataFrame, scen: pd.DataFrame, outputs, style=None) -> None:
    """Distribution of |psi_6| per grain in the bank piles of each study's largest L."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        labels = scen.groupby("study")["label"].first()
        colours = _colours(list(dict.fromkeys(grains["study"])))
        for study, g in grains.groupby("study", sort=False):
            ax.hist(
                g["psi6"],
                bins=np.linspace(0, 1, 41),
                density=True,
                histtype="step",
                color=colours[study],
                label=f"{labels[study]}, L = {g['L'].iloc[0]:g}",
            )
        ax.set_xlabel(r"$|\psi_6|$ per grain")
        ax.set_ylabel("density")
        ax.legend(frameon=False, fontsize=6, loc="upper left")
        save(fig, outputs)


def clogging(discharges: dict[str, pd.DataFrame], forms: pd.DataFrame, outputs, style=None) -> None:
    """J(w) and <s>(w) of clogged discharges at each study's largest L, with both fitted forms."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(COLUMN_WIDTH, 4.4), sharex=True, constrained_layout=True)
        colours = _colours(list(discharges))
        for study, d in discharges.items():
            length = d["L"].max()
            g = d[d["L"] == length]
            c = colours[study]
            by_w = g.groupby("w")
            j = by_w.apply(lambda x: float((x["centre_height"] > 0).mean()))
            s = by_w.apply(
                lambda x: (
                    float(x.loc[x["centre_height"] > 0, "avalanche_size"].mean())
                    if (x["centre_height"] > 0).any()
                    else np.nan
                )
            )
            a1.plot(j.index, j.to_numpy(), "o", color=c, ms=3, label=f"{study}, L = {length:g}")
            a2.plot(s.index, s.to_numpy(), "o", color=c, ms=3)
            grid = np.linspace(float(g["w"].min()), float(g["w"].max()), 200)
            f = forms[(forms["study"] == study) & (forms["L"] == length)]
            for model, ls in ((cl.FINITE, "-"), (cl.VANISHING, "--")):
                r = f[(f["quantity"] == "clog_probability") & (f["model"] == model)]
                if len(r):
                    names = cl.PARAMS[("clog_probability", model)]
                    a1.plot(
                        grid, cl.clog_probability_model(model, [r.iloc[0][n] for n in names], grid), ls, color=c, lw=0.7
                    )
                r = f[(f["quantity"] == "mean_size") & (f["model"] == model)]
                if len(r):
                    names = cl.PARAMS[("mean_size", model)]
                    mu = cl.mean_size_model(model, [r.iloc[0][n] for n in names], grid)
                    a2.plot(grid, np.where(np.isfinite(mu), mu, np.nan), ls, color=c, lw=0.7)
        a1.set_ylabel(r"clogging probability $J$")
        a2.set_ylabel(r"$\langle s\rangle$ of clogged discharges")
        a2.set_yscale("log")
        a2.set_xlabel(r"outlet width $w/\bar d$")
        a1.legend(frameon=False, fontsize=6, title="solid: finite w_c; dashed: none", title_fontsize=6)
        save(fig, outputs)


def arches(table: pd.DataFrame, outputs, style=None) -> None:
    """Mean span of the blocking arch against w, per study and L."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        keys = list(dict.fromkeys(zip(table["study"], table["L"])))
        colours = dict(zip(keys, plt.cm.viridis(np.linspace(0, 0.85, max(len(keys), 1)))))
        for (study, length), g in table.groupby(["study", "L"], sort=False):
            g = g.dropna(subset=["arch_span_mean"])
            ax.errorbar(
                g["w"],
                g["arch_span_mean"],
                yerr=g["arch_span_sd"].fillna(0),
                fmt="o-",
                ms=3,
                lw=0.6,
                capsize=1.5,
                color=colours[(study, length)],
                label=f"{study}, L = {length:g}",
            )
        ax.set_xlabel(r"outlet width $w/\bar d$")
        ax.set_ylabel(r"blocking arch span $/\bar d$")
        ax.legend(frameon=False, fontsize=5, ncol=2)
        save(fig, outputs)
