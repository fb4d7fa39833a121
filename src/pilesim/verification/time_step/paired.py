"""Paired comparisons of one stage at two steps: the same piles (or the same rains) at a trial step and
at the reference, pile by pile, for the discharges and for the bank; shared by the one-stage
time-step studies and the rain's stop-rule study."""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy.stats import ks_2samp

from ..compare import (
    HEIGHT_RESOLUTION,
    Z95,
    paired_z,
)


def paired_discharge_rows(base: dict, stats, ref_stats, d: pd.DataFrame, ref_d: pd.DataFrame, is_reference: bool):
    """The discharge observables of one setting against the reference's, on the same piles
    (:func:`paired_statistics` of each): <h>/L, sigma_h/L and w_c by the paired bootstrap z,
    F(s) by a two-sample KS test with the share of identical s."""
    table, reps, mean_b, c = stats
    ref_table, ref_reps, ref_mean_b, ref_c = ref_stats
    resolution = HEIGHT_RESOLUTION / base["L"]
    ref_s = ref_d.set_index(["pile_id", "w"])["avalanche_size"]
    rows = []
    for k, (row, ref) in enumerate(zip(table.itertuples(), ref_table.itertuples())):
        for name, value, ref_value, rep, ref_rep in (
            ("mean_h_over_L", row.mean_h_over_L, ref.mean_h_over_L, mean_b[:, k], ref_mean_b[:, k]),
            ("sigma_h_over_L", row.sigma_h_over_L, ref.sigma_h_over_L, reps[:, k], ref_reps[:, k]),
        ):
            z = paired_z(rep, ref_rep, value, ref_value, resolution)
            rows.append(
                {
                    **base,
                    "observable": name,
                    "w": row.w,
                    "value": value,
                    "reference": ref_value,
                    "z": z,
                    "ks_p": np.nan,
                    "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
                }
            )
    sizes = d.set_index(["pile_id", "w"])["avalanche_size"]
    for w in sorted(d["w"].unique()):
        a = sizes.xs(w, level="w")
        b = ref_s.xs(w, level="w")
        p = 1.0 if is_reference else float(ks_2samp(a.to_numpy(), b.to_numpy()).pvalue)
        rows.append(
            {
                **base,
                "observable": "F(s)",
                "w": float(w),
                "value": float(a.mean()),
                "reference": float(b.mean()),
                "z": np.nan,
                "ks_p": p,
                "identical_s": float(np.mean(a.to_numpy() == b.loc[a.index].to_numpy())),
                "indistinguishable": p > 0.05,
            }
        )
    # the fits themselves, flagged or not: a flag says the sample does not locate the peak
    # well, which the paired bootstrap spread already carries
    value = c.fit.centre if c.fit.ok else np.nan
    ref_value = ref_c.fit.centre if ref_c.fit.ok else np.nan
    z = paired_z(c.centres, ref_c.centres, value, ref_value)
    rows.append(
        {
            **base,
            "observable": "w_c",
            "w": np.nan,
            "value": value,
            "reference": ref_value,
            "z": z,
            "ks_p": np.nan,
            "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
        }
    )
    return rows


BANK_NAMES = {"mean_h_over_L": "bank_mean_h_over_L", "sigma_h_over_L": "bank_sigma_h_over_L"}


def paired_bank_and_discharge_rows(
    base: dict, ns, hs, ref_n, ref_h, picks, stats, ref_stats, d, ref_d, is_reference: bool
) -> list[dict]:
    """A bank and its discharges against the reference bank and its discharges: the bank's rows
    (:func:`paired_bank_rows`, its own h named apart by ``BANK_NAMES``), then the discharge rows
    (:func:`paired_discharge_rows`)."""
    rows = paired_bank_rows(base, ns, hs, ref_n, ref_h, picks, is_reference)
    for r in rows:
        r["observable"] = BANK_NAMES.get(r["observable"], r["observable"])
        r["w"] = np.nan
    return rows + paired_discharge_rows(base, stats, ref_stats, d, ref_d, is_reference)


def paired_bank_rows(base: dict, ns, hs, ref_n, ref_h, picks, is_reference: bool) -> list[dict]:
    """The observables of a bank against the reference bank's, the same pile ids drawn in both:
    N and the centre height h/L (mean, spread) by the paired bootstrap z, F(N) by a KS test."""
    resolution = HEIGHT_RESOLUTION / base["L"]
    rows = []
    for name, a, b, res in (
        ("N", ns, ref_n, 0.0),
        ("mean_h_over_L", hs, ref_h, resolution),
    ):
        z = paired_z(a[picks].mean(axis=1), b[picks].mean(axis=1), float(a.mean()), float(b.mean()), res)
        rows.append(
            {
                **base,
                "observable": name,
                "value": float(a.mean()),
                "reference": float(b.mean()),
                "z": z,
                "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
            }
        )
    a_sd, b_sd = hs[picks].std(axis=1, ddof=1), ref_h[picks].std(axis=1, ddof=1)
    z = paired_z(a_sd, b_sd, float(hs.std(ddof=1)), float(ref_h.std(ddof=1)), resolution)
    rows.append(
        {
            **base,
            "observable": "sigma_h_over_L",
            "value": float(hs.std(ddof=1)),
            "reference": float(ref_h.std(ddof=1)),
            "z": z,
            "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
        }
    )
    p = 1.0 if is_reference else float(ks_2samp(ns, ref_n).pvalue)
    rows.append(
        {
            **base,
            "observable": "F(N)",
            "value": float(np.median(ns)),
            "reference": float(np.median(ref_n)),
            "z": np.nan,
            "ks_p": p,
            "indistinguishable": p > 0.05,
        }
    )
    return rows
