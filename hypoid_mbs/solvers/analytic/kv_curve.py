"""Dynamic load factor Kv over a pinion speed range from one modal decomposition.

The complex modes are computed once; the mesh force phasors P_h(n_p) of every speed and
harmonic follow from one broadcast (speeds x harmonics x modes), and max_t Fn(t) of each
speed's periodic waveform from :func:`periodic_extrema.extrema` (a vectorized phase grid of
max(64, 16 H) points refined by Newton steps; see that module for the error bound). There is
no Python loop over speeds.

A coarse grid can step over a resonance (50 points from 100 to 12 000 rpm are 243 rpm apart;
the 405 Hz gear-bearing peak is ~60 rpm wide at half power). So the curve is also evaluated
on a grid placed around every resonance the modes predict, n_jh = 60 f_j / (h z_p) for each
elastic complex mode j (damped natural frequency f_j = |lambda_j| / 2 pi, damping ratio
zeta_j) and each excited harmonic h: a half-power width is about 2 zeta_j n_jh, so points
spaced zeta_j n_jh / RESOLUTION over +-WINDOW zeta_j n_jh (the peak of the mesh force, not
of the modal response, sits up to a few zeta off n_jh), then a second, finer grid around each
local maximum found. The curve's maximum and its peaks come from the user's speeds together
with these; the arrays at the user's speeds are unchanged. Every other maximum a report
prints is refined the same way (:func:`refined_samples`): the bearing dynamic factors here,
the DTE per harmonic (:mod:`transmission_error`) and the bearing-force spectra
(:mod:`bearing_spectra`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.signal import find_peaks

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.model.mesh_dynamics import MAX_SPEED_RPM, MeshDynamics, mesh_dynamics
from hypoid_mbs.model.modal import modal_analysis
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.analytic import KvCurve
from hypoid_mbs.solvers.analytic.peaks import find_attributed_peaks
from hypoid_mbs.solvers.analytic.periodic_extrema import extrema
from hypoid_mbs.solvers.analytic.steady_state import bearing_factors, output_phasors

DEFAULT_FROM_RPM = 100.0
DEFAULT_TO_RPM = 12000.0
DEFAULT_POINTS = 2000
WINDOW = 4.0  # half-width of a resonance's refinement grid, in zeta_j n_jh
RESOLUTION = 8  # points per zeta_j n_jh (a quarter of the half-power width 2 zeta n / 16)
UNDAMPED = 1e-9  # a mode's damping ratio below this: undamped (resonance_grid)
FINE = 10  # the second pass: points per coarse spacing either side of a local maximum
# Work limits, checked before the broadcast starts (a 1e7-point curve asked for 2 GiB and
# failed with MemoryError): at most MAX_POINTS speeds (0.75 GiB for 3 harmonics, ~0.1 s per
# 1000 speeds) and MAX_WORK_BYTES of estimated working memory (:func:`working_memory`).
MAX_POINTS = 100_000
MAX_WORK_BYTES = 2**30


def working_memory(speeds: int, harmonics: int, modes: int = 18, outputs: int = 7) -> int:
    """Estimated peak bytes of one curve: the complex broadcast speeds x harmonics x complex
    modes x outputs, plus the extrema's phase grid of max(64, 16 H) points per speed (a few
    float temporaries of it)."""
    return 16 * speeds * harmonics * modes * outputs + 4 * 8 * speeds * max(64, 16 * harmonics)


def speed_range(from_rpm: float = DEFAULT_FROM_RPM, to_rpm: float = DEFAULT_TO_RPM,
                points: int = DEFAULT_POINTS, max_points: int = MAX_POINTS) -> np.ndarray:
    """``points`` equally spaced pinion speeds from ``from_rpm`` to ``to_rpm`` (checked)."""
    for name, v in (("from_rpm", from_rpm), ("to_rpm", to_rpm)):
        if isinstance(v, bool) or not isinstance(v, int | float | np.number) \
                or not math.isfinite(v) or not 0 < v <= MAX_SPEED_RPM:
            raise HypoidInputError(name, v,
                                   f"a finite pinion speed > 0 and <= {MAX_SPEED_RPM:g} rpm")
    if to_rpm <= from_rpm:
        raise HypoidInputError("to_rpm", to_rpm, f"greater than from_rpm = {from_rpm:g} rpm")
    if isinstance(points, bool) or not isinstance(points, int | np.integer) or points < 1:
        raise HypoidInputError("points", points, "a whole number >= 1")
    if points > max_points:
        raise HypoidInputError("points", points,
                               f"at most {max_points} speeds (the curve's working memory "
                               "grows with them: ~7.5 kB per speed for 3 harmonics; pass "
                               "max_points to allow more)")
    return np.linspace(float(from_rpm), float(to_rpm), int(points))


def check_speeds(speeds_rpm) -> np.ndarray:
    """A 1-D, non-empty, finite, positive, strictly increasing array of speeds (rpm)."""
    try:
        n = np.asarray(speeds_rpm, dtype=float)
    except (TypeError, ValueError):
        raise HypoidInputError("speeds_rpm", speeds_rpm, "numbers (rpm)") from None
    if n.ndim != 1 or n.size < 1:
        raise HypoidInputError("speeds_rpm", speeds_rpm, "a 1-D list of at least one speed")
    if not np.all(np.isfinite(n)):
        raise HypoidInputError("speeds_rpm", speeds_rpm, "finite speeds (no NaN or inf)")
    if np.any(n <= 0) or np.any(n > MAX_SPEED_RPM):
        bad = float(n.min()) if np.any(n <= 0) else float(n.max())
        raise HypoidInputError("speeds_rpm", bad,
                               f"pinion speeds > 0 and <= {MAX_SPEED_RPM:g} rpm")
    if np.any(np.diff(n) <= 0):
        i = int(np.flatnonzero(np.diff(n) <= 0)[0])
        raise HypoidInputError("speeds_rpm", f"{n[i]:g} then {n[i + 1]:g}",
                               "strictly increasing speeds")
    return n


def dynamic_load_factor(scenario: Scenario, speeds_rpm=None, *, excitation=None,
                        bearings: bool = True, max_memory_bytes: int = MAX_WORK_BYTES,
                        dynamics: MeshDynamics | None = None, resolve_bearings: bool = True
                        ) -> KvCurve:
    """Kv(n_p) = max_t Fn / F_n_bar over ``speeds_rpm`` (default 100-12 000 rpm, 2000 points).

    Also min Fn (contact loss where < 0), the mesh force harmonics, the bearing dynamic
    factors max|F_b| / |F_b_bar| per member (``bearings=False`` skips them) and the
    attributed resonance peaks. A curve whose estimated working memory
    (:func:`working_memory`) exceeds ``max_memory_bytes`` (default 1 GiB) is refused before
    it starts.

    ``dynamics``: the model already built for this scenario and excitation
    (:func:`~hypoid_mbs.model.mesh_dynamics.mesh_dynamics`; a caller that needs it too, such
    as the operating map, builds it once). ``resolve_bearings=False`` leaves out the speeds
    that resolve the bearing factors' peaks (``resonance_bearing_*`` empty; the factors at
    ``speeds_rpm`` are unchanged): for a caller that reports them on its own grid only.
    """
    n = speed_range() if speeds_rpm is None else check_speeds(speeds_rpm)
    md = mesh_dynamics(scenario, excitation) if dynamics is None else dynamics
    need = working_memory(n.size, md.harmonics.size, md.modes.eigenvalues.size,
                          md.outputs.shape[0] if bearings else 1)
    if need > max_memory_bytes:
        raise HypoidInputError(
            "speeds_rpm", f"{n.size} speeds x {md.harmonics.size} harmonics",
            f"a curve of at most {max_memory_bytes / 2**30:.3g} GiB of working memory; this "
            f"one needs about {need / 2**30:.3g} GiB: fewer speeds (--points) or allow it "
            "with max_memory_bytes")
    P, B = output_phasors(md, n, bearings)
    f_bar = md.model.static_mesh_force
    fn_max, fn_min = extrema(f_bar, P, md.harmonics)
    kv = fn_max / f_bar
    extra_n, extra_kv, extra_min = resonance_samples(md, n, kv)
    bearing_kv = bearing_factors(md, B) if bearings else {}
    bearing_n, extra_bearing = (bearing_samples(md, n, bearing_kv)
                                if bearings and resolve_bearings else (np.empty(0), {}))
    all_n = np.concatenate([n, extra_n])
    order = np.argsort(all_n, kind="stable")
    all_kv = np.concatenate([kv, extra_kv])[order]
    peaks = find_attributed_peaks(md, modal_analysis(md.model), all_n[order], all_kv)
    return KvCurve(
        speeds_rpm=n, kv=kv, fn_max=fn_max, fn_min=fn_min, static_mesh_force=f_bar,
        harmonics=md.harmonics, mesh_force_amplitudes=np.abs(P),
        bearing_kv=bearing_kv, peaks=peaks,
        resonance_speeds_rpm=extra_n, resonance_kv=extra_kv, resonance_fn_min=extra_min,
        resonance_bearing_speeds_rpm=bearing_n, resonance_bearing_kv=extra_bearing,
    )


def resonance_grid(md, lo: float, hi: float) -> tuple[np.ndarray, np.ndarray]:
    """Speeds around every predicted resonance n_jh = 60 f_j / (h z_p) inside [lo, hi]
    (spacing zeta_j n_jh / RESOLUTION over +- WINDOW zeta_j n_jh), and the spacing that
    applies at each of them (rpm)."""
    lam = md.modes.eigenvalues
    upper = lam.imag > 0  # one of each conjugate pair
    f = np.abs(lam[upper]) / (2 * np.pi)
    n_res = 60.0 * f[None, :] / (np.asarray(md.harmonics)[:, None] * md.teeth_pinion)  # (H, j)
    zeta = np.broadcast_to(md.modes.damping_ratios[upper], n_res.shape)
    return resonance_windows(n_res.ravel(), zeta.ravel(), lo, hi)


def resonance_windows(n_res: np.ndarray, zeta: np.ndarray, lo: float, hi: float
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The grids of :func:`resonance_grid` around given resonance speeds ``n_res`` (rpm),
    each of half-power half-width ``zeta`` n_res, inside [lo, hi]: speeds and the spacing at
    each. (Separate so that a model whose modes move with speed can give its own n_res.)"""
    # An undamped mode (no damper acts on it: with a damped mesh, one the mesh does not move)
    # has no finite peak to resolve, and its exact resonance n_jh makes its modal term 0/0.
    damped = zeta > UNDAMPED
    # every (harmonic, mode) window at once, in the order given (resonance_grid: a loop over
    # harmonics, then modes)
    n0 = np.asarray(n_res, dtype=float)[damped]
    z = np.clip(np.asarray(zeta, dtype=float)[damped], 1e-4, 0.5)
    half = WINDOW * z * n0
    inside = ~((n0 + half < lo) | (n0 - half > hi))
    n0, z = n0[inside], z[inside]
    if n0.size == 0:
        return np.empty(0), np.empty(0)
    step = z * n0 / RESOLUTION
    grid = n0[:, None] + step[:, None] * np.arange(-WINDOW * RESOLUTION,
                                                   WINDOW * RESOLUTION + 1)
    keep = (grid >= lo) & (grid <= hi)
    return grid[keep], np.broadcast_to(step[:, None], grid.shape)[keep]


def _kv_at(md, speeds: np.ndarray) -> np.ndarray:
    """Columns Kv and min Fn at ``speeds``."""
    P, _ = output_phasors(md, speeds, False)
    f_bar = md.model.static_mesh_force
    fn_max, fn_min = extrema(f_bar, P, md.harmonics)
    return np.column_stack([fn_max / f_bar, fn_min])


def resonance_samples(md, n: np.ndarray, kv: np.ndarray
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Kv and min Fn at speeds that resolve every resonance peak of Kv between n[0] and
    n[-1] (:func:`refined_samples`). Returns (speeds, Kv, min Fn), sorted, without the
    user's speeds."""
    values = np.column_stack([kv, np.zeros_like(kv)])
    # min Fn is not a maximum to resolve
    out_n, out = refined_samples(md, n, values, lambda x: _kv_at(md, x), [0])
    return out_n, out[:, 0], out[:, 1]


def bearing_samples(md, n: np.ndarray, bearing_kv: dict[str, np.ndarray]
                    ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The members' bearing dynamic factors (``bearing_kv`` their values at ``n``) at speeds
    that resolve each one's resonance peaks (:func:`refined_samples`)."""
    members = list(bearing_kv)

    def factors(speeds: np.ndarray) -> np.ndarray:
        _, B = output_phasors(md, speeds, True)
        return np.column_stack(list(bearing_factors(md, B).values()))

    values = np.column_stack([bearing_kv[m] for m in members])
    out_n, out = refined_samples(md, n, values, factors, list(range(len(members))))
    return out_n, {m: out[:, i] for i, m in enumerate(members)}


def refined_samples(md, n: np.ndarray, values: np.ndarray,
                    evaluate: Callable[[np.ndarray], np.ndarray], maxima: list[int],
                    resonances: tuple[np.ndarray, np.ndarray] | None = None
                    ) -> tuple[np.ndarray, np.ndarray]:
    """A quantity of the steady response (columns of ``values``, its value at the user's
    speeds ``n``; ``evaluate(speeds)`` computes it elsewhere) at speeds that resolve the
    resonance peaks of its columns ``maxima``: :func:`resonance_grid`, then a grid FINE
    times finer around each local maximum of each of those columns in the union with the
    user's speeds. The same speeds for every column (so each column's maximum over ``n`` and
    them is resolved). Returns (speeds, values there), sorted, without the user's speeds.
    Every maximum a report prints (Kv, the DTE per harmonic, the bearing factors) is
    refined so, whatever the user's grid. ``resonances``: (n_res, zeta) to start from
    instead of ``md``'s modes (:func:`resonance_windows`; ``md`` is then not read)."""
    q = values.shape[1]
    lo, hi = float(n[0]), float(n[-1])
    coarse, step = (resonance_grid(md, lo, hi) if resonances is None
                    else resonance_windows(*resonances, lo, hi))
    coarse, first = np.unique(coarse, return_index=True)
    step = step[first]
    if coarse.size == 0 or n.size < 2 and lo == hi:
        return np.empty(0), np.empty((0, q))
    val_c = evaluate(coarse)
    # the spacing around each local maximum: the coarse one there, or the user's grid's
    all_n = np.concatenate([n, coarse])
    all_v = np.concatenate([values, val_c])
    gaps = np.diff(n) if n.size > 1 else np.array([0.0])
    all_step = np.concatenate([np.maximum(np.r_[gaps, gaps[-1]], np.r_[gaps[0], gaps]) / 2,
                               step])
    order = np.argsort(all_n, kind="stable")
    all_n, all_v, all_step = all_n[order], all_v[order], all_step[order]
    fine = []
    for col in maxima:
        # Local maxima standing out by more than round-off: near a mode the mesh does not
        # excite Kv is flat to ~1e-12 and its ripple is no peak. (The reported peaks need a
        # prominence of 1 % of the range, far above this.)
        v = all_v[:, col]
        span = float(np.max(v) - np.min(v))
        tops, _ = find_peaks(v, prominence=1e-4 * span) if span > 0 else ([], None)
        fine += [all_n[i] + all_step[i] * np.linspace(-1.0, 1.0, 2 * FINE + 1) for i in tops]
    fine_n = np.unique(np.concatenate(fine)) if fine else np.empty(0)
    fine_n = fine_n[(fine_n >= lo) & (fine_n <= hi)]
    val_f = evaluate(fine_n) if fine_n.size else np.empty((0, q))
    out_n = np.concatenate([coarse, fine_n])
    out_n, first = np.unique(out_n, return_index=True)
    out_v = np.concatenate([val_c, val_f])[first]
    fresh = ~np.isin(out_n, n)
    return out_n[fresh], out_v[fresh]
