"""Two finished studies, observable by observable: did a change move a result, or only draw new samples?

A change that keeps every state bit for bit needs no such test: its results are the same files. A
change that rounds differently (a compiler flag, a new order of a sum) or lists other pairs (a
skin) makes every pile and discharge a new sample, since the dynamics is chaotic, so the figures
differ from point to point however harmless the change. This module tells the two cases apart with
the figures' own numbers, read from two ``results/`` directories of the same configuration:

* N(L), the grains of each bank (mean and its standard error over piles);
* <h>/L and sigma_h/L at each (L, w) (``statistics/heights.parquet``: the pile bootstrap's errors);
* F(s) at each (L, w), by a two-sample Kolmogorov-Smirnov test of the avalanche sizes;
* w_c(L) with the error of ``statistics/peaks.parquet`` (widened as the study widens it), and
  w_c(infinity) from ``statistics/critical_width.json``.

Each deviation is z = difference / combined error (treating the two studies as independent, which
is conservative where they share piles' seeds), and the verdict counts them as the time-step study
does (:func:`pilesim.verification.compare.difference_counts`): how many differ at 95 % each,
how many would by chance, and how many at family-wise 95 % (Holm). Those counts take the
observables as independent, and the observables of one L are not: they share its piles, so a bank
whose N lies off its mean moves the heights where the outlet clogs and the avalanche sizes where it
does not, all together. Flags that cluster at one L and follow its N are a question for more piles of
that L (deposit more with both versions), not a verdict on the change.

:func:`pile_permutation` is the test that takes the piles as the unit: at each L, under the
hypothesis that the change only drew new samples, the two studies' piles are exchangeable, so the
piles of both (each with its N, and its h and s at every shared width) are dealt out again at random
into two studies of the same sizes, and the count of observables of that L that differ at 95 % is
recounted. The observed count's rank among the dealt ones is its p-value, with every correlation
between the observables of one L (one bank's N moving its heights and sizes) inside the null. Its
per-pile statistics are simpler than the table's (Welch z of the means, the delta-method error of
the standard deviation, an asymptotic KS test), the same for the observed and the dealt piles.

``python -m pilesim.verification.study_comparison RESULTS_A RESULTS_B`` prints the verdict as JSON;
``--table FILE.csv`` writes every row.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.stats import ks_2samp, norm

from ..analysis.statistics import sd_standard_error
from ..io import read_json, read_table
from .compare import Z95, deviation, difference_counts


def _row(observable: str, length: float, w: float, a: float, ea: float, b: float, eb: float) -> dict:
    z = deviation(a, ea, b, eb)
    return {
        "observable": observable,
        "L": length,
        "w": w,
        "a": a,
        "error_a": ea,
        "b": b,
        "error_b": eb,
        "z": z,
        "ks_p": np.nan,
        "indistinguishable": bool(np.isfinite(z) and abs(z) < Z95),
        "identical": bool(a == b or (not np.isfinite(a) and not np.isfinite(b))),
    }


def _by_length(results: Path, name: str) -> dict[float, pd.DataFrame]:
    out = {}
    for path in sorted(results.glob(f"L*/{name}")):
        table = read_table(path)
        if len(table):
            out[float(table["L"].iloc[0])] = table
    return out


def _grains(banks_a: dict, banks_b: dict) -> list[dict]:
    rows = []
    for length in sorted(set(banks_a) & set(banks_b)):
        na, nb = banks_a[length]["N"].to_numpy(float), banks_b[length]["N"].to_numpy(float)
        se = [n.std(ddof=1) / math.sqrt(n.size) if n.size > 1 else np.nan for n in (na, nb)]
        rows.append(_row("N", length, np.nan, na.mean(), se[0], nb.mean(), se[1]))
    return rows


def _heights(a: pd.DataFrame, b: pd.DataFrame, confidence: float) -> list[dict]:
    """<h>/L (error from its bootstrap interval, half-width over z of the confidence) and sigma_h/L."""
    half = norm.ppf(0.5 + 0.5 * confidence)
    rows = []
    both = a.merge(b, on=["L", "w"], suffixes=("_a", "_b"))
    for r in both.itertuples():
        ea = (r.mean_hi_a - r.mean_lo_a) / (2 * half)
        eb = (r.mean_hi_b - r.mean_lo_b) / (2 * half)
        rows.append(_row("mean_h_over_L", r.L, r.w, r.mean_h_over_L_a, ea, r.mean_h_over_L_b, eb))
        rows.append(
            _row("sigma_h_over_L", r.L, r.w, r.sigma_h_over_L_a, r.sigma_se_a, r.sigma_h_over_L_b, r.sigma_se_b)
        )
    return rows


def _avalanches(discharges_a: dict, discharges_b: dict) -> list[dict]:
    rows = []
    for length in sorted(set(discharges_a) & set(discharges_b)):
        sizes_a = {float(w): g["avalanche_size"].to_numpy() for w, g in discharges_a[length].groupby("w")}
        sizes_b = {float(w): g["avalanche_size"].to_numpy() for w, g in discharges_b[length].groupby("w")}
        for w in sorted(set(sizes_a) & set(sizes_b)):
            sa, sb = sizes_a[w], sizes_b[w]
            same = bool(np.array_equal(np.sort(sa), np.sort(sb)))
            p = 1.0 if same else float(ks_2samp(sa, sb).pvalue)
            row = _row("F(s)", length, w, float(sa.mean()), np.nan, float(sb.mean()), np.nan)
            rows.append({**row, "z": np.nan, "ks_p": p, "indistinguishable": p > 0.05, "identical": same})
    return rows


def _critical_widths(a: pd.DataFrame, b: pd.DataFrame, inf_a: dict, inf_b: dict) -> list[dict]:
    rows = []
    both = a.merge(b, on="L", suffixes=("_a", "_b"))
    for r in both.itertuples():
        wa = r.w_c_a if r.ok_a else np.nan
        wb = r.w_c_b if r.ok_b else np.nan
        rows.append(_row("w_c", r.L, np.nan, wa, r.w_c_se_a, wb, r.w_c_se_b))
    if inf_a.get("ok") and inf_b.get("ok"):
        rows.append(
            _row(
                "w_c_inf", np.inf, np.nan, inf_a["w_c_inf"], inf_a["w_c_inf_se"], inf_b["w_c_inf"], inf_b["w_c_inf_se"]
            )
        )
    elif inf_a.get("ok") != inf_b.get("ok"):
        rows.append(_row("w_c_inf", np.inf, np.nan, inf_a.get("w_c_inf", np.nan), np.nan, np.nan, np.nan))
    return rows


def compare_studies(results_a: str | Path, results_b: str | Path, confidence: float = 0.95) -> pd.DataFrame:
    """One row per observable both studies have: both values and errors, z (or the KS p for F(s)),
    and whether the two are indistinguishable at 95 %. ``confidence`` is the level of the heights'
    intervals (the studies' ``statistics.confidence``)."""
    a, b = Path(results_a), Path(results_b)
    stats_a, stats_b = a / "statistics", b / "statistics"
    rows = _grains(_by_length(a, "bank.parquet"), _by_length(b, "bank.parquet"))
    rows += _heights(read_table(stats_a / "heights.parquet"), read_table(stats_b / "heights.parquet"), confidence)
    rows += _avalanches(_by_length(a, "discharges.parquet"), _by_length(b, "discharges.parquet"))
    rows += _critical_widths(
        read_table(stats_a / "peaks.parquet"),
        read_table(stats_b / "peaks.parquet"),
        read_json(stats_a / "critical_width.json"),
        read_json(stats_b / "critical_width.json"),
    )
    return pd.DataFrame(rows)


def comparison_verdict(table: pd.DataFrame) -> dict:
    """The counts of :func:`difference_counts`, the largest |z|, the smallest KS p, and how many
    observables are identical in the two (an F(s) when its samples are); ``consistent``: no more
    single differences than chance gives, none family-wise."""
    z = table["z"].abs()
    return {
        **difference_counts(table),
        "identical": int(table["identical"].sum()),
        "largest_abs_z": float(z.max()) if z.notna().any() else None,
        "smallest_ks_p": float(table["ks_p"].min()) if table["ks_p"].notna().any() else None,
    }


def _pooled_piles(bank_a, dis_a, bank_b, dis_b) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, list[float]]:
    """(N [pile], h/L [pile, w], s [pile, w], piles of a, widths) of both studies' piles at one L, a's first,
    over the widths at which every pile of both was discharged."""
    tables = []
    for bank, dis in ((bank_a, dis_a), (bank_b, dis_b)):
        ids = bank["pile_id"].to_numpy()
        h = dis.pivot(index="pile_id", columns="w", values="centre_height_over_L").reindex(ids)
        s = dis.pivot(index="pile_id", columns="w", values="avalanche_size").reindex(ids)
        tables.append((bank["N"].to_numpy(float), h, s))
    widths = [w for w in tables[0][1].columns if w in tables[1][1].columns]
    widths = [w for w in widths if all(t[1][w].notna().all() and t[2][w].notna().all() for t in tables)]
    n = np.concatenate([t[0] for t in tables])
    h = np.concatenate([t[1][widths].to_numpy(float) for t in tables])
    sizes = np.concatenate([t[2][widths].to_numpy(float) for t in tables])
    return n, h, sizes, int(tables[0][0].size), [float(w) for w in widths]


def _group_moments(x: np.ndarray, in_group: np.ndarray) -> tuple[np.ndarray, ...]:
    """(mean, sd, se of the mean, se of the sd) of the piles ``in_group`` [deal, pile] picks, per column of
    x [pile, k]: the statistics' own errors (:func:`sd_standard_error`), over NaN where a pile is not picked."""
    picked = np.where(in_group[:, :, None], x[None, :, :], np.nan)
    n = in_group.sum(axis=1)[:, None].astype(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        sd = np.nanstd(picked, axis=1, ddof=1)
        return np.nanmean(picked, axis=1), sd, sd / np.sqrt(n), sd_standard_error(picked, axis=1)


#: :func:`deviation` over arrays, element by element: the table's own rule, not a copy of it
_deviations = np.vectorize(deviation, otypes=[float])


def _flagged(a: np.ndarray, ea: np.ndarray, b: np.ndarray, eb: np.ndarray) -> np.ndarray:
    """Where two estimates differ at 95 %, as the table counts them: by :func:`deviation`, whose NaN
    (only one has a value, or no error judges the difference) is a difference."""
    with np.errstate(invalid="ignore"):  # the NaN z of a one-sided value, as deviation means it
        z = _deviations(a, ea, b, eb)
    return ~(np.isfinite(z) & (np.abs(z) < Z95))


def _flag_counts(n: np.ndarray, h: np.ndarray, sizes: np.ndarray, in_a: np.ndarray) -> np.ndarray:
    """The observables of one L that differ at 95 % (N; <h>/L, sigma_h/L and F(s) at each width), per deal."""
    from scipy.special import kolmogorov

    in_b = ~in_a
    stats = {}
    for name, x in (("N", n[:, None]), ("h", h)):
        stats[name] = [_group_moments(x, g) for g in (in_a, in_b)]
    (ma, sa, ema, esa), (mb, sb, emb, esb) = stats["N"]
    count = _flagged(ma, ema, mb, emb).sum(axis=1)
    (ma, sa, ema, esa), (mb, sb, emb, esb) = stats["h"]
    count = count + _flagged(ma, ema, mb, emb).sum(axis=1) + _flagged(sa, esa, sb, esb).sum(axis=1)
    na = in_a.sum(axis=1)
    nb = in_b.sum(axis=1)
    scale = np.sqrt(na * nb / (na + nb))
    for k in range(sizes.shape[1]):
        order = np.argsort(sizes[:, k], kind="stable")
        v = sizes[order, k]
        last = np.r_[v[1:] != v[:-1], True]  # the empirical CDFs are compared after each distinct value
        fa = np.cumsum(in_a[:, order], axis=1)[:, last] / na[:, None]
        fb = np.cumsum(in_b[:, order], axis=1)[:, last] / nb[:, None]
        d = np.max(np.abs(fa - fb), axis=1)
        count = count + (kolmogorov(scale * d) < 0.05)
    return count


def pile_permutation(results_a: str | Path, results_b: str | Path, deals: int = 1000, seed: int = 0) -> dict:
    """At each L both studies have, the count of its observables that differ at 95 % against the
    counts of ``deals`` random deals of the pooled piles into two studies of the same sizes (module
    docstring): ``flags``, ``null_mean``, ``null_95`` (the deals' 95th percentile) and ``p`` (the
    share of deals, the observed one included, that flag as many or more). ``all`` sums over L, deal
    by deal (the deals of different L are independent, as their banks are). The same ``seed`` gives
    the same deals."""
    a, b = Path(results_a), Path(results_b)
    banks_a, banks_b = _by_length(a, "bank.parquet"), _by_length(b, "bank.parquet")
    dis_a, dis_b = _by_length(a, "discharges.parquet"), _by_length(b, "discharges.parquet")
    rng = np.random.default_rng(seed)
    out, total = {}, None
    for length in sorted(set(banks_a) & set(banks_b) & set(dis_a) & set(dis_b)):
        n, h, sizes, piles_a, widths = _pooled_piles(banks_a[length], dis_a[length], banks_b[length], dis_b[length])
        in_a = np.zeros((deals + 1, n.size), dtype=bool)
        in_a[0, :piles_a] = True  # deal 0 is the studies as they are
        for k in range(1, deals + 1):
            in_a[k, rng.permutation(n.size)[:piles_a]] = True
        # in chunks of deals: each holds a [deal, pile, width] copy of the piles' heights
        counts = np.concatenate([_flag_counts(n, h, sizes, in_a[k : k + 100]) for k in range(0, deals + 1, 100)])
        total = counts if total is None else total + counts
        out[f"{length:g}"] = _ranked(counts, 1 + 3 * len(widths)) | {"piles": [piles_a, int(n.size - piles_a)]}
    if total is not None:
        out["all"] = _ranked(total, None)
    return out


def _ranked(counts: np.ndarray, observables: int | None) -> dict:
    null = counts[1:]
    row = {
        "flags": int(counts[0]),
        "null_mean": float(null.mean()) if null.size else None,
        "null_95": float(np.quantile(null, 0.95)) if null.size else None,
        "p": float(np.mean(counts >= counts[0])),
    }
    return row if observables is None else {"observables": observables, **row}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m pilesim.verification.study_comparison", description=__doc__.splitlines()[0]
    )
    ap.add_argument("results_a", help="results/ of the first study")
    ap.add_argument("results_b", help="results/ of the second study, of the same configuration")
    ap.add_argument("--confidence", type=float, default=0.95, help="level of the heights' intervals")
    ap.add_argument("--table", help="write every compared observable to this CSV")
    ap.add_argument(
        "--deals", type=int, default=1000, help="random deals of the piles for the permutation test per L (0: none)"
    )
    ap.add_argument("--seed", type=int, default=0, help="seed of the deals")
    args = ap.parse_args(argv)
    table = compare_studies(args.results_a, args.results_b, args.confidence)
    if args.table:
        table.to_csv(args.table, index=False)
    by_kind = {k: comparison_verdict(g) for k, g in table.groupby("observable")}
    out = {"all": comparison_verdict(table), "by_observable": by_kind}
    if args.deals > 0:
        out["pile_permutation"] = pile_permutation(args.results_a, args.results_b, args.deals, args.seed)
    json.dump(out, sys.stdout, indent=1)
    print()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
