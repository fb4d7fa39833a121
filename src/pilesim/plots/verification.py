"""Verification figures, drawn from the tables of :mod:`pilesim.verification`."""

from __future__ import annotations

import matplotlib
import matplotlib.ticker

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from .figures import COLUMN_WIDTH, STYLE, save  # noqa: E402


def work_precision(table: pd.DataFrame, outputs) -> None:
    """Error against the analytic answer vs the wall time it cost, log-log, one curve per knob and observable."""
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(1, 3, figsize=(3 * COLUMN_WIDTH, 2.6), constrained_layout=True)
        dt = table[table["knob"] == "dt"]
        for obs, g in dt.groupby("observable"):
            g = g.dropna(subset=["error", "wall_s"]).sort_values("wall_s")
            axes[0].loglog(g["wall_s"], g["error"], "o-", label=obs.replace("_", " "))
            for _, r in g.iterrows():
                axes[0].annotate(
                    f"$t_c$/{1 / r['dt_over_tc']:.0f}",
                    (r["wall_s"], r["error"]),
                    fontsize=5,
                    textcoords="offset points",
                    xytext=(2, 2),
                )
        axes[0].set_xlabel("wall time (s)")
        axes[0].set_ylabel("relative error vs analytic")
        axes[0].set_title(r"knob: $\Delta t$ ($t_c/5 \ldots t_c/100$)", fontsize=8)
        axes[0].legend(frameon=False)
        sk = table[table["knob"] == "skin"].sort_values("value")
        axes[1].plot(sk["value"], sk["wall_s"] / sk["wall_s"].min(), "o-", color="k")
        axes[1].set_xlabel(r"Verlet skin ($\bar d$)")
        axes[1].set_ylabel("wall time / best")
        spread = sk["error"].max() / sk["error"].min() - 1 if len(sk) else 0.0
        axes[1].set_title(f"knob: skin (cost only: the energy error moves by {spread:.0e})", fontsize=8)
        eq = table[table["knob"] == "equilibrium_thresholds"]
        for obs, g in eq.groupby("observable"):
            g = g.sort_values("wall_s")
            axes[2].loglog(g["wall_s"], g["error"].clip(lower=1e-17), "o-", label=obs.replace("_", " "))
            for _, r in g.iterrows():
                axes[2].annotate(
                    f"x{r['value']:g}",
                    (r["wall_s"], max(r["error"], 1e-17)),
                    fontsize=5,
                    textcoords="offset points",
                    xytext=(2, 2),
                )
        axes[2].set_xlabel("wall time to equilibrium (s)")
        axes[2].set_ylabel("residual / weight")
        axes[2].set_title("knob: equilibrium thresholds (x default)", fontsize=8)
        axes[2].legend(frameon=False)
        save(fig, outputs)


def statistical_accuracy(table: pd.DataFrame, outputs) -> None:
    """N and <h>/L with 95 % CIs for each setting, against CPU; the finest dt is the reference band."""
    with plt.rc_context(STYLE):
        observables = [("N", np.nan)] + [("h_over_L", w) for w in sorted(table["w"].dropna().unique())]
        fig, axes = plt.subplots(1, len(observables), figsize=(2.4 * COLUMN_WIDTH, 2.4), constrained_layout=True)
        ref_knob = table[table["knob"] == "dt_safety"]
        ref_value = ref_knob["value"].min()
        for ax, (obs, w) in zip(np.atleast_1d(axes), observables):
            sel = table[(table["observable"] == obs) & ((table["w"] == w) if np.isfinite(w) else table["w"].isna())]
            ref = sel[(sel["knob"] == "dt_safety") & (sel["value"] == ref_value)]
            if len(ref):
                ax.axhspan(
                    ref["lo"].iloc[0], ref["hi"].iloc[0], color="0.85", label=f"reference dt_safety={ref_value:g}"
                )
            for knob, marker in (("dt_safety", "o"), ("discharge_thresholds", "s")):
                k = sel[sel["knob"] == knob]
                ax.errorbar(
                    k["cpu_s"],
                    k["mean"],
                    yerr=[k["mean"] - k["lo"], k["hi"] - k["mean"]],
                    fmt=marker,
                    capsize=2,
                    label=knob.replace("_", " "),
                )
                for _, r in k.iterrows():
                    ax.annotate(
                        f"{r['value']:g}",
                        (r["cpu_s"], r["mean"]),
                        fontsize=5,
                        textcoords="offset points",
                        xytext=(3, 3),
                    )
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_xlabel("CPU (s)")
            ax.set_title("N" if obs == "N" else rf"$\langle h\rangle/L$, w = {w:g}", fontsize=8)
        np.atleast_1d(axes)[0].legend(frameon=False, fontsize=5)
        save(fig, outputs)


def critical_width_vs_piles(table: pd.DataFrame, outputs) -> None:
    """Bootstrap error of w_c(L) and w_c(inf) against the piles (and CPU) behind them."""
    with plt.rc_context(STYLE):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        for length, g in table[table["quantity"] == "w_c(L)"].groupby("L"):
            g = g.dropna(subset=["se"])
            ax.loglog(g["piles"], g["se"], "o-", label=f"$w_c$(L = {length:g})")
        inf = table[table["quantity"] == "w_c(inf)"].dropna(subset=["se"])
        if len(inf):
            piles = table[table["quantity"] == "w_c(L)"].groupby("fraction")["piles"].max()
            ax.loglog(piles.loc[inf["fraction"]].to_numpy(), inf["se"], "s-k", label=r"$w_c(\infty)$")
            x = piles.to_numpy(float)
            ax.loglog(x, inf["se"].iloc[-1] * np.sqrt(x.max() / x), ":", color="0.5", label=r"$\propto n^{-1/2}$")
        ax.set_xlabel("piles per L")
        ax.set_ylabel("bootstrap standard error")
        ax.legend(frameon=False)
        save(fig, outputs)


def dt_observables(
    table: pd.DataFrame,
    outputs,
    cpu: str = "cpu_s_per_discharge",
    by: str = "dt_safety",
    reference: str = "finest step",
) -> None:
    """Each observable's deviation from the reference (the finest step; or the setting ``by`` names),
    in units of its combined error (|z|; F(s): the KS statistic's 1 - p), against the CPU time (per
    discharge, or per pile: ``cpu``), one panel per L."""
    compared = table[table["observable"] != "stable"]
    lengths = sorted(compared["L"].unique())
    with plt.rc_context(STYLE):
        fig, axes = plt.subplots(
            1, len(lengths), figsize=(COLUMN_WIDTH * len(lengths), 2.6), squeeze=False, constrained_layout=True
        )
        markers = {
            "N": "s",
            "bank_mean_h_over_L": "v",
            "bank_sigma_h_over_L": "<",
            "mean_h_over_L": "o",
            "sigma_h_over_L": "^",
            "w_c": "D",
        }
        for ax, length in zip(axes[0], lengths):
            g = compared[compared["L"] == length]
            for obs, marker in markers.items():
                part = g[g["observable"] == obs].dropna(subset=["z"])
                if part.empty:
                    continue
                worst = part.assign(az=part["z"].abs()).groupby(by).agg(az=("az", "max"), cpu=(cpu, "first"))
                ax.plot(worst["cpu"], worst["az"], marker=marker, ls="-", label=f"max |z| {obs.replace('_', ' ')}")
            for dist in ("F(s)", "F(N)"):
                ks = g[g["observable"] == dist].groupby(by).agg(p=("ks_p", "min"), cpu=(cpu, "first"))
                if len(ks):
                    ax.plot(ks["cpu"], 1.959964 * (1 - ks["p"]) / 0.95, "x:", label=f"{dist}: 1.96 (1 - min KS p)/0.95")
            for s, r in g.groupby(by)[cpu].first().items():
                ax.annotate(f"{s:g}", (r, 0.05), fontsize=5, rotation=90)
            ax.axhline(1.959964, color="k", lw=0.6, ls="--")
            ax.set_xscale("log")
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.set_xlabel("CPU per discharge (s)" if cpu == "cpu_s_per_discharge" else "CPU per pile (s)")
            ax.set_ylabel(f"deviation from the {reference}")
            ax.set_title(f"L = {length:g} (labels: {by})", fontsize=8)
        axes[0][0].legend(frameon=False, fontsize=5)
        save(fig, outputs)
