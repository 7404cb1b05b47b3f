"""Tolerance Monte Carlo per accuracy grade: Kv over drawn single pitch deviations.

For each grade B and variant i, the single pitch deviations of every pinion and gear tooth are
drawn with the seed of variant i as a gear of grade B (:mod:`hypoid_mbs.mesh.pitch_errors`:
an eccentricity sinusoid plus closed random single pitch deviations, scaled so that both the
single pitch tolerance f_ptT and the cumulative pitch tolerance F_pT of ISO 17485 hold); the
share of draws within each tolerance is counted from the drawn deviations and reported. The
tooth-pair mesh (:func:`hypoid_mbs.mesh.tooth_pairs.tooth_pair_mesh`) shares the load over the
hunting-tooth cycle of lcm(z_p, z_g) mesh cycles, and the analytic solver takes its LTE with
every sub-mesh (hunting) order.

The hunting cycle is the fundamental period: order m/cycles of the mesh frequency omega_m is
the whole order m of omega_m/cycles, so the analytic solver (whole orders of z_p Omega_p) is
called at the pinion speed n/cycles and returns Kv at n, the maximum taken over the whole
hunting cycle.

The seed of variant i is the same for every grade (common random numbers): the draw scales
linearly with the tolerances, so grade B's deviations are grade 4's times sqrt(2)^(B-4), tooth
for tooth, and the grades differ only by the tolerance, not by the luck of the draw. The
variant seed enters the scenario's ``pitch_error_seed`` (range [0, 2^31)) as seed mod 2^31 in
:func:`variant_scenario`, the one place both this Monte Carlo and a study with
``[tolerance]`` take it from, so the two draw the same deviations for the same variant seed.

**Speeds.** A coarse grid steps over the resonances (12 speeds from 500 to 6000 rpm are 500
rpm apart; a peak is a few tens of rpm wide). The speeds are therefore the user's plus those
the ``kv`` command places around every resonance of the error-free mesh
(:func:`hypoid_mbs.solvers.analytic.kv_curve.resonance_samples`: the modes' predicted
resonances, then a grid FINE times finer around each local maximum), kept within
+-PEAK_BAND of each peak of the error-free curve standing out by 1 % of its range; every
draw is evaluated there. The sub-mesh resonances a draw adds are resolved to that grid.

Kv over a hunting cycle has M = H x cycles orders (1353 for the seed with H = 3). The
per-variant path (:func:`pitch_error_kv`, what a study with ``[tolerance]`` runs per variant)
builds every draw's mesh, modes and phasors at all M orders and takes the maximum from one
inverse FFT of the zero-padded phasors at N = 16 M phases (exact: the same trigonometric
sum); every sampled crest within the grid error bound 1/2 (pi/N)^2 sum h^2 |P_h| of the best
sample (any of them may hold the maximum) is refined by Newton steps on f' = 0, as in
:mod:`hypoid_mbs.solvers.analytic.periodic_extrema`.

The stacked path (:func:`grade_kv`, what :func:`tolerance_monte_carlo` runs) gives the same
Kv to round-off at 40-50 times the rate (bench_tolerance): where a draw's engaged pairs all
carry load, its deflection is a weighted sum of its teeth's position errors, and only the
rotation orders (153 of the seed's 1353) carry energy (:mod:`hypoid_mbs.mesh.hunting_cycle`;
criterion: the coefficients off them below DISCARD_SHARE of sum |c_m|, else the draw is
solved over all orders). The model, the complex modes and the mesh gain G at those orders
are built once per gear set, every draw's load sharing is one weighted sum over phases and
draws, P = c G (the bounds the maximum search prunes with from |c| |G|), and the maximum
comes from the pinion and gear parts' samples (:mod:`hypoid_mbs.studies.hunting_maximum`).

Percentiles P50, P95, P99 of Kv at every speed are set against ISO 10300-1:2023 Method C of
the grade (empirical; it knows only the pitch-line velocity and the grade).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
import scipy.fft as sp_fft
from scipy.signal import find_peaks

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.hunting_cycle import hunting_load_sharing, rotation_orders
from hypoid_mbs.mesh.pitch_errors import within_tolerances
from hypoid_mbs.mesh.tooth_pairs import (
    _tooth_position_errors,
    contact_ratio,
    member_pitch_deviations,
    tooth_pair_mesh,
)
from hypoid_mbs.model.linear_model import linear_model
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.studies import PERCENTILES, GradeKv, ToleranceStudy
from hypoid_mbs.solvers.analytic.kv_curve import check_speeds, dynamic_load_factor
from hypoid_mbs.solvers.analytic.periodic_extrema import derivatives
from hypoid_mbs.solvers.analytic.steady_state import mesh_dynamics, output_phasors
from hypoid_mbs.solvers.empirical import ISO_EDITION, iso_10300_method_c
from hypoid_mbs.studies.hunting_maximum import hunting_maximum, part_moments

DEFAULT_HARMONICS = 3  # LTE harmonics per mesh cycle (x the hunting cycles: sub-mesh orders)
DEFAULT_SAMPLES = 16  # load-sharing samples per mesh cycle
POINTS_PER_ORDER = 16  # FFT phases per order of the hunting cycle (as periodic_extrema)
NEWTON_STEPS = 4
CHUNK_SAMPLES = 2**22  # samples (or complex entries) per chunk of a series' evaluation
CANDIDATES = 2048  # crests refined together (the Newton steps loop over the orders)
STACK_ROWS = 4096  # variant x speed rows whose phasors are held at once
DRAW_CHUNK = 32  # draws whose load sharing over the hunting cycle is held at once
# A draw's LTE coefficients off the rotation orders are FFT round-off where its pairs all
# carry load (measured 5e-13 of sum |c_m| on the seed); above this share it is solved over
# all orders. The dynamic force they would add is <= sum_discarded |c_m| max |G_m|.
DISCARD_SHARE = 1e-10
PITCH_SEED_RANGE = 2**31  # the scenario key pitch_error_seed takes [0, 2^31)
PEAK_BAND = 0.002  # refined speeds kept within +-0.2 % of each error-free peak (its fine grid)
PEAK_PROMINENCE = 0.01  # of the error-free curve's range: the peaks the report attributes


def variant_seeds(seed: int, variants: int) -> tuple[int, ...]:
    return tuple(int(np.random.SeedSequence([seed, i]).generate_state(1)[0])
                 for i in range(variants))


def variant_scenario(s: Scenario, grade: int, seed: int | None, harmonics: int,
                     samples: int, zero: bool = False) -> Scenario:
    """The scenario of one draw: grade B, tooth-pair mesh with H harmonics and ``samples``
    per mesh cycle, pitch deviations drawn from variant seed ``seed`` (None: none; ``zero``:
    drawn with zero tolerances). The one mapping of a variant seed to the draw's seed."""
    tp = dataclasses.replace(
        s.tooth_pairs, harmonics=harmonics, samples_per_cycle=samples,
        pitch_errors="none" if seed is None else "iso17485",
        pitch_error_seed=0 if seed is None else int(seed) % PITCH_SEED_RANGE,
        single_pitch_tolerance_pinion=0.0 if zero else None,
        single_pitch_tolerance_gear=0.0 if zero else None)
    return s.replace(gear_set=dataclasses.replace(s.gear_set, accuracy_grade=grade),
                     tooth_pairs=tp)


def series_maximum(P: np.ndarray, orders: np.ndarray) -> np.ndarray:
    """max over psi of Re sum_m P_m e^{i m psi} for each row of P (S, M), orders 1..M.

    N >= POINTS_PER_ORDER M samples per row (N a fast real-FFT length) from one inverse real
    FFT of the phasors placed at bins 1..M (the same trigonometric sum, exact), rows in
    chunks of at most CHUNK_SAMPLES samples; the sampled crests within the grid's error bound
    of every chunk are then refined together, CANDIDATES at a time."""
    s, m = P.shape
    if not np.array_equal(orders, np.arange(1, m + 1)):
        raise ValueError("orders 1..M expected")
    n = sp_fft.next_fast_len(POINTS_PER_ORDER * m, real=True)
    step = max(1, CHUNK_SAMPLES // n)
    best, rows, cols, values = np.empty(s), [], [], []
    h = orders.astype(float)
    for i in range(0, s, step):
        spec = np.zeros((min(step, s - i), n // 2 + 1), dtype=complex)
        spec[:, 1:m + 1] = P[i:i + step] * (0.5 * n)
        f = sp_fft.irfft(spec, n=n, axis=1)  # f_j = Re sum P_m e^{i m 2 pi j / n}
        top = f.max(axis=1)
        best[i:i + step] = top
        bound = 0.5 * (np.pi / n) ** 2 * (np.abs(P[i:i + step]) @ h**2)
        # crests within the bound of the best sample (few: test those, not whole rows)
        r, c = np.nonzero(f >= (top - bound)[:, None])
        here = f[r, c]
        crest = (here >= f[r, (c - 1) % n]) & (here >= f[r, (c + 1) % n])
        rows.append(r[crest] + i)
        cols.append(c[crest])
        values.append(here[crest])
    rows, cols, values = np.concatenate(rows), np.concatenate(cols), np.concatenate(values)
    for k in range(0, rows.size, CANDIDATES):
        sl = slice(k, k + CANDIDATES)
        values[sl] = _ascend(P[rows[sl]], orders, 2 * np.pi * cols[sl] / n, values[sl],
                             2 * np.pi / n)
    out = best.copy()
    np.maximum.at(out, rows, values)
    return out


def _ascend(P: np.ndarray, orders: np.ndarray, phi: np.ndarray, value: np.ndarray,
            spacing: float) -> np.ndarray:
    """The highest value met by NEWTON_STEPS Newton steps on f' = 0 from each crest (steps
    clipped to a sample spacing)."""
    for _ in range(NEWTON_STEPS):
        g0, g1, g2 = derivatives(P, orders, phi)
        value = np.maximum(value, g0)
        step = np.where(g2 < 0, -g1 / np.where(g2 < 0, g2, -1.0), 0.0)
        phi = phi + np.clip(step, -spacing, spacing)
    return np.maximum(value, derivatives(P, orders, phi)[0])


def pitch_error_kv(s: Scenario, speeds_rpm: np.ndarray) -> tuple[np.ndarray, int]:
    """Kv at ``speeds_rpm`` of the scenario's tooth-pair mesh over its full period (the
    hunting cycle when pitch errors are drawn) and the number of mesh cycles in it: one
    variant, everything built for it (the study's per-variant path)."""
    mesh = tooth_pair_mesh(s)
    n = np.asarray(speeds_rpm, dtype=float)
    if mesh.cycles == 1:
        return dynamic_load_factor(s, n, excitation=mesh.lte_series, bearings=False).kv, 1
    md = mesh_dynamics(s, mesh.lte_series)
    P, _ = output_phasors(md, n / mesh.cycles, bearings=False)
    f_bar = md.model.static_mesh_force
    return 1.0 + series_maximum(P, md.harmonics) / f_bar, mesh.cycles


def mesh_gain(md, speeds_rpm: np.ndarray) -> np.ndarray:
    """G (S, M) with P_h = c_h G_h: the dynamic mesh force per unit LTE coefficient at each
    speed and order, G = z (z T - 1) (z the mesh impedance, T = h^T X_h per unit mesh force;
    :func:`hypoid_mbs.solvers.analytic.steady_state.output_phasors` with c_h factored out).
    It depends on the model, not on the LTE: one for every draw of a gear set. Speeds in
    chunks (the modal broadcast is speeds x orders x modes)."""
    rows = max(1, CHUNK_SAMPLES // (md.harmonics.size * md.modes.eigenvalues.size))
    out = []
    for i in range(0, speeds_rpm.size, rows):
        omega = md.harmonic_omega(speeds_rpm[i:i + rows])
        z = md.mesh_impedance(omega)
        out.append(z * (z * md.modes.transfer(omega, md.residues[:1])[..., 0] - 1.0))
    return np.concatenate(out)


@dataclass(frozen=True)
class _OrderSeries:
    """An excitation on chosen orders (the interface mesh_dynamics reads)."""

    coefficients: np.ndarray
    harmonics: np.ndarray
    mean_stiffness: float


def grade_kv(scenario: Scenario, grade: int, seeds, speeds_rpm: np.ndarray,
             harmonics: int = DEFAULT_HARMONICS, samples: int = DEFAULT_SAMPLES
             ) -> tuple[np.ndarray, int]:
    """Kv (variants, S) of the draws ``seeds`` of one grade, stacked; equals
    :func:`pitch_error_kv` per draw to round-off.

    The model, the error-free pairs' load sharing over the hunting cycle and, for the draws
    whose engaged pairs all carry load, the complex modes and the mesh gain G at the rotation
    orders only (:mod:`hypoid_mbs.mesh.hunting_cycle`) once per gear set; each draw is its
    teeth's position errors, its deflection a weighted sum of them, P = c G and the maximum of
    its pinion and gear parts (:func:`hypoid_mbs.studies.hunting_maximum.hunting_maximum`).
    A draw with a separating pair, or whose discarded orders carry more than DISCARD_SHARE of
    sum |c_m|, is solved over all orders (:func:`_all_orders_kv`)."""
    n = np.asarray(speeds_rpm, dtype=float)
    seeds = list(seeds)
    kv = np.empty((len(seeds), n.size))
    free_scenario = variant_scenario(scenario, grade, None, harmonics, samples)
    model = linear_model(free_scenario)  # does not depend on the tooth-pair settings
    z1, z2 = scenario.gear_set.teeth_pinion, scenario.gear_set.teeth_gear
    cycles = math.lcm(z1, z2)
    draws = [variant_scenario(scenario, grade, sd, harmonics, samples) for sd in seeds]
    fast, c, k_mean = _rotation_order_draws(draws, free_scenario, model, cycles, harmonics,
                                            samples)
    slow = np.setdiff1d(np.arange(len(seeds)), fast)
    if slow.size:
        kv[slow] = _all_orders_kv([draws[i] for i in slow], model, n)
    if fast.size:
        kv[fast] = _rotation_order_kv(draws[fast[0]], c, k_mean, z1, z2, harmonics, n)
    return kv, cycles


def _rotation_order_draws(draws, free_scenario: Scenario, model, cycles: int, harmonics: int,
                          samples: int) -> tuple[np.ndarray, np.ndarray, float]:
    """The draws whose load sharing is linear (indices), their LTE coefficients at the
    hunting cycle's orders 1..H L (rows) and the mean mesh stiffness they share."""
    free = tooth_pair_mesh(free_scenario, model)
    points = cycles * samples
    phase = 2.0 * math.pi * cycles * np.arange(points) / points  # as tooth_pair_mesh samples
    share = hunting_load_sharing(free.pair_set, phase, model.static_mesh_force)
    k_mean = float(np.fft.rfft(share.stiffness)[0].real / points)
    top = harmonics * cycles
    kept = np.zeros(top, dtype=bool)
    kept[np.concatenate(rotation_orders(free_scenario.gear_set.teeth_pinion,
                                        free_scenario.gear_set.teeth_gear, top)) - 1] = True
    fast, rows = [], []
    for i in range(0, len(draws), DRAW_CHUNK):
        errors = [_tooth_position_errors(sc, model.geometry, free.ratios)
                  for sc in draws[i:i + DRAW_CHUNK]]
        delta, loaded = share.deflection(np.array([e[0] for e in errors]),
                                         np.array([e[1] for e in errors]))
        c = 2.0 * (np.fft.rfft(delta, axis=1) / points)[:, 1:top + 1]  # as tooth_pairs._series
        size = np.abs(c)
        ok = loaded & (size[:, ~kept].sum(axis=1) <= DISCARD_SHARE * size.sum(axis=1))
        fast.extend(np.flatnonzero(ok) + i)
        rows.append(c[ok])
    return np.asarray(fast, dtype=int), np.concatenate(rows), k_mean


def _rotation_order_kv(sc: Scenario, c: np.ndarray, k_mean: float, z1: int, z2: int,
                       harmonics: int, n: np.ndarray) -> np.ndarray:
    """Kv (draws, S) of the draws with LTE coefficients c (draws, H L) kept at the rotation
    orders: G once at those orders, then the hunting maximum of each draw's P = c G."""
    cycles = math.lcm(z1, z2)
    pinion, gear = rotation_orders(z1, z2, harmonics * cycles)
    orders = np.concatenate([pinion, gear])
    md = mesh_dynamics(sc, _OrderSeries(c[0, orders - 1], orders, k_mean))
    gain = mesh_gain(md, n / cycles)  # (S, orders)
    # each part's phasors at its own orders 1..K of its period (z1 or z2 mesh cycles): the
    # pinion's are every multiple of L/z1, the gear's every multiple of L/z2 but the pinion's
    gain_a = gain[:, :pinion.size]
    gain_b = np.zeros((n.size, harmonics * z2), dtype=complex)
    gain_b[:, gear // (cycles // z2) - 1] = gain[:, pinion.size:]
    c_a = c[:, pinion - 1]
    c_b = c[:, np.arange(1, harmonics * z2 + 1) * (cycles // z2) - 1]
    # the bounds of each row's series from the factors (a's and b's orders are disjoint)
    moments = part_moments(c_a, gain_a, z1) + part_moments(c_b, gain_b, z2)
    out = np.empty((len(c), n.size))
    per = max(1, STACK_ROWS // n.size)
    # the rows' phasors, written in place (fresh arrays this large cost page faults)
    A = np.empty((per, n.size, gain_a.shape[1]), dtype=complex)
    B = np.empty((per, n.size, gain_b.shape[1]), dtype=complex)
    for j in range(0, len(c), per):
        d = min(per, len(c) - j)
        np.multiply(c_a[j:j + d, None, :], gain_a[None], out=A[:d])
        np.multiply(c_b[j:j + d, None, :], gain_b[None], out=B[:d])
        top = hunting_maximum(A[:d].reshape(d * n.size, -1), B[:d].reshape(d * n.size, -1),
                              z1, z2, moments=moments[j:j + d].reshape(d * n.size, 6))
        out[j:j + d] = 1.0 + top.reshape(d, n.size) / md.model.static_mesh_force
    return out


def _all_orders_kv(draws, model, n: np.ndarray) -> np.ndarray:
    """Kv (draws, S) over all orders of the hunting cycle, each draw's load sharing exact
    (tooth_pair_mesh); the complex modes and G once per mean mesh stiffness (a draw whose
    pairs separate changes it, and gets its own)."""
    kv = np.empty((len(draws), n.size))
    gains: dict[float, tuple] = {}
    groups: dict[float, list] = {}
    for i, sc in enumerate(draws):
        mesh = tooth_pair_mesh(sc, model)
        lte = mesh.lte_series
        if mesh.cycles == 1:
            kv[i] = dynamic_load_factor(sc, n, excitation=lte, bearings=False).kv
            continue
        key = float(lte.mean_stiffness)
        if key not in gains:
            md = mesh_dynamics(sc, lte)
            gains[key] = (md, mesh_gain(md, n / mesh.cycles))
        groups.setdefault(key, []).append((i, np.asarray(lte.coefficients)))
    for key, members in groups.items():
        md, gain = gains[key]
        per = max(1, STACK_ROWS // n.size)  # draws whose phasors are stacked at once
        for j in range(0, len(members), per):
            part = members[j:j + per]
            P = np.concatenate([c[None, :] * gain for _, c in part])
            top = series_maximum(P, md.harmonics).reshape(len(part), n.size)
            kv[[i for i, _ in part]] = 1.0 + top / md.model.static_mesh_force
    return kv


def resolving_speeds(error_free: Scenario, speeds_rpm: np.ndarray) -> np.ndarray:
    """The user's speeds plus the resonance-refined speeds of ``kv`` around every peak of the
    error-free mesh's Kv (within +-PEAK_BAND of each), sorted (module docstring)."""
    n = check_speeds(speeds_rpm)
    curve = dynamic_load_factor(error_free, n, excitation=tooth_pair_mesh(error_free).lte_series,
                                bearings=False)
    extra = curve.resonance_speeds_rpm
    if extra.size == 0:
        return n
    all_n = np.concatenate([n, extra])
    order = np.argsort(all_n, kind="stable")
    all_n, all_kv = all_n[order], np.concatenate([curve.kv, curve.resonance_kv])[order]
    span = float(np.ptp(all_kv))
    tops = find_peaks(all_kv, prominence=PEAK_PROMINENCE * span)[0] if span > 0 else []
    tops = np.union1d(tops, [int(np.argmax(all_kv))]).astype(int)
    near = np.any(np.abs(extra[:, None] - all_n[tops][None, :])
                  <= PEAK_BAND * all_n[tops][None, :], axis=1)
    return np.union1d(n, extra[near])


def draw_shares(scenario: Scenario, grade: int, seeds, harmonics: int,
                samples: int) -> tuple[np.ndarray, np.ndarray]:
    """Share of the draws whose deviations meet f_ptT and F_pT, per member (pinion, gear),
    counted from the drawn deviations themselves."""
    base = variant_scenario(scenario, grade, None, harmonics, samples)
    geometry = linear_model(base).geometry  # the draws differ only by their seed
    ratio = contact_ratio(base, geometry)
    hits = np.zeros((2, 2))
    for sd in seeds:
        members = member_pitch_deviations(variant_scenario(scenario, grade, sd, harmonics,
                                                           samples), geometry, ratio)
        for k, m in enumerate(members):
            hits[:, k] += within_tolerances(m.single_pitch, m.tolerances)
    return hits[0] / len(seeds), hits[1] / len(seeds)


def tolerance_monte_carlo(scenario: Scenario, grades, variants: int, seed: int, speeds_rpm,
                          harmonics: int = DEFAULT_HARMONICS,
                          samples: int = DEFAULT_SAMPLES) -> ToleranceStudy:
    """Kv distribution per accuracy grade over ``variants`` seeded pitch-deviation draws, at
    ``speeds_rpm`` and the speeds that resolve the error-free mesh's resonances."""
    user = check_speeds(speeds_rpm)
    grades = tuple(int(g) for g in grades)
    if not grades:
        raise HypoidInputError("grades", grades, "at least one accuracy grade")
    for g in grades:
        if not 5 <= g <= 11:
            raise HypoidInputError("grades", g, f"ISO 17485 grades 5 to 11 ({ISO_EDITION} "
                                   "Method C needs >= 5)")
    if isinstance(variants, bool) or not isinstance(variants, int) or variants < 1:
        raise HypoidInputError("variants", variants, "a whole number >= 1")
    seeds = variant_seeds(seed, variants)
    # the error-free mesh does not depend on the grade: its resonances set the speeds
    n = resolving_speeds(variant_scenario(scenario, grades[0], None, harmonics, samples), user)
    out, cycles = [], 1
    for g in grades:
        base = variant_scenario(scenario, g, None, harmonics, samples)
        error_free, _ = pitch_error_kv(base, n)
        kv, cycles = grade_kv(scenario, g, seeds, n, harmonics, samples)
        single, cumulative = draw_shares(scenario, g, seeds, harmonics, samples)
        out.append(GradeKv(g, kv, np.percentile(kv, PERCENTILES, axis=0),
                           iso_10300_method_c(base, n).kv, error_free, single, cumulative))
    return ToleranceStudy(scenario.name, n, seeds, cycles, tuple(out), user.size)


def tolerance_report(t: ToleranceStudy) -> str:
    added = t.speeds_rpm.size - t.user_speeds
    lines = [f"Tolerance Monte Carlo of {t.scenario}: {len(t.seeds)} draws per grade, "
             f"hunting cycle {t.cycles} mesh cycles, {t.user_speeds} speeds "
             f"{t.speeds_rpm[0]:g}-{t.speeds_rpm[-1]:g} rpm and {added} more around the "
             "error-free mesh's resonance peaks",
             "  draws: each member's pitch deviations are an eccentricity sinusoid (amplitude "
             "U(0, F_pT/2), random phase) plus closed random single pitch deviations "
             "U(+-f_ptT), scaled to meet both ISO 17485 tolerances of the grade",
             f"{'grade':>5} {'error-free':>10} {'P50':>8} {'P95':>8} {'P99':>8} "
             f"{'ISO C':>7}  {'within f_ptT':>14} {'within F_pT':>14}   (Kv: max over the "
             "speeds; shares: pinion/gear)"]
    for g in t.grades:
        p = np.max(g.percentiles, axis=1)
        c = np.nanmax(g.method_c) if np.any(np.isfinite(g.method_c)) else float("nan")
        shares = [f"{100 * a:.0f}/{100 * b:.0f} %" for a, b in (g.within_single,
                                                              g.within_cumulative)]
        lines.append(f"{g.grade:>5} {np.max(g.error_free):10.4f} {p[0]:8.4f} {p[1]:8.4f} "
                     f"{p[2]:8.4f} {c:7.4f}  {shares[0]:>14} {shares[1]:>14}")
    lines.append(f"  ISO C = {ISO_EDITION} Method C of the grade at the wheel's outer "
                 "pitch-line velocity (empirical)")
    return "\n".join(lines)
