"""Verification: how much to trust each number and what it costs.

Each function returns a tidy table; the workflow's ``verification`` target
writes them to ``results/verification/*.csv`` and draws the figures.

* :func:`work_precision`     -- error against the analytic answer vs wall time, per knob
* :func:`statistical_accuracy` -- N(L) and <h> for a few dt and thresholds vs a fine reference
* :func:`critical_width_vs_piles` -- bootstrap error of w_c(L), w_c(inf) vs piles (CPU)
* :func:`stability`          -- stiff contacts, the measured stability bound vs the derived one
* :func:`extreme_cases`      -- each extreme case with its expectation, observed, pass
* :func:`leaves_out`         -- every piece of work a scene skips, its saving, and that skipping it changes nothing
"""

from __future__ import annotations

import dataclasses
import math
import time
import warnings

import numpy as np
import pandas as pd

from .analysis import fits, statistics
from .deposition import DepositionProtocol, deposit
from .discharge import DISCHARGE_EQUILIBRIUM, DischargeProtocol, discharge
from .equilibrium import EquilibriumCriteria, relax
from .errors import StabilityError
from .params import Floor, Params
from .pile import restore
from .simulation import Simulation

MASS_D1 = 1.0 / 1.05**2


def _contact_time(params: Params) -> float:
    return math.pi * math.sqrt(0.5 * MASS_D1 / params.kn)


# ----------------------------------------------------------------- scenes with analytic answers
def collision(params: Params, v0: float = 1.0) -> tuple[float, float, float]:
    """Head-on pair of d = 1 disks: (restitution, contact duration, wall s)."""
    t0 = time.perf_counter()
    sim = Simulation([[-0.5 - 1e-9, 0.0], [0.5 + 1e-9, 0.0]], [1.0, 1.0],
                     velocities=[[0.5 * v0, 0.0], [-0.5 * v0, 0.0]], params=params, name="collision")
    steps_in = 0
    started = False
    for _ in range(int(20.0 / sim.dt)):
        sim.step(1)
        if sim.contact_count:
            started, steps_in = True, steps_in + 1
        elif started:
            break
    v = sim.velocities
    return (v[1, 0] - v[0, 0]) / v0, steps_in * sim.dt, time.perf_counter() - t0


def rolling(params: Params, v0: float = 0.2) -> tuple[float, float]:
    """A disk sent sliding on the floor: (v at the onset of rolling / v0, wall s)."""
    t0 = time.perf_counter()
    sim = Simulation([[0.0, 0.5477]], [1.0], params=params, floor=Floor(20.0), name="rolling")
    sim.run(5.0)
    sim._vx[0], sim._om[0] = v0, 0.0
    # sliding ends after v0 / (3 mu g) = 0.074: give up (NaN) after 3 time units
    for _ in range(int(3.0 / sim.dt)):
        sim.step(1)
        if sim.velocities[0, 0] + 0.5 * sim.spins[0] <= 1e-3 * v0:
            return sim.velocities[0, 0] / v0, time.perf_counter() - t0
    return float("nan"), time.perf_counter() - t0


def elastic_gas():
    """36 disks on a loose lattice with random, converging velocities: many collisions, then dispersal."""
    rng = np.random.default_rng(3)
    pos = np.array([[i * 1.15, j * 1.15] for i in range(6) for j in range(6)], float) + rng.uniform(-0.05, 0.05, (36, 2))
    d = rng.uniform(0.95, 1.05, 36)
    v = rng.normal(0, 1, (36, 2))
    v -= v.mean(0)
    v += -(pos - pos.mean(0)) * 0.3
    return pos, d, v


def gas_energy(sim, kn):
    """Kinetic plus normal-spring energy of a frictionless scene without floor."""
    x, d = sim.positions, sim.diameters
    r = np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(-1))
    overlap = np.clip(0.5 * (d[:, None] + d[None, :]) - r, 0, None)
    np.fill_diagonal(overlap, 0.0)
    return sim.kinetic_energy() + 0.25 * kn * (overlap**2).sum()


def gas_energy_drift(params: Params, duration: float = 3.0, sample_every: int = 1) -> tuple[float, float]:
    """Elastic frictionless gas: (max relative energy error, wall s of the dynamics alone)."""
    pos, d, v = elastic_gas()
    sim = Simulation(pos, d, v, params=params, name="elastic gas")
    e0 = gas_energy(sim, params.kn)
    worst, wall = 0.0, 0.0
    for _ in range(int(duration / sim.dt / sample_every)):
        t0 = time.perf_counter()
        sim.step(sample_every)
        wall += time.perf_counter() - t0
        worst = max(worst, abs(gas_energy(sim, params.kn) - e0) / e0)
    return worst, wall


def relaxed_heap(criteria: EquilibriumCriteria) -> tuple[float, float, float]:
    """A little heap relaxed under ``criteria``: (max residual force / weight, |floor load - weight| / weight, wall s).

    Static equilibrium has an exact answer -- zero net force, the floor carries
    the whole weight -- so the residuals are the error the thresholds allow."""
    positions, diameters = STABILITY_SCENES["heap"]
    t0 = time.perf_counter()
    sim = Simulation(positions, diameters, floor=Floor(6.0), name="little heap")
    relax(sim, criteria)
    wall = time.perf_counter() - t0
    weight = float(np.sum(sim.masses)) * sim.params.gravity
    force = float(np.max(np.abs(sim.forces))) / weight if sim.n else 0.0
    return force, abs(-sim.floor_force()[1] - weight) / weight, wall


def work_precision(fractions=(1 / 5, 1 / 10, 1 / 20, 1 / 50, 1 / 100), skins=(0.1, 0.2, 0.3, 0.5, 0.8),
                   threshold_scales=(100.0, 10.0, 1.0, 0.1, 0.01)) -> pd.DataFrame:
    """Error against the analytic answer and the wall time it cost, one row per (knob, value, observable)."""
    rows = []
    collision(Params(mu=0.0, gravity=0.0))  # warm-up: compile time is no part of any figure
    zeta = 0.3
    e_exact = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
    for frac in fractions:
        base = Params(damping_ratio=zeta, mu=0.0, kt=0.0, gravity=0.0)
        t_c = _contact_time(base)
        p = base.replace(dt=t_c * frac)
        e, tc, wall = collision(p)
        rows.append({"knob": "dt", "value": t_c * frac, "dt_over_tc": frac, "observable": "restitution",
                     "error": abs(e - e_exact) / e_exact, "wall_s": wall})
        rows.append({"knob": "dt", "value": t_c * frac, "dt_over_tc": frac, "observable": "contact_time",
                     "error": abs(tc - t_c / math.sqrt(1 - zeta**2)) / (t_c / math.sqrt(1 - zeta**2)), "wall_s": wall})
        try:
            ratio, wall = rolling(Params(dt=t_c * frac))
            rows.append({"knob": "dt", "value": t_c * frac, "dt_over_tc": frac, "observable": "rolling_speed",
                         "error": abs(ratio - 2 / 3) / (2 / 3), "wall_s": wall})
        except StabilityError:
            rows.append({"knob": "dt", "value": t_c * frac, "dt_over_tc": frac, "observable": "rolling_speed",
                         "error": np.nan, "wall_s": np.nan})
        drift, wall = gas_energy_drift(Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, dt=t_c * frac))
        rows.append({"knob": "dt", "value": t_c * frac, "dt_over_tc": frac, "observable": "gas_energy",
                     "error": drift, "wall_s": wall})
    for skin in skins:
        p = Params(damping_ratio=0.0, mu=0.0, kt=0.0, gravity=0.0, skin=skin)
        drift, wall = gas_energy_drift(p.replace(dt=_contact_time(p) / 20), duration=3.0, sample_every=20)
        rows.append({"knob": "skin", "value": skin, "dt_over_tc": 1 / 20, "observable": "gas_energy", "error": drift,
                     "wall_s": wall})
    base = EquilibriumCriteria()
    for scale in threshold_scales:
        force, weight, wall = relaxed_heap(base.scaled(scale))
        for obs, err in (("residual_force", force), ("floor_load", weight)):
            rows.append({"knob": "equilibrium_thresholds", "value": scale, "dt_over_tc": np.nan, "observable": obs,
                         "error": err, "wall_s": wall})
    return pd.DataFrame(rows)


# ----------------------------------------------------------------- statistics of what the paper reports
def _settings(dt_safeties, threshold_scales):
    out = [("dt_safety", s, Params(dt_safety=s), DISCHARGE_EQUILIBRIUM) for s in dt_safeties]
    for scale in threshold_scales:
        out.append(("discharge_thresholds", scale, Params(), DISCHARGE_EQUILIBRIUM.scaled(scale)))
    return out


def _mean_ci(values, rng, replicates=500, confidence=0.95):
    values = np.asarray(values, float)
    if values.size < 2:
        return float(values.mean()) if values.size else np.nan, np.nan, np.nan
    boot = rng.choice(values, (replicates, values.size)).mean(1)
    a = 0.5 * (1 - confidence)
    return float(values.mean()), float(np.quantile(boot, a)), float(np.quantile(boot, 1 - a))


def statistical_accuracy(length: float, piles: int, widths, seed: int = 1, dt_safeties=(0.02, 0.04, 0.08, 0.12),
                         threshold_scales=(0.1, 10.0)) -> pd.DataFrame:
    """N(L) and <h>/L at ``widths`` for several dt and discharge thresholds, with 95 % CIs and CPU cost.

    The finest dt_safety is the reference the others are compared with."""
    rows = []
    rng = np.random.default_rng(seed)
    for knob, value, params, eq in _settings(dt_safeties, threshold_scales):
        t0 = time.process_time()
        bank = [deposit(length, seed, params, pile_id=k) for k in range(piles)]
        cpu_deposit = time.process_time() - t0
        n_mean, n_lo, n_hi = _mean_ci([p.n for p in bank], rng)
        rows.append({"knob": knob, "value": value, "observable": "N", "w": np.nan, "mean": n_mean, "lo": n_lo,
                     "hi": n_hi, "cpu_s": cpu_deposit, "dt": params.time_step()})
        for w in widths:
            t0 = time.process_time()
            hs = [discharge(p, w, params, DischargeProtocol(equilibrium=eq, detect_arch=False)).centre_height_over_length
                  for p in bank]
            m, lo, hi = _mean_ci(hs, rng)
            rows.append({"knob": knob, "value": value, "observable": "h_over_L", "w": w, "mean": m, "lo": lo, "hi": hi,
                         "cpu_s": time.process_time() - t0, "dt": params.time_step()})
    return pd.DataFrame(rows)


def critical_width_vs_piles(discharges: pd.DataFrame, banks: pd.DataFrame, fractions=(0.25, 0.5, 1.0),
                            replicates: int = 200, model: str = "gaussian", window: float | None = 1.5,
                            seed: int = 0) -> pd.DataFrame:
    """Bootstrap error of w_c(L) and w_c(inf) with the first n piles of each L, against the CPU they cost."""
    rows = []
    lengths = sorted(discharges["L"].unique())
    for frac in fractions:
        reps_by_length, wc, se, cpu = {}, [], [], 0.0
        for length in lengths:
            d = discharges[discharges["L"] == length]
            ids = np.sort(d["pile_id"].unique())
            keep = ids[: max(2, int(round(frac * ids.size)))]
            sub = d[d["pile_id"].isin(keep)]
            b = banks[(banks["L"] == length) & banks["pile_id"].isin(keep)]
            cpu += float(b["wall_s"].sum() + sub["wall_s"].sum())
            table, reps = statistics.height_statistics(sub, replicates, 0.95, seed)
            t = table.sort_values("w")
            f = fits.fit_peak(t["w"], t["sigma_h_over_L"], t["sigma_se"], model, window)
            centres = fits.bootstrap_centres(t["w"].to_numpy(), reps[float(length)], t["sigma_se"], model, window)
            good = centres[np.isfinite(centres)]
            err = float(np.std(good, ddof=1)) if good.size > 2 else np.nan
            rows.append({"fraction": frac, "piles": keep.size, "L": float(length), "quantity": "w_c(L)",
                         "value": f.centre if f.ok else np.nan, "bootstrap_se": err, "cpu_s": np.nan})
            reps_by_length[float(length)] = centres
            wc.append(f.centre if f.ok else np.nan)
            se.append(err)
        ok = np.isfinite(wc) & np.isfinite(se)
        value = err_inf = np.nan
        if ok.sum() >= 2:
            use = [length for length, good in zip(lengths, ok) if good]
            fit, lo, hi = fits.extrapolate_critical_width(use, np.asarray(wc)[ok], np.asarray(se)[ok],
                                                          {float(k): reps_by_length[float(k)] for k in use})
            value, err_inf = fit.intercept, 0.5 * (hi - lo) / 1.96
        rows.append({"fraction": frac, "piles": np.nan, "L": np.inf, "quantity": "w_c(inf)", "value": value,
                     "bootstrap_se": err_inf, "cpu_s": cpu})
    return pd.DataFrame(rows)


# ----------------------------------------------------------------- stability
def mechanical_energy(sim) -> float:
    """Kinetic + gravitational + normal and tangential spring energy of a scene on the floor."""
    p = sim.params
    x, d, m = sim.positions, sim.diameters, sim.masses
    c = sim.contacts()
    e = sim.kinetic_energy() + p.gravity * float(np.sum(m * x[:, 1]))
    i, j = c["pair_i"], c["pair_j"]
    overlap = 0.5 * (d[i] + d[j]) - np.sqrt(np.sum((x[i] - x[j]) ** 2, axis=1))
    e += 0.5 * p.kn * float(np.sum(overlap**2))
    if sim.floor is not None and c["floor_i"].size:
        fi = c["floor_i"]
        sx = sim.floor.site_x()[c["floor_site"]]
        r = np.sqrt((x[fi, 0] - sx) ** 2 + x[fi, 1] ** 2)
        e += 0.5 * p.kn * float(np.sum((0.5 * d[fi] + 0.5 * sim.floor.grain_diameter - r) ** 2))
    if p.kt > 0:
        e += 0.5 / p.kt * float(np.sum(c["pair_spring"] ** 2) + np.sum(c["floor_spring"] ** 2))
    return e


STABILITY_SCENES = {
    # one light grain dropped into a groove of the floor lattice
    "groove": ([[0.05, 0.53]], [0.95]),
    # a 3-2-1 pyramid of light grains: pairs and floor contacts at once
    "heap": ([[-0.96, 0.53], [0.0, 0.53], [0.96, 0.53], [-0.48, 1.36], [0.48, 1.36], [0.0, 2.19]], [0.95] * 6),
}


def measured_bound(params: Params, scene: str, lo_frac: float = 0.5, hi_frac: float = 3.0, iterations: int = 12) -> float:
    """Largest dt (bisection) at which the scene's mechanical energy does not grow; the explicit-dt refusal is bypassed.

    Near the bound the growth per step is small, so the energy after 10 000
    steps is compared with that after 2 000 (it is conserved or decays when stable)."""
    derived = params.stability_bound()
    positions, diameters = STABILITY_SCENES[scene]

    def stable(dt: float) -> bool:
        sim = Simulation(positions, diameters, params=params.replace(dt=derived * 0.5), floor=Floor(6.0))
        sim.dt = dt  # built with a legal step, then run at the trial one
        try:
            sim.step(2000)
            early = mechanical_energy(sim)
            sim.step(8000)
        except StabilityError:
            return False
        late = mechanical_energy(sim)
        # energies are measured from the floor (y = 0): positive and O(1)
        return bool(np.isfinite(late) and late <= early + 1e-3 * abs(early) + 1e-9)

    lo, hi = derived * lo_frac, derived * hi_frac
    if not stable(lo):
        return float("nan")
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return lo


def stability(kns=(1e3, 1e4, 1e5, 1e6), ratios=(0.75, 1.0)) -> pd.DataFrame:
    rows = []
    for kn in kns:
        for ratio in ratios:
            p = Params(kn=kn, kt=ratio * kn)
            derived = p.stability_bound()
            zeta = 0.3
            pc = p.replace(damping_ratio=zeta, mu=0.0, gravity=0.0)
            e, _, _ = collision(pc)
            e_exact = math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2))
            pile_ok, pile_n, msg = True, 0, ""
            try:
                pile = deposit(15.0, 1, p, DepositionProtocol(min_layers=5, max_layers=10,
                                                             equilibrium=EquilibriumCriteria(max_time=300.0)))
                pile_n = pile.n
                pile_ok = bool(np.all(np.isfinite(pile.grains.to_numpy())))
            except StabilityError as exc:
                pile_ok, msg = False, str(exc)[:120]
            refused = False
            try:
                Simulation([[0.0, 1.0]], [1.0], params=p.replace(dt=1.01 * derived))
            except StabilityError:
                refused = True
            rows.append({
                "kn": kn, "kt_over_kn": ratio, "dt_auto": p.time_step(), "bound_derived": derived,
                "bound_measured_groove": measured_bound(p, "groove"), "bound_measured_heap": measured_bound(p, "heap"),
                "collision_restitution_error": abs(e - e_exact) / e_exact,
                "pile_grains": pile_n, "pile_stable": pile_ok, "above_bound_refused": refused, "note": msg,
            })
    return pd.DataFrame(rows)


# ----------------------------------------------------------------- extreme cases
def extreme_cases(length: float = 15.0, seed: int = 3) -> pd.DataFrame:
    rows = []

    def case(name, expectation, fn):
        try:
            observed, ok = fn()
        except Exception as exc:  # an unexpected exception is a failed case, reported as such
            observed, ok = f"{type(exc).__name__}: {exc}"[:160], False
        rows.append({"case": name, "expectation": expectation, "observed": observed, "pass": bool(ok)})

    small = DepositionProtocol(min_layers=8, max_layers=20)
    pile = deposit(length, seed, protocol=small)
    h0 = discharge(pile, 0.0).centre_height

    def w0():
        r = discharge(pile, 0.0)
        return f"s={r.avalanche_size}, h={r.centre_height:.4f} (bank {h0:.4f})", r.avalanche_size == 0 and abs(r.centre_height - h0) < 1e-6

    def wide():
        r = discharge(pile, length + 1)
        return f"s+sides={r.avalanche_size + r.side_losses} of {pile.n}, h={r.centre_height}", \
            r.avalanche_size + r.side_losses == pile.n and r.centre_height == 0.0

    def narrow():
        r = discharge(pile, 0.9)
        return f"s={r.avalanche_size}", r.avalanche_size == 0

    def short_floor():
        p = deposit(4.0, seed, protocol=small)
        r = discharge(p, 1.0)
        return f"N={p.n}, s={r.avalanche_size}, h={r.centre_height:.3f}", p.n >= 0 and r.stopped_by == "equilibrium"

    def empty():
        p = deposit(0.05, seed, protocol=DepositionProtocol(min_layers=3, max_layers=5))
        r = discharge(p, 0.03)
        return f"N={p.n}, s={r.avalanche_size}, h={r.centre_height}", p.n == 0 and r.avalanche_size == 0

    def frictionless():
        p = deposit(length, seed, Params(mu=0.0), small)
        r = discharge(p, 2.0, Params(mu=0.0))
        return f"N={p.n} (with friction {pile.n}), s={r.avalanche_size}", p.n < pile.n and r.stopped_by == "equilibrium"

    def sticky():
        p = deposit(length, seed, Params(mu=10.0), small)
        r = discharge(p, 2.0, Params(mu=10.0))
        return f"N={p.n} (mu=0.9: {pile.n}), s={r.avalanche_size}", p.n >= pile.n * 0.8 and r.stopped_by == "equilibrium"

    def no_tangential_spring():
        p = deposit(length, seed, Params(kt=0.0), small)
        return f"N={p.n}", p.n < pile.n

    def monodisperse():
        p = deposit(length, seed, Params(diameter_min=1.0, diameter_max=1.0), small)
        return f"N={p.n}, all d=1: {bool(np.all(p.grains['d'] == 1.0))}", bool(np.all(p.grains["d"] == 1.0)) and p.n > 0

    def single():
        sim = Simulation([[0.3, 3.0]], [1.0], floor=Floor(5.0))
        reached, _ = relax(sim, EquilibriumCriteria())
        return f"rests at y={sim.positions[0, 1]:.4f}, floor Fy={sim.floor_force()[1]:.6f}", \
            reached and abs(sim.floor_force()[1] + MASS_D1) < 1e-5

    def overlapped():
        try:
            Simulation([[0.0, 0.6], [0.4, 0.6]], [1.0, 1.0], floor=Floor(5.0), name="overlapped start")
        except StabilityError as exc:
            return f"StabilityError: {str(exc)[:70]}...", "overlapped start" in str(exc)
        return "accepted", False

    def mild_overlap():
        sim = Simulation([[0.0, 0.6], [0.9, 0.6]], [1.0, 1.0], floor=Floor(5.0))
        sim.run(20.0)
        return f"pushed apart to gap {sim.positions[1, 0] - sim.positions[0, 0]:.3f}", \
            sim.positions[1, 0] - sim.positions[0, 0] >= 0.99

    def bad_inputs():
        errors = 0
        for bad in (-1.0, float("nan"), float("inf")):
            for fn in (lambda: discharge(pile, bad), lambda: deposit(bad, 1)):
                try:
                    fn()
                except ValueError:
                    errors += 1
        return f"{errors}/6 ValueError", errors == 6

    case("w = 0", "s = 0 and h unchanged", w0)
    case("w >= L", "every grain leaves, h = 0", wide)
    case("w < d_min (0.9)", "s = 0: no grain fits the gap", narrow)
    case("L = 4 (<= 5)", "a tiny heap, the discharge ends in equilibrium", short_floor)
    case("L = 0.05 (one floor grain)", "an empty pile, handled downstream", empty)
    case("mu = 0", "a smaller pile, nothing fails", frictionless)
    case("mu = 10", "a pile at least as large, nothing fails", sticky)
    case("kt = 0", "no tangential spring: a smaller pile", no_tangential_spring)
    case("monodisperse d = 1", "runs, all diameters 1", monodisperse)
    case("single grain", "rests in a groove, floor carries its weight", single)
    case("heavy initial overlap (0.6 d)", "StabilityError naming the scene", overlapped)
    case("mild initial overlap (0.1 d)", "pushed apart, no error", mild_overlap)
    case("negative / non-finite w, L", "ValueError", bad_inputs)
    return pd.DataFrame(rows)


# ----------------------------------------------------------------- what each scene leaves out
def _explicit_floor_scene(pile, w: float, params: Params):
    """The same scene, springs included, with the floor as ordinary list particles that never
    move (inv_m = inv_I = 0) and damp like a wall (huge mass: m_eff -> m_i): what the lattice
    lookup saves.  The contact law is the same, so only cost and round-off differ."""
    floor = Floor(pile.length, hole_width=w)
    present = floor.present().astype(bool)
    site_x = floor.site_x()[present]
    particle_of_site = np.full(present.size, -1)
    g = pile.grains
    n = pile.n
    particle_of_site[present] = n + np.arange(site_x.size)
    pos = np.vstack([np.column_stack([g["x"], g["y"]]), np.column_stack([site_x, np.zeros_like(site_x)])])
    d = np.concatenate([g["d"], np.full(site_x.size, floor.grain_diameter)])
    dt = restore(pile, params).dt
    # built with a legal step for its tiny floor "grains", then run at the lattice scene's step
    p = params.replace(dt=None, diameter_min=floor.grain_diameter)
    sim = Simulation(pos, d, params=p, floor=None, name="explicit floor")
    sim.dt = dt
    sim._m[n:sim.n] = 1e100  # m_eff = m_i to round-off; 1e300 would overflow floor-floor products
    sim._inv_m[n:sim.n] = 0.0
    sim._inv_i[n:sim.n] = 0.0
    sim._removal_y = -params.removal_depth
    sim._half_length = 0.5 * pile.length
    pc, fc = pile.pair_contacts(), pile.floor_contacts()
    fc = fc[particle_of_site[fc["j"].to_numpy()] >= 0]
    sim.set_springs(np.concatenate([pc["i"], fc["i"]]), np.concatenate([pc["j"], particle_of_site[fc["j"].to_numpy()]]),
                    np.concatenate([pc["spring"], fc["spring"]]), [], [], [])
    return sim


def _timed(fn, repeat: int = 3):
    best = []
    out = None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best.append(time.perf_counter() - t0)
    return out, float(np.median(best))


def leaves_out(pile, w: float = 5.0, steps: int = 20000, length_free_fall: float = 25.0, seeds: int = 4) -> pd.DataFrame:
    """Each skipped piece of work: the wall time with it skipped and done, and whether results agree."""
    rows = []
    params = Params()

    def row(work, how, on, off, result_on, result_off, same, note=""):
        rows.append({"work_skipped": work, "turned_off_by": how, "wall_s_skipping": on, "wall_s_doing_it": off,
                     "saving": 1.0 - on / off if off > 0 else np.nan, "result_skipping": result_on,
                     "result_doing_it": result_off, "agrees": bool(same), "note": note})

    # 1. free fall not simulated: the grain-steps avoided are counted exactly; wall times
    # and N differ between the two also through chaos (different piles), hence several seeds
    ns_on, ns_off, t_on, t_off, skipped, simulated, simulated_full = [], [], 0.0, 0.0, 0.0, 0.0, 0.0
    for k in range(seeds):
        t0 = time.perf_counter()
        a = deposit(length_free_fall, 5, params, pile_id=k)
        t_on += time.perf_counter() - t0
        t0 = time.perf_counter()
        b = deposit(length_free_fall, 5, params, DepositionProtocol(simulate_free_fall=True), pile_id=k)
        t_off += time.perf_counter() - t0
        ns_on.append(a.n)
        ns_off.append(b.n)
        skipped += a.meta["free_fall_steps_skipped"]
        simulated += a.meta["grain_steps"]
        simulated_full += b.meta["grain_steps"]
    diff = abs(np.mean(ns_on) - np.mean(ns_off))
    err = math.sqrt(np.var(ns_on, ddof=1) / seeds + np.var(ns_off, ddof=1) / seeds)
    row("free fall not simulated", "DepositionProtocol(simulate_free_fall=True)", t_on, t_off,
        f"N = {np.mean(ns_on):.1f} ± {np.std(ns_on, ddof=1) / math.sqrt(seeds):.1f}",
        f"N = {np.mean(ns_off):.1f} ± {np.std(ns_off, ddof=1) / math.sqrt(seeds):.1f}", diff <= 3 * err + 1,
        f"L = {length_free_fall:g}, {seeds} piles; {skipped / (skipped + simulated):.0%} of the grain-steps "
        f"skipped ({simulated:.3g} simulated vs {simulated_full:.3g} with the fall); mean N within 3 standard errors")

    # 2. floor by lattice lookup, no floor-floor pairs, fixed grains never integrated.  A flow
    # amplifies round-off chaotically, so the two are compared on the early trajectory (same
    # grains, 1 000 steps) and timed over the whole run.
    def by_id(sim, count):
        keep = sim.ids < count
        order = np.argsort(sim.ids[keep])
        return sim.positions[keep][order]

    def lattice(k):
        sim = restore(pile, params, Floor(pile.length, w))
        sim.step(k)
        return by_id(sim, pile.n)

    def explicit(k):
        sim = _explicit_floor_scene(pile, w, params)
        sim.step(k)
        return by_id(sim, pile.n)

    early_a, early_b = lattice(1000), explicit(1000)
    gap = float(np.max(np.abs(early_a - early_b))) if early_a.shape == early_b.shape else np.inf
    (_, t_on), (_, t_off) = _timed(lambda: lattice(steps)), _timed(lambda: explicit(steps))
    row("floor by lattice lookup (no floor neighbour search, no floor-floor pairs)",
        "floor grains as ordinary list particles with inv_m = 0", t_on, t_off, "trajectory",
        f"max |dx| after 1000 steps = {gap:.1e}", gap < 1e-9,
        f"L = {pile.length:g} pile, w = {w:g}, timed over {steps} steps: the same contact law, round-off apart")

    # 3. no tangential work when mu = 0 (and kt = 0)
    for label, p0 in (("mu = 0", params.replace(mu=0.0)), ("kt = 0", params.replace(kt=0.0))):
        (x_on, t_on) = _timed(lambda p0=p0: _tangential_run(pile, p0, w, steps // 4, force_path=False))
        (x_off, t_off) = _timed(lambda p0=p0: _tangential_run(pile, p0, w, steps // 4, force_path=True))
        same = x_on.shape == x_off.shape and np.array_equal(x_on, x_off)
        row(f"tangential springs when {label}", "the tangential path run anyway (springs stay zero)", t_on, t_off,
            f"{x_on.shape[0]} grains", f"{x_off.shape[0]} grains", same, "bit-identical trajectories")

    # 4. arch detection only where a figure needs it
    (r_on, t_on) = _timed(lambda: discharge(pile, 2.0, params, DischargeProtocol(detect_arch=False)), 1)
    (r_off, t_off) = _timed(lambda: discharge(pile, 2.0, params, DischargeProtocol(detect_arch=True)), 1)
    row("arch detection only for Fig. 1", "DischargeProtocol(detect_arch=True)", t_on, t_off,
        f"s = {r_on.avalanche_size}, h = {r_on.centre_height:.4f}", f"s = {r_off.avalanche_size}, h = {r_off.centre_height:.4f}",
        r_on.avalanche_size == r_off.avalanche_size and r_on.centre_height == r_off.centre_height)

    # 5. removed grains compacted away (compared on the grains still present after 1 000 steps)
    def removal(depth, k):
        sim = restore(pile, params.replace(removal_depth=depth), Floor(pile.length, w))
        sim.step(k)
        above = sim.positions[:, 1] >= -params.removal_depth
        ids = sim.ids[above]
        return ids, sim.positions[above][np.argsort(ids)]

    (ids_a, xa), (ids_b, xb) = removal(params.removal_depth, 1000), removal(1e9, 1000)
    same_ids = np.array_equal(np.sort(ids_a), np.sort(ids_b))
    gap = float(np.max(np.abs(xa - xb))) if same_ids and xa.size else (0.0 if same_ids else np.inf)
    (_, t_on), (_, t_off) = (_timed(lambda: removal(params.removal_depth, steps)), _timed(lambda: removal(1e9, steps)))
    row("removed grains compacted away", "removal_depth = 1e9 (fallen grains kept falling)", t_on, t_off,
        "trajectory", f"same grains, max |dx| after 1000 steps = {gap:.1e}", same_ids and gap < 1e-9,
        f"timed over {steps} steps")

    # 6. stop at equilibrium
    (r_on, t_on) = _timed(lambda: discharge(pile, w, params), 1)
    fixed = dataclasses.replace(DISCHARGE_EQUILIBRIUM, force_tolerance=0.0, kinetic_tolerance=0.0, weight_tolerance=0.0,
                                max_time=r_on.duration * 3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        (r_off, t_off) = _timed(lambda: discharge(pile, w, params, DischargeProtocol(equilibrium=fixed)), 1)
    row("stop at equilibrium", f"a fixed run of 3x the time to equilibrium ({3 * r_on.duration:.0f})", t_on, t_off,
        f"s = {r_on.avalanche_size}, h = {r_on.centre_height:.4f}", f"s = {r_off.avalanche_size}, h = {r_off.centre_height:.4f}",
        r_on.avalanche_size == r_off.avalanche_size and abs(r_on.centre_height - r_off.centre_height) < 1e-3)
    return pd.DataFrame(rows)


def _tangential_run(pile, params: Params, w: float, steps: int, force_path: bool):
    sim = restore(pile, params, Floor(pile.length, w))
    sim._friction = force_path or params.friction
    sim.step(steps)
    return sim.positions
