"""Figs 1-5 (docs/model.md, "Study and figures"), drawn from tables and piles only.

Saved without dates in their metadata so that a rerun is byte-identical.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

from ..analysis.fits import PeakFit  # noqa: E402
from ..io import atomic_write  # noqa: E402

COLUMN_WIDTH = 3.4  # inches, one journal column
STYLE = {
    "font.size": 8,
    "axes.labelsize": 9,
    "legend.fontsize": 7,
    "lines.linewidth": 1.0,
    "lines.markersize": 3.5,
    "savefig.dpi": 200,
}


def save(fig, outputs: Sequence[str | Path]) -> None:
    for out in outputs:
        out = str(out)
        meta = (
            {"CreationDate": None} if out.endswith(".pdf") else ({"Software": None} if out.endswith(".png") else None)
        )
        fmt = Path(out).suffix.lstrip(".")
        atomic_write(
            out, lambda tmp, fmt=fmt, meta=meta: fig.savefig(tmp, format=fmt, metadata=meta, bbox_inches="tight")
        )
    plt.close(fig)


def _disks(ax, x, y, d, color, edge="none", lw=0.0, zorder=1):
    coll = EllipseCollection(
        d,
        d,
        np.zeros_like(d),
        units="xy",
        offsets=np.column_stack([x, y]),
        offset_transform=ax.transData,
        facecolors=color,
        edgecolors=edge,
        linewidths=lw,
        zorder=zorder,
    )
    ax.add_collection(coll)


def _floor(ax, length, hole):
    ax.plot([-length / 2, -hole / 2], [0, 0], color="k", lw=1.2)
    ax.plot([hole / 2, length / 2], [0, 0], color="k", lw=1.2)


def fig1(pile, snapshots: list[dict], outputs, style: dict | None = None) -> None:
    """The pile before discharge, then after it for each snapshot (w, grains, arch).

    ``snapshots``: dicts with ``w``, ``grains`` (DataFrame grain, x, y, d) and
    ``arch`` (pile grain ids or None).  An arch is drawn in colour in place and
    again, isolated and enlarged, in an inset.
    """
    with plt.rc_context({**STYLE, **(style or {})}):
        n = 1 + len(snapshots)
        fig, axes = plt.subplots(n, 1, figsize=(COLUMN_WIDTH, 1.45 * n + 0.3), sharex=True, constrained_layout=True)
        axes = np.atleast_1d(axes)
        length = pile.length
        top = max(float((pile.grains["y"] + pile.grains["d"] / 2).max()) if pile.n else 1.0, 1.0)
        g = pile.grains
        _disks(axes[0], g["x"].to_numpy(), g["y"].to_numpy(), g["d"].to_numpy(), "0.55")
        _floor(axes[0], length, 0.0)
        axes[0].set_title(f"(a) L = {length:g}, before discharge, N = {pile.n}", fontsize=8, loc="left")
        for k, (ax, snap) in enumerate(zip(axes[1:], snapshots)):
            gr = snap["grains"]
            arch = snap.get("arch")
            in_arch = gr["grain"].isin(arch).to_numpy() if arch is not None else np.zeros(len(gr), bool)
            _disks(ax, gr["x"].to_numpy()[~in_arch], gr["y"].to_numpy()[~in_arch], gr["d"].to_numpy()[~in_arch], "0.55")
            if in_arch.any():
                _disks(
                    ax,
                    gr["x"].to_numpy()[in_arch],
                    gr["y"].to_numpy()[in_arch],
                    gr["d"].to_numpy()[in_arch],
                    "tab:red",
                    zorder=2,
                )
                inset = ax.inset_axes([0.74, 0.50, 0.25, 0.48])  # in the headroom, right of the peak
                a = gr[in_arch]
                _disks(inset, a["x"].to_numpy(), a["y"].to_numpy(), a["d"].to_numpy(), "tab:red", "k", 0.4)
                half = 0.5 * snap["w"]
                inset.plot([a["x"].min() - 1, -half], [0, 0], "k", lw=1)
                inset.plot([half, a["x"].max() + 1], [0, 0], "k", lw=1)
                inset.set_xlim(a["x"].min() - 1, a["x"].max() + 1)
                inset.set_ylim(-0.3, a["y"].max() + 0.8)
                inset.set_aspect("equal")
                inset.set_xticks([])
                inset.set_yticks([])
                inset.set_title("arch", fontsize=6, pad=1)
            _floor(ax, length, snap["w"])
            label = "arch" if in_arch.any() else "no arch"
            ax.set_title(
                f"({chr(98 + k)}) w = {snap['w']:g}: s = {snap['avalanche_size']}, "
                f"h/L = {snap['centre_height'] / length:.3f}, {label}",
                fontsize=8,
                loc="left",
            )
        for ax in axes:
            ax.set_aspect("equal")
            ax.set_xlim(-length / 2 - 1, length / 2 + 1)
            ax.set_ylim(-1.0, 1.6 * top + 0.5)  # headroom for the arch inset
            ax.set_yticks([])
        axes[-1].set_xlabel(r"$x/\bar d$")
        save(fig, outputs)


def force_chains(length: float, panels: list[tuple[str, pd.DataFrame, float]], outputs, style: dict | None = None):
    """One panel per (title, contact segments, hole width): each contact drawn between the two centres
    with a width proportional to its normal force -- the force chains that hold the heap up."""
    from matplotlib.collections import LineCollection

    with plt.rc_context({**STYLE, **(style or {})}):
        n = len(panels)
        fig, axes = plt.subplots(n, 1, figsize=(COLUMN_WIDTH, 1.3 * n + 0.3), sharex=True, constrained_layout=True)
        axes = np.atleast_1d(axes)
        scale = max((float(t["fn"].max()) for _, t, _ in panels if len(t)), default=1.0)
        top = max((float(t[["y0", "y1"]].to_numpy().max()) for _, t, _ in panels if len(t)), default=1.0)
        for ax, (title, seg, hole) in zip(axes, panels):
            if len(seg):
                fn = seg["fn"].clip(lower=0.0).to_numpy()
                lines = np.stack([seg[["x0", "y0"]].to_numpy(), seg[["x1", "y1"]].to_numpy()], axis=1)
                ax.add_collection(LineCollection(lines, linewidths=0.2 + 2.5 * fn / scale, colors="k"))
            _floor(ax, length, hole)
            ax.set_title(f"{title}: {len(seg)} contacts", fontsize=8, loc="left")
            ax.set_aspect("equal")
            ax.set_xlim(-length / 2 - 1, length / 2 + 1)
            ax.set_ylim(-1.0, top + 1.0)
            ax.set_yticks([])
        axes[-1].set_xlabel(r"$x/\bar d$ (line width $\propto$ normal force)")
        save(fig, outputs)


def fig2(
    cdf: pd.DataFrame,
    length: float,
    widths: Sequence[float] | None,
    outputs,
    style: dict | None = None,
    regimes: pd.DataFrame | None = None,
) -> None:
    """Semi-log F(s) = P(S >= s) at one L for several w; the legend names each curve's regime."""
    short = {"one exponential": "1 exp.", "two scales": "2 scales", "one large scale": "1 large"}
    named = {}
    if regimes is not None:
        r = regimes[regimes["L"] == length]
        named = {round(float(w), 6): short.get(x, x) for w, x in zip(r["w"], r["regime"])}
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        d = cdf[cdf["L"] == length]
        available = sorted(d["w"].unique())
        chosen = [w for w in available if widths is None or any(abs(w - c) < 1e-9 for c in widths)] or available
        colours = plt.cm.viridis(np.linspace(0, 0.9, len(chosen)))
        for w, c in zip(chosen, colours):
            part = d[(d["w"] == w) & (d["F"] > 0)]
            regime = named.get(round(float(w), 6))
            label = f"w = {w:g}" + (f" ({regime})" if regime else "")
            ax.step(part["s"], part["F"], where="post", color=c, label=label)
        ax.set_yscale("log")
        ax.set_xlabel(r"avalanche size $s$")
        ax.set_ylabel(r"$F(s) = P(S \geq s)$")
        ax.set_title(f"L = {length:g}", fontsize=8)
        ax.legend(ncol=2, frameon=False)
        save(fig, outputs)


def _per_length(ax, table, column, lo, hi, label):
    lengths = sorted(table["L"].unique())
    colours = plt.cm.plasma(np.linspace(0, 0.85, len(lengths)))
    for length, c in zip(lengths, colours):
        t = table[table["L"] == length].sort_values("w")
        ax.errorbar(
            t["w"],
            t[column],
            yerr=[t[column] - t[lo], t[hi] - t[column]],
            fmt="o",
            color=c,
            capsize=1.5,
            elinewidth=0.6,
            label=f"L = {length:g}",
        )
    ax.set_xlabel(r"outlet width $w/\bar d$")
    ax.set_ylabel(label)
    return dict(zip(lengths, colours))


def collapse_probability(regimes: pd.DataFrame, outputs, style: dict | None = None) -> None:
    """P(h = 0), the share of discharges that empty the centre, against w for every L."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        colours = _per_length(ax, regimes, "collapse_probability", "collapse_lo", "collapse_hi", r"$P(h = 0)$")
        for length, c in colours.items():
            t = regimes[regimes["L"] == length].sort_values("w")
            ax.plot(t["w"], t["collapse_probability"], color=c, lw=0.7)
        ax.set_ylim(-0.03, 1.03)
        ax.legend(frameon=False)
        save(fig, outputs)


def fig3(heights: pd.DataFrame, outputs, style: dict | None = None) -> None:
    """<h>/L against w for every L."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        colours = _per_length(ax, heights, "mean_h_over_L", "mean_lo", "mean_hi", r"$\langle h\rangle / L$")
        for length, c in colours.items():
            t = heights[heights["L"] == length].sort_values("w")
            ax.plot(t["w"], t["mean_h_over_L"], color=c, lw=0.7)
        ax.legend(frameon=False)
        save(fig, outputs)


def fig4(heights: pd.DataFrame, peaks: pd.DataFrame, outputs, style: dict | None = None) -> None:
    """sigma_h/L against w for every L, with the fitted peak; its centre is w_c(L)."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        colours = _per_length(ax, heights, "sigma_h_over_L", "sigma_lo", "sigma_hi", r"$\sigma_h / L$")
        for _, p in peaks.iterrows():
            if not np.isfinite(p["amplitude"]):
                continue
            c = colours.get(p["L"], "k")
            # the curve is drawn where it was fitted
            fit = PeakFit(
                p["model"],
                p["amplitude"],
                p["w_c"],
                p["width"],
                p["base"],
                p["chi2_per_dof"],
                True,
                p["fit_w_lo"],
                p["fit_w_hi"],
            )
            if not p["ok"]:  # a flagged fit (not a w_c): drawn dashed, without its centre
                ax.plot(*fit.curve_grid(), color=c, lw=0.6, ls="--")
                continue
            ax.plot(*fit.curve_grid(), color=c, lw=0.9)
            ax.axvline(p["w_c"], color=c, lw=0.5, ls=":")
        ax.legend(frameon=False)
        save(fig, outputs)


def fig5(
    peaks: pd.DataFrame,
    critical: dict,
    outputs,
    style: dict | None = None,
    sizes: pd.DataFrame | None = None,
    joint: dict | None = None,
) -> None:
    """The sigma_h peak's w_c(L) (the paper's definition) against 1/L with the weighted linear fit and
    its extrapolation to 1/L = 0; beside it w_half(L) of the collapse probability and every form the
    joint fit gives w_c(L) (:mod:`.collapse`)."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        ok = peaks[peaks["ok"]]
        x = 1.0 / ok["L"].to_numpy(float)
        ax.errorbar(
            x,
            ok["w_c"],
            yerr=[ok["w_c"] - ok["w_c_lo"], ok["w_c_hi"] - ok["w_c"]],
            fmt="o",
            color="k",
            capsize=2,
            label=r"$w_c(L)$: $\sigma_h$ peak",
        )
        if sizes is not None and joint is not None:
            from .collapse import draw_forms

            draw_forms(ax, sizes, joint, max(x.max() if x.size else 0.05, 0.01) * 1.05)
        if critical.get("ok"):
            grid = np.linspace(0, max(x.max() if x.size else 0.05, 0.01) * 1.05, 50)
            ax.plot(
                grid, critical["w_c_inf"] + critical["slope"] * grid, color="tab:blue", lw=0.9, label="peak: linear fit"
            )
            ax.errorbar(
                [0.0],
                [critical["w_c_inf"]],
                yerr=[[critical["w_c_inf"] - critical["w_c_inf_lo"]], [critical["w_c_inf_hi"] - critical["w_c_inf"]]],
                fmt="s",
                color="tab:blue",
                capsize=2,
                label=rf"$w_c(\infty) = {critical['w_c_inf']:.2f}"
                rf"^{{+{critical['w_c_inf_hi'] - critical['w_c_inf']:.2f}}}"
                rf"_{{-{critical['w_c_inf'] - critical['w_c_inf_lo']:.2f}}}$",
            )
        ax.set_xlim(left=-0.002)
        ax.set_xlabel(r"$1/L$")
        ax.set_ylabel(r"$w_c/\bar d$")
        ax.legend(frameon=False, fontsize="x-small")
        save(fig, outputs)
