"""The collapse probability's figures: w_half(L) and the fitted forms of w_c(L) in Fig. 5, and the
finite-size-scaling collapse of P_c against (w - w_c(L)) / delta(L)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from ..analysis import binomial, scaling  # noqa: E402
from .figures import COLUMN_WIDTH, STYLE, save  # noqa: E402

FORM_LABELS = {
    "inverse_L": r"$w_\infty - a/L$",
    "power_L": r"$w_\infty - A\,L^{-1/\nu}$",
    "log_L": r"$a + c\ln L$",
    "power_growth": r"$a\,L^{\kappa}$",
}
FORM_STYLES = {"inverse_L": "-", "power_L": "--", "log_L": ":", "power_growth": "-."}


def form_parameters(summary: dict, form: str) -> np.ndarray:
    """The fitted theta of one form as a (1, p) row, in the order scaling.FORMS names them."""
    values = summary["forms"][form]["parameters_fitted"]
    return np.array([[values[n] for n in scaling.FORMS[form][0] + scaling.WIDTH_PARAMETERS]])


def draw_forms(ax, sizes: pd.DataFrame, summary: dict, x_max: float) -> None:
    """w_half(L) with its pile-bootstrap interval against 1/L, and every fitted form of w_c(L)."""
    ok = sizes[sizes["located"]]
    x = 1.0 / ok["L"].to_numpy(float)
    ax.errorbar(
        x + 0.0004,
        ok["w_half"],
        yerr=[ok["w_half"] - ok["w_half_lo"], ok["w_half_hi"] - ok["w_half"]],
        fmt="D",
        ms=3,
        color="tab:red",
        capsize=2,
        label=r"$w_{1/2}(L)$: $P_c = 1/2$",
    )
    if "forms" not in summary:
        return
    best = summary["forms"]
    for form in scaling.FORMS:
        if form not in best:
            continue
        # a form without a finite limit runs off to infinity at 1/L = 0: drawn up to the largest
        # size it predicts, where the forms part
        end = 1e-4 if scaling.FORMS[form][1] else 1.0 / max(scaling.PREDICTION_LENGTHS)
        lengths = 1.0 / np.linspace(x_max, end, 200)
        q = len(scaling.FORMS[form][0])
        curve = scaling.critical_width(form, form_parameters(summary, form)[:, :q], lengths)[0]
        gap = best[form]["aic"] - min(v["aic"] for v in best.values())
        ax.plot(
            1.0 / lengths,
            curve,
            FORM_STYLES[form],
            color="tab:red",
            lw=0.8,
            alpha=0.8,
            label=f"{FORM_LABELS[form]} (ΔAIC {gap:.1f})",
        )


def collapse_scaling(regimes: pd.DataFrame, summary: dict, outputs, style: dict | None = None) -> None:
    """P(h = 0) of every (L, w) against (w - w_c(L)) / delta(L) of the joint fit's best form, with F."""
    with plt.rc_context({**STYLE, **(style or {})}):
        fig, ax = plt.subplots(figsize=(COLUMN_WIDTH, 2.6))
        if "forms" in summary:
            form = summary["best"]
            theta = form_parameters(summary, form)
            q = len(scaling.FORMS[form][0])
            lengths = sorted(float(x) for x in summary["lengths"])
            colours = plt.cm.plasma(np.linspace(0, 0.85, len(lengths)))
            for length, c in zip(lengths, colours):
                t = regimes[regimes["L"] == length].sort_values("w")
                wc = scaling.critical_width(form, theta[:, :q], [length])[0, 0]
                dl = scaling.transition_width(theta, [length])[0, 0]
                ax.errorbar(
                    (t["w"] - wc) / dl,
                    t["collapse_probability"],
                    yerr=[t["collapse_probability"] - t["collapse_lo"], t["collapse_hi"] - t["collapse_probability"]],
                    fmt="o",
                    ms=2.5,
                    color=c,
                    elinewidth=0.5,
                    capsize=1,
                    label=f"L = {length:g}",
                )
            eta = np.linspace(-4, 4, 200)
            ax.plot(eta, binomial.link_cdf(summary["link"], eta), color="k", lw=0.9, label=f"F ({summary['link']})")
            ax.set_title(f"{FORM_LABELS[form]}, $\\delta = b\\,L^{{-\\theta}}$", fontsize="small")
            ax.set_xlim(-5, 5)
        ax.set_xlabel(r"$(w - w_c(L))/\delta(L)$")
        ax.set_ylabel(r"$P_c = P(h = 0)$")
        ax.set_ylim(-0.03, 1.03)
        ax.legend(frameon=False, fontsize="x-small")
        save(fig, outputs)
