"""Analytic steady response of the 14-DOF model: Kv, each bearing's force, the misalignment.

With gyroscopics the dynamic stiffness depends on the speed twice, through the excitation
frequency and through the spin: D(Omega_p, h) = K - w^2 M + i w (C + Omega_p G1), w = h z_p
Omega_p, so one modal decomposition no longer serves every speed. Method: the spin-free part
by one complex-mode decomposition for all speeds, the gyroscopic part (rank 4: the tilts) by
the Woodbury identity, a stacked 4x4 solve per speed and harmonic (:func:`dof_phasors`;
benchmarks/bench_sixdof.py times it against the 10-DOF curve). Exact up to round-off, no
modal truncation; ``gyroscopic=False`` sets G = 0, to see what the spin changes.

Excitation as in the 10-DOF solver (:mod:`steady_state`): F_h = (k_bar + i w c) c_h h,
P_h = (k_bar + i w c)(h^T X_h - c_h), Kv = max_t Fn / F_n_bar (:func:`periodic_extrema.
extrema`); the DTE D_h = h^T X_h comes from the same phasors (h with its rotational
part). A bearing's phasor is (K_b + i w C_b) d_h, d_h its displacement in its frame.

Peaks between the user's speeds are resolved as on the 10-DOF curve (the shared
:func:`~hypoid_mbs.solvers.analytic.kv_curve.refined_samples`), but the grids start from the
resonances of the spinning model: the speeds where each whirl branch meets each mesh order on
the Campbell diagram (:func:`campbell_crossings`), not the standstill modes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import find_peaks

from hypoid_mbs.model.complex_modes import complex_modes
from hypoid_mbs.model.six_dof_model import MEMBER_LOCAL, TILTS, SixDofModel, excited_model
from hypoid_mbs.model.six_dof_modes import mode_energies
from hypoid_mbs.parameters.layout import Layout
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.six_dof import SixDofCurve, SteadyCycle
from hypoid_mbs.results.transmission_error import TransmissionErrorSpectrum
from hypoid_mbs.solvers.analytic.kv_curve import check_speeds, refined_samples, speed_range
from hypoid_mbs.solvers.analytic.periodic_extrema import extrema, norm_max

RPM = 2.0 * math.pi / 60.0


def dof_phasors(model: SixDofModel, speeds_rpm: np.ndarray, harmonics: np.ndarray,
                coefficients: np.ndarray, gyroscopic: bool = True
                ) -> tuple[np.ndarray, np.ndarray]:
    """X_h (S, H, 14) of every speed and harmonic, and the mesh impedance z (S, H).

    D = D0 + U B U^T: D0 = K - w^2 M + i w C (no spin) is inverted exactly by complex-mode
    superposition (:mod:`hypoid_mbs.model.complex_modes`, one decomposition for all speeds),
    the gyroscopic part B = i w Omega_p G_tt acts on the four tilts only (U selects them), so
    the Woodbury identity leaves a 4x4 solve per speed and harmonic:
    X = X0 - Y B X_t, (I + Y_t B) X_t = X0_t, Y = D0^-1 U, X0 = D0^-1 F (subscript t: the
    tilt rows). Exact up to round-off, like the direct solve it replaces.
    """
    free = model.free
    sub = np.ix_(free, free)
    modes = complex_modes(model.M[sub], model.K[sub], model.C[sub],
                          (model.elastic_omega2, model.elastic_shapes[free]))
    z_p = model.scenario.gear_set.teeth_pinion
    spin = RPM * np.asarray(speeds_rpm, dtype=float)  # (S,) Omega_p
    w = z_p * np.multiply.outer(spin, harmonics)  # (S, H)
    z = model.mesh_stiffness + 1j * w * model.mesh_damping
    tilt = np.flatnonzero(np.isin(free, TILTS)) if gyroscopic else np.empty(0, dtype=int)
    d, l_ = modes.displacement_shapes, modes.force_participation  # (nf, 2m), (2m, nf)
    rec = 1.0 / (1j * w[..., None] - modes.eigenvalues)  # (S, H, 2m) modal receptances
    eta = rec * (z * coefficients)[..., None] * (l_ @ model.mesh_vector[free])  # X0, modal
    if tilt.size:
        # In modal coordinates: X0_t = d_t eta0, Y_t = d_t diag(rec) l U, and the
        # correction -Y B X_t is -diag(rec) l U (B X_t), mapped back with d once.
        g_tt = model.G1[np.ix_(free[tilt], free[tilt])]
        d_t, l_u = d[tilt], l_[:, tilt]  # (4, 2m), (2m, 4)
        y_t = np.einsum("tk,shk,kj->shtj", d_t, rec, l_u, optimize=True)
        b = (1j * w * spin[:, None])[..., None, None] * g_tt  # (S, H, 4, 4)
        x_t = np.linalg.solve(np.eye(tilt.size) + y_t @ b, (eta @ d_t.T)[..., None])
        eta = eta - rec * ((b @ x_t)[..., 0] @ l_u.T)
    x = eta @ d.T  # (S, H, nf)
    X = np.zeros(w.shape + (14,), dtype=complex)
    X[..., free] = x
    return X, z


def six_dof_curve(scenario: Scenario, speeds_rpm=None, *, layout: Layout | None = None,
                  excitation=None, gyroscopic: bool = True, lock_tilts: bool = False,
                  bearings: bool = True, refine_dte: bool = False) -> SixDofCurve:
    """Kv(n_p), the DTE per harmonic, each bearing's dynamic force and the misalignment
    at the mesh over
    ``speeds_rpm`` (default 100-12 000 rpm, 2000 points) on the 14-DOF model of the
    scenario's layout (or ``layout``); ``gyroscopic`` (default on) switches G(Omega);
    ``bearings=False`` leaves the bearing factors and misalignment amplitudes empty (Kv
    only). Kv and the bearing factors are also evaluated at the speeds that resolve their
    peaks between the user's speeds, as the 10-DOF curve's (:func:`refined_samples`, started
    from the Campbell crossings :func:`campbell_crossings`); ``refine_dte`` does the same
    for the DTE."""
    n = speed_range() if speeds_rpm is None else check_speeds(speeds_rpm)
    model, exc = excited_model(scenario, layout, excitation=excitation, lock_tilts=lock_tilts)
    harmonics = np.asarray(exc.harmonics)
    coeffs = np.asarray(exc.coefficients, dtype=complex)
    X, z = dof_phasors(model, n, harmonics, coeffs, gyroscopic)
    # Kv, the bearing factors and the DTE are refined one by one (each around its own peaks,
    # as the 10-DOF curve does) from the same crossings, so the coarse grids coincide: their
    # phasors are solved once (_PhasorCache).
    cache = _PhasorCache(model, harmonics, coeffs, gyroscopic)
    crossings = campbell_crossings(model, harmonics, gyroscopic)
    D = X @ model.mesh_vector  # DTE phasors h^T X_h, from the same solve as Kv
    z_p = model.scenario.gear_set.teeth_pinion
    f_bar = model.static_mesh_force
    fn_max, fn_min = _mesh_force_extrema(model, X, z, coeffs, harmonics)
    kv_n, kv_extra = refined_samples(
        None, n, np.column_stack([fn_max / f_bar, fn_min]),
        lambda x: np.column_stack(_mesh_force_extrema(model, *cache(x), coeffs, harmonics))
        / [f_bar, 1.0], [0], crossings)  # min Fn is not a maximum to resolve
    refined = _refined_dte(model, n, D, cache, crossings) if refine_dte else {}
    P = z * (D - coeffs)
    static = model.static_bearing_forces()
    phasors = _bearing_phasors(model, X, n, harmonics) if bearings else {}
    factors = _bearing_factors(static, phasors, harmonics)
    names = list(factors)
    bearing_n, bearing_extra = refined_samples(
        None, n, np.column_stack([factors[b] for b in names]),
        lambda x: np.column_stack(list(_bearing_factors(
            static, _bearing_phasors(model, cache(x)[0], x, harmonics), harmonics).values())),
        list(range(len(names))), crossings) if names else (np.empty(0), np.empty((0, 0)))
    n_all = np.concatenate([n, kv_n])
    peak = float(n_all[int(np.argmax(np.concatenate([fn_max / f_bar, kv_extra[:, 0]])))])
    cycle = SteadyCycle(peak, int(z_p), harmonics, model.static_state,
                        dof_phasors(model, np.array([peak]), harmonics, coeffs, gyroscopic)[0][0])
    A = X @ model.misalignment_outputs.T  # (S, H, 4)
    amp = np.empty((n.size, 4) if bearings else (0, 4))
    for j in range(4 if bearings else 0):
        hi, lo = extrema(0.0, A[..., j], harmonics)
        amp[:, j] = np.maximum(hi, -lo)
    return SixDofCurve(
        speeds_rpm=n, gyroscopic=gyroscopic, harmonics=harmonics, static_mesh_force=f_bar,
        kv=fn_max / f_bar, fn_max=fn_max, fn_min=fn_min, mesh_force_phasors=P,
        static_bearing_forces=static, bearing_phasors=phasors, bearing_kv=factors,
        static_misalignment=model.static_misalignment(), misalignment_phasors=A,
        misalignment_amplitude=amp, dte=TransmissionErrorSpectrum(
            speeds_rpm=n, harmonics=harmonics, phasors=D, lte_coefficients=coeffs,
            lambda_g=float(model.geometry.lambda_g), teeth_pinion=int(z_p), **refined),
        resonance_speeds_rpm=kv_n, resonance_kv=kv_extra[:, 0],
        resonance_fn_min=kv_extra[:, 1], resonance_bearing_speeds_rpm=bearing_n,
        resonance_bearing_kv={b: bearing_extra[:, i] for i, b in enumerate(names)},
        cycle_at_kv_max=cycle)


def _mesh_force_extrema(model: SixDofModel, X: np.ndarray, z: np.ndarray,
                        coefficients: np.ndarray, harmonics: np.ndarray
                        ) -> tuple[np.ndarray, np.ndarray]:
    """max_t and min_t Fn of each speed: P_h = z_h (h^T X_h - c_h) about F_n_bar."""
    P = z * (X @ model.mesh_vector - coefficients)
    return extrema(model.static_mesh_force, P, harmonics)


def _bearing_phasors(model: SixDofModel, X: np.ndarray, speeds: np.ndarray,
                     harmonics: np.ndarray) -> dict[str, np.ndarray]:
    """Each bearing's force phasors (S, H, 6) on the housing, (K_b + i w C_b) d_h."""
    w = model.scenario.gear_set.teeth_pinion * RPM * np.multiply.outer(speeds, harmonics)
    out = {}
    for name, d in model.bearing_outputs.items():
        disp = X @ d.T  # (S, H, 6)
        out[name] = disp @ model.bearing_stiffness[name].T \
            + 1j * w[..., None] * (disp @ model.bearing_damping[name].T)
    return out


def _bearing_factors(static: dict[str, np.ndarray], phasors: dict[str, np.ndarray],
                     harmonics: np.ndarray) -> dict[str, np.ndarray]:
    """max_t |F(t)| / |F_bar| of each bearing's force (t, r, a)."""
    return {name: norm_max(static[name][:3], B[..., :3], harmonics)
            / np.linalg.norm(static[name][:3]) for name, B in phasors.items()}


class _PhasorCache:
    """dof_phasors of a model at given speeds, each speed array solved once (the refinement
    of Kv, the bearing factors and the DTE evaluates the same crossing grid)."""

    def __init__(self, model: SixDofModel, harmonics: np.ndarray, coefficients: np.ndarray,
                 gyroscopic: bool):
        self._args = (model, harmonics, coefficients, gyroscopic)
        self._done: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def __call__(self, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        key = np.asarray(speeds, dtype=float).tobytes()
        if key not in self._done:
            model, harmonics, coefficients, gyroscopic = self._args
            self._done[key] = dof_phasors(model, speeds, harmonics, coefficients, gyroscopic)
        return self._done[key]


def _refined_dte(model: SixDofModel, n: np.ndarray, D: np.ndarray, cache: _PhasorCache,
                 crossings: tuple[np.ndarray, np.ndarray]) -> dict:
    """The DTE at speeds that resolve each harmonic's peaks between the speeds ``n`` (D its
    phasors there), as the 10-DOF DTE (:func:`refined_samples` on |D_h|, from the Campbell
    crossings). Returns the :class:`TransmissionErrorSpectrum` fields of those samples."""
    h = D.shape[1]

    def columns(speeds: np.ndarray) -> np.ndarray:  # |D_h|, Re D_h, Im D_h
        d = cache(speeds)[0] @ model.mesh_vector
        return np.concatenate([np.abs(d), d.real, d.imag], axis=1)

    values = np.concatenate([np.abs(D), D.real, D.imag], axis=1)
    extra_n, extra = refined_samples(None, n, values, columns, list(range(h)), crossings)
    return {"resonance_speeds_rpm": extra_n,
            "resonance_phasors": extra[:, h:2 * h] + 1j * extra[:, 2 * h:]}


# Relative change of a crossing speed that ends its iteration: far below the grids' spacing
# (zeta n / RESOLUTION ~ 1e-3 n), whose finer pass then finds the peak itself; without spin
# the first step is exact.
CROSSING_TOLERANCE = 1e-7
CROSSING_ITERATIONS = 60
SLOPE_STEP = 1e-4  # relative speed step of the branch slope's difference


def spinning_eigenvalues(model: SixDofModel, speeds_rpm, gyroscopic: bool = True
                         ) -> np.ndarray:
    """(S, m) the damped elastic eigenvalues lambda_j (Im > 0, ascending |lambda|; NaN where a
    mode is overdamped) of M q'' + (C + Omega_p G1) q' + K q = 0 at each pinion speed.

    On the mass-normalised undamped elastic modes Phi (K Phi = M Phi Lambda), in first-order
    form [[0, I], [-Lambda, -Phi^T (C + Omega_p G1) Phi]]: exact, because K, C and G1 all
    annihilate the rigid-body mode from both sides (a rigid rotation stretches no shaft or
    mesh, and G1 acts on psi = theta a as -I_p [a]x a = 0). One batched eigvals for all
    speeds."""
    phi = model.elastic_shapes[model.free]
    sub = np.ix_(model.free, model.free)
    ce, ge = phi.T @ model.C[sub] @ phi, phi.T @ model.G1[sub] @ phi
    m = phi.shape[1]
    spin = RPM * np.atleast_1d(np.asarray(speeds_rpm, dtype=float)) * float(gyroscopic)
    A = np.zeros((spin.size, 2 * m, 2 * m))
    A[:, :m, m:] = np.eye(m)
    A[:, m:, :m] = -np.diag(model.elastic_omega2)
    A[:, m:, m:] = -(ce + spin[:, None, None] * ge)
    lam = np.linalg.eigvals(A)
    key = np.where(lam.imag > 0, np.abs(lam), np.inf)
    lam = np.take_along_axis(lam, np.argsort(key, axis=1), axis=1)[:, :m]
    return np.where(lam.imag > 0, lam, np.nan)


def campbell_crossings(model: SixDofModel, harmonics: np.ndarray, gyroscopic: bool = True
                       ) -> tuple[np.ndarray, np.ndarray]:
    """Every resonance speed of the spinning model and its relative half-power half-width:
    (n_jh, zeta_jh) of each elastic branch j and mesh harmonic h (flat arrays), what
    :func:`~hypoid_mbs.solvers.analytic.kv_curve.refined_samples` starts its grids from.

    With gyroscopics the poles move with the speed, lambda_j = lambda_j(n), so the response
    term r / (i w - lambda_j(n)), w = h z_p 2 pi n / 60 = beta n, peaks where the order line
    meets the branch on the Campbell diagram, beta n = |lambda_j(n)| (not at the standstill
    resonance 60 f_j(0) / (h z_p)). Solved by the fixed point n <- |lambda_j(n)| / beta from
    the standstill resonance: it contracts by s = |lambda_j|'(n) / beta per step, the
    branch's slope over the order line's (a whirl frequency rises with the spin at most
    I_p / I_d <= 2 times the member's spin, the order line h z_p times the pinion's, so
    |s| <= 2 / z_p). Width: with |lambda_j(n)| ~ beta n_jh (1 + s (n / n_jh - 1)) near the
    crossing, |i w - lambda_j|^2 = (zeta beta n_jh)^2 + (beta (1 - s) (n - n_jh))^2, half
    power at |n - n_jh| = zeta n_jh / |1 - s|: the standstill zeta n_jh (1 - s = 1 without
    spin) widened for a forward whirl, narrowed for a backward one. s by a difference of
    relative step SLOPE_STEP. Branch j is the j-th |lambda| at each speed
    (continuous in n even where branches cross)."""
    z_p = model.scenario.gear_set.teeth_pinion
    beta = (2 * np.pi / 60.0) * z_p * np.asarray(harmonics, dtype=float)[:, None]  # (H, 1)
    lam0 = spinning_eigenvalues(model, [0.0], gyroscopic)[0]
    m = lam0.size
    branch = np.broadcast_to(np.arange(m), (beta.size, m)).ravel()
    rate = np.broadcast_to(beta, (beta.size, m)).ravel()
    n = (np.abs(lam0)[None, :] / beta).ravel()
    ok = np.isfinite(n)
    n, branch, rate = n[ok], branch[ok], rate[ok]

    if not gyroscopic or not np.any(model.G1[np.ix_(model.free, model.free)]):
        # no spin acts (switched off, or the tilts it acts on are locked): the poles stand
        lam = lam0[branch]
        zeta = -lam.real / np.abs(lam)
        return n, zeta

    def branch_at(speeds: np.ndarray) -> np.ndarray:  # lambda of each crossing's branch
        return spinning_eigenvalues(model, speeds, gyroscopic)[np.arange(speeds.size), branch]

    for _ in range(CROSSING_ITERATIONS):
        lam = branch_at(n)
        new = np.abs(lam) / rate
        done = np.all(np.abs(new - n) <= CROSSING_TOLERANCE * n)
        n, at = new, n
        if done:
            break
    # the slope by a one-sided difference at the last iterate (within the tolerance of n)
    slope = (np.abs(branch_at(at * (1 + SLOPE_STEP))) - np.abs(lam)) / (SLOPE_STEP * at) / rate
    zeta = -lam.real / np.abs(lam) / np.abs(1.0 - slope)
    keep = np.isfinite(n) & np.isfinite(zeta)
    return n[keep], zeta[keep]


def whirl_frequencies(model: SixDofModel, speeds_rpm, gyroscopic: bool = True) -> np.ndarray:
    """Undamped natural frequencies (Hz) of the elastic modes at each pinion speed, (S, m)
    ascending: the eigenvalues i w of M q'' + Omega_p G1 q' + K q = 0 (first-order form) on
    the free DOFs, without the rigid-body pair (w = 0). With gyroscopics a tilt pair splits
    into a forward (rising with speed) and a backward (falling) whirl: the Campbell diagram."""
    free = model.free
    sub = np.ix_(free, free)
    M, K, G1 = model.M[sub], model.K[sub], model.G1[sub]
    m = free.size
    Minv_K, Minv_G = np.linalg.solve(M, K), np.linalg.solve(M, G1)
    out = []
    for n in np.atleast_1d(np.asarray(speeds_rpm, dtype=float)):
        g = Minv_G * (RPM * n if gyroscopic else 0.0)
        A = np.block([[np.zeros((m, m)), np.eye(m)], [-Minv_K, -g]])
        lam = np.linalg.eigvals(A)
        w = np.sort(np.abs(lam.imag[lam.imag > 0]))
        out.append(w[-(m - 1):] if w.size >= m - 1 else np.pad(w, (m - 1 - w.size, 0)))
    return np.array(out) / (2 * np.pi)


def whirl_scores(model: SixDofModel, speed_rpm: float) -> tuple[np.ndarray, np.ndarray]:
    """Undamped frequencies (Hz, ascending, as :func:`whirl_frequencies`) at ``speed_rpm``
    and each mode's whirl score in [-1, 1]: > 0 forward (the tilts turn with the spin), < 0
    backward, +-1 a circular whirl, 0 a planar tilt (or none).

    For a mode e^{i w t} v the tilt of member m is psi(t) = Re(v e^{i w t}) (psi_perp =
    phi_t t + phi_r r); it turns about a at the rate sign of a . (psi x psi') = -w a . (Re v x
    Im v). The score sums this over both members weighted as the gyroscopic moments weigh
    them, I_p times the member's spin ratio, normalised by sum I_p ratio |psi|^2 / 2: so by
    first-order perturbation of K - w^2 M + i w Omega G1 its sign is that of dw/dOmega, a
    forward whirl stiffens with speed and a backward one softens (the test checks it)."""
    free = model.free
    sub = np.ix_(free, free)
    M, K, G1 = model.M[sub], model.K[sub], model.G1[sub]
    m = free.size
    g = np.linalg.solve(M, G1) * (RPM * speed_rpm)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-np.linalg.solve(M, K), -g]])
    lam, vec = np.linalg.eig(A)
    up = np.flatnonzero(lam.imag > 0)
    up = up[np.argsort(lam.imag[up])][-(m - 1):]
    geo = model.geometry
    ratio = {"pinion": 1.0, "gear": geo.lambda_p / geo.lambda_g}
    scores = np.zeros(up.size)
    for k, j in enumerate(up):
        v = np.zeros(14, dtype=complex)
        v[free] = vec[:m, j]
        score = weight = 0.0
        for member, frame in (("pinion", geo.pinion), ("gear", geo.gear)):
            w_m = model.bodies[member].polar_inertia * ratio[member]
            t_dof, r_dof = MEMBER_LOCAL[member][3:5]
            psi = v[t_dof] * frame.tangential + v[r_dof] * frame.radial
            score += w_m * 2.0 * float(-(frame.axis @ np.cross(psi.real, psi.imag)))
            weight += w_m * float(np.real(np.conj(psi) @ psi))
        scores[k] = score / weight if weight > 0 else 0.0
    return lam.imag[up] / (2 * np.pi), scores


@dataclass(frozen=True)
class AttributedPeak:
    """A Kv peak of the 14-DOF curve and the resonance n_jh = 60 f_j / (h z_p) nearest it."""

    speed_rpm: float
    kv: float
    mode: int  # 1-based, ascending frequency
    harmonic: int
    frequency_hz: float  # f_j at the peak speed (gyroscopics included)
    resonance_rpm: float
    label: str  # the mode's energy label (model.six_dof_modes)


PEAK_PROMINENCE = 0.01  # of the curve's range: smaller bumps are not reported


def attributed_peaks(model: SixDofModel, curve: SixDofCurve) -> list[AttributedPeak]:
    """The curve's peaks (prominence PEAK_PROMINENCE of its range), each with the mode and
    mesh harmonic whose resonance speed (frequencies at that speed, with the curve's
    gyroscopic switch) lies nearest; found on the resolved curve (its resonance samples
    included, :meth:`SixDofCurve.resolved`)."""
    n, kv, _ = curve.resolved()
    span = float(kv.max() - kv.min())
    if span <= 0:
        return []
    tops, _ = find_peaks(kv, prominence=PEAK_PROMINENCE * span)
    labels = [e.label for e in mode_energies(model)]
    z_p = model.scenario.gear_set.teeth_pinion
    out = []
    for i in tops:
        f = whirl_frequencies(model, [n[i]], curve.gyroscopic)[0]
        res = 60.0 * np.divide.outer(f, curve.harmonics * z_p)  # (m, H)
        j, h = np.unravel_index(int(np.argmin(np.abs(res / n[i] - 1))), res.shape)
        out.append(AttributedPeak(float(n[i]), float(kv[i]), int(j) + 1,
                                  int(curve.harmonics[h]), float(f[j]), float(res[j, h]),
                                  labels[j]))
    return out
