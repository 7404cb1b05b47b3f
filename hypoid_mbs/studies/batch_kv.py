"""Kv curves of many variants at once: the linear algebra stacked over variants.

The per-variant path (:func:`hypoid_mbs.solvers.analytic.kv_curve.dynamic_load_factor`)
builds one model, one eigenproblem and one Kv curve in Python per variant (~3.5 ms without
bearing factors, ~10 ms with them). Here B variants go through each step as one stacked
array operation:

1. M, K = Ks + k_bar h h^T, C = Cs + c h h^T as (B, 10, 10) arrays, assembled exactly as
   :func:`hypoid_mbs.model.linear_model.structural_matrices` (a test compares them);
2. the elastic undamped modes as the single model finds them: the rigid-body mode from the
   kinematics (:func:`~hypoid_mbs.model.linear_model.chain_rotation`), the eigenproblem on
   its M-orthogonal complement (:func:`~hypoid_mbs.model.elastic_modes.elastic_subspace`,
   stacked) and the same bound on the frequency span (a variant beyond it sends the batch
   to the per-variant path, which refuses it naming its keys); a variant with
   ``damping.model = "modal"`` then gets the modal damping matrix of those modes and no mesh
   damper (:func:`modal_damping`), as :func:`~hypoid_mbs.model.linear_model.linear_model`;
3. complex modes of the elastic reduced first-order system by a stacked ``eig`` of
   A = [[0, I], [-Lambda, -Phi_e^T C Phi_e]]; mesh residues r_k = (h . d_k)(l_k . h);
4. the mesh receptance g(Omega) = sum_k r_k / (i Omega - lambda_k) on all speeds x harmonics
   of a variant in real arithmetic (:func:`_receptance`), P_h = z c_h (z g - 1),
   z = k_bar + i Omega c_mesh;
5. the exact max/min of every speed's waveform by one call of
   :func:`~hypoid_mbs.solvers.analytic.periodic_extrema.extrema` over all B x S series
   (its certified fast path takes nearly all of them);
6. the peaks of each curve (:func:`~hypoid_mbs.solvers.analytic.peaks.peak_indices`), by
   descending Kv (their attribution to a mode is not made here);
7. with ``bearings``: each member's largest bearing dynamic factor max_t |F_b(t)| / |F_b_bar|
   over the speeds (what a study reports), as
   :func:`~hypoid_mbs.solvers.analytic.steady_state.bearing_factors` gives it per speed:
   the support translations' receptances from the same complex modes (residues
   (e_j . d_k)(l_k . h), in the same real-arithmetic product as the mesh row), bearing
   phasors B_h = (k_b + i Omega c_b) z c_h x_h, F_b_bar = k_b X_bar, and the exact maximum
   of the vector norm by :func:`~hypoid_mbs.solvers.analytic.periodic_extrema.norm_max`
   on the speeds that can hold the largest one
   (:func:`~hypoid_mbs.solvers.analytic.periodic_extrema.largest_norm`: a bound leaves out
   nearly all others, ~0.2 % of a study's speeds are refined).

Geometry is computed once per distinct gear set and process (a Dask worker keeps it between
batches). About 1 ms per variant on one core for 1000 speeds and 3 harmonics (see the README's
throughput table); half of it the extrema; the bearing factors add the six support rows to
the receptance product and the vector-norm extrema of two members, about as much again
(benchmarks/bench_study_bearings.py measures it against the per-variant path, ~10x). A
Fourier LTE only (amplitudes, phases).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hypoid_mbs.geometry.hypoid import hypoid_geometry
from hypoid_mbs.mesh.excitation import mesh_excitation
from hypoid_mbs.model.damping import modal_damping_matrix
from hypoid_mbs.model.elastic_modes import elastic_subspace, resolvable_span
from hypoid_mbs.model.linear_model import (
    GEAR_TRANSLATIONS,
    PINION_TRANSLATIONS,
    TG,
    TL,
    TM,
    TP,
    chain_rotation,
)
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.analytic import MEMBERS
from hypoid_mbs.solvers.analytic.peaks import peak_indices
from hypoid_mbs.solvers.analytic.periodic_extrema import extrema, largest_norm

RPM = 2.0 * math.pi / 60.0
RECEPTANCE_CHUNK = 1  # variants per receptance step (its 2m x S H arrays stay in cache)
SUPPORT_DOFS = PINION_TRANSLATIONS + GEAR_TRANSLATIONS  # the bearings' rows, 3 per member


@dataclass(frozen=True)
class BatchKv:
    """Kv curves of B variants on one speed grid."""

    speeds_rpm: np.ndarray  # (S,)
    kv: np.ndarray  # (B, S)
    fn_min: np.ndarray  # (B, S) N
    static_mesh_force: np.ndarray  # (B,)
    frequencies_hz: np.ndarray  # (B, m) elastic undamped modes, ascending
    peaks: tuple[tuple[tuple[float, float], ...], ...]  # per variant (speed_rpm, kv) by -kv
    # member -> (B,) the largest bearing factor max_t |F_b| / |F_b_bar| over the speeds
    # (empty unless asked for: ``bearings``)
    bearing_kv: dict[str, np.ndarray] = field(default_factory=dict)


def batchable(scenario: Scenario) -> bool:
    return scenario.excitation.lte_table_csv is None


_GEOMETRY: dict = {}  # gear set -> (h, lambda_p, lambda_g); lives as long as the process
_GEOMETRY_LIMIT = 256  # distinct gear sets kept (a study varying the geometry recomputes)


def _mesh_geometry(scenario: Scenario) -> tuple[np.ndarray, float, float]:
    """Mesh vector h and the lever arms lambda_p, lambda_g of the scenario's gear set. They
    depend on the gear set only, so a study's variants (and its later batches in the same
    worker) share one ISO 23509 geometry solve (~9 ms) per distinct gear set."""
    key = scenario.gear_set
    geo = _GEOMETRY.get(key)
    if geo is None:
        x = hypoid_geometry(scenario)
        geo = (np.asarray(x.mesh_vector, dtype=float), float(x.lambda_p), float(x.lambda_g))
        if len(_GEOMETRY) >= _GEOMETRY_LIMIT:
            _GEOMETRY.clear()
        _GEOMETRY[key] = geo
    return geo


def _parameters(scenarios: list[Scenario]) -> dict[str, np.ndarray]:
    def col(f):
        return np.array([f(s) for s in scenarios], dtype=float)
    g = [_mesh_geometry(s) for s in scenarios]
    return {
        "kp": np.array([s.stiffness.support_pinion for s in scenarios]),
        "kg": np.array([s.stiffness.support_gear for s in scenarios]),
        "kin": col(lambda s: s.stiffness.input_shaft),
        "kout": col(lambda s: s.stiffness.output_shaft),
        "kbar": col(lambda s: s.stiffness.mesh_mean),
        "mp": col(lambda s: s.mass.pinion_mass), "mg": col(lambda s: s.mass.gear_mass),
        "Ip": col(lambda s: s.mass.pinion_inertia), "Ig": col(lambda s: s.mass.gear_inertia),
        "Im": col(lambda s: s.mass.input_inertia), "IL": col(lambda s: s.mass.output_inertia),
        "zm": col(lambda s: s.damping.mesh_ratio), "zs": col(lambda s: s.damping.support_ratio),
        "zh": col(lambda s: s.damping.shaft_ratio), "TL": col(lambda s: s.load.load_torque),
        "zp": col(lambda s: s.gear_set.teeth_pinion),
        "h": np.array([x[0] for x in g]),
        "lp": np.array([x[1] for x in g]), "lg": np.array([x[2] for x in g]),
    }


def _spring(K: np.ndarray, i: int, j: int, k: np.ndarray) -> None:
    K[:, i, i] += k
    K[:, j, j] += k
    K[:, i, j] -= k
    K[:, j, i] -= k


def supports(p: dict[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Bearing stiffness k_b and damper c_b = 2 zeta_s sqrt(k_b m) (B, 6) of the support
    translations SUPPORT_DOFS (pinion x, y, z, gear x, y, z), as
    :func:`~hypoid_mbs.model.linear_model.structural_matrices` grounds them."""
    k_b = np.concatenate([p["kp"], p["kg"]], axis=1)
    mass = np.repeat(np.stack([p["mp"], p["mg"]], axis=1), 3, axis=1)
    return k_b, 2 * p["zs"][:, None] * np.sqrt(k_b * mass)


def batch_matrices(p: dict[str, np.ndarray]):
    """M, K, C (B, 10, 10), mesh damping c (B,) and equivalent mesh mass m_e (B,)."""
    b = p["kbar"].size
    m_diag = np.stack([p["Im"], p["Ip"], p["mp"], p["mp"], p["mp"], p["Ig"], p["mg"], p["mg"],
                       p["mg"], p["IL"]], axis=1)
    M = np.zeros((b, 10, 10))
    M[:, np.arange(10), np.arange(10)] = m_diag
    Ks, Cs = np.zeros((b, 10, 10)), np.zeros((b, 10, 10))
    for (i, j), k, j1, j2 in (((TM, TP), p["kin"], p["Im"], p["Ip"]),
                              ((TG, TL), p["kout"], p["Ig"], p["IL"])):
        _spring(Ks, i, j, k)
        _spring(Cs, i, j, 2 * p["zh"] * np.sqrt(k * j1 * j2 / (j1 + j2)))
    k_b, c_b = supports(p)
    Ks[:, SUPPORT_DOFS, SUPPORT_DOFS] += k_b
    Cs[:, SUPPORT_DOFS, SUPPORT_DOFS] += c_b
    h = p["h"]
    hh = h[:, :, None] * h[:, None, :]
    m_e = 1.0 / (p["lp"] ** 2 / p["Ip"] + p["lg"] ** 2 / p["Ig"])
    c_mesh = 2 * p["zm"] * np.sqrt(p["kbar"] * m_e)
    K = Ks + p["kbar"][:, None, None] * hh
    C = Cs + c_mesh[:, None, None] * hh
    return M, K, C, c_mesh, m_e


def modal_damping(scenarios: list[Scenario], M: np.ndarray, lam: np.ndarray,
                  phi_e: np.ndarray, C: np.ndarray, c_mesh: np.ndarray) -> None:
    """In place: the damping of every variant with ``damping.model = "modal"`` as the single
    model has it (:func:`hypoid_mbs.model.damping.modal_damping_matrix`, its checks
    included), no mesh damper (c_mesh = 0)."""
    for b, s in enumerate(scenarios):
        if s.damping.model == "modal":
            C[b] = modal_damping_matrix(M[b], lam[b], phi_e[b], s.damping.modal_ratios)
            c_mesh[b] = 0.0


def _static_state(p, M, K, phi0) -> tuple[np.ndarray, np.ndarray]:
    """X_bar (B, 10) with K X_bar = F0 on the elastic subspace (phi0^T M X_bar = 0), and the
    static mesh force k_bar h^T X_bar (B,)."""
    b = K.shape[0]
    mphi = np.einsum("bij,bj->bi", M, phi0)
    A = np.zeros((b, 11, 11))
    A[:, :10, :10] = K
    A[:, :10, 10] = mphi
    A[:, 10, :10] = mphi
    F = np.zeros((b, 11))
    F[:, TM] = p["TL"] * p["lp"] / p["lg"]
    F[:, TL] = -p["TL"]
    X = np.linalg.solve(A, F[..., None])[..., 0][:, :10]
    return X, p["kbar"] * np.einsum("bi,bi->b", p["h"], X)


def _receptance(omega: np.ndarray, ev: np.ndarray, r: np.ndarray) -> np.ndarray:
    """g_o(Omega) = sum_k r_ok / (i Omega - lambda_k) of R outputs (residues r (B, R, K)) for
    B variants at their (B, N) frequencies: (B, R, N).

    In real arithmetic: with lambda_k = a_k + i b_k and d = Omega - b_k,
    1/(i Omega - lambda_k) = (-a_k - i d) q, q = 1/(a_k^2 + d^2), so
    Re g = sum q (-a Re r) + sum q d Im r and Im g = sum q (-a Im r) - sum q d Re r: two
    stacked real products over the 2m modes of the (modes, N) arrays q and q d, all R outputs
    in the same product. ~5x faster than the complex broadcast (its division and short inner
    loops over 2m dominated).
    """
    a, bi = ev.real, ev.imag
    n_out = r.shape[1]
    w_q = np.concatenate([-a[:, None] * r.real, -a[:, None] * r.imag], axis=1)  # (B, 2R, K)
    w_e = np.concatenate([r.imag, -r.real], axis=1)
    g = np.empty((omega.shape[0], n_out, omega.shape[1]), dtype=complex)
    out = g.view(np.float64).reshape(omega.shape[0], n_out, omega.shape[1], 2)
    a2 = a * a
    shape = (min(RECEPTANCE_CHUNK, omega.shape[0]), ev.shape[1], omega.shape[1])
    d_buf, q_buf = np.empty(shape), np.empty(shape)  # reused: no page faults per variant
    for lo in range(0, omega.shape[0], RECEPTANCE_CHUNK):
        sl = slice(lo, lo + RECEPTANCE_CHUNK)
        c = omega[sl].shape[0]
        d, q = d_buf[:c], q_buf[:c]
        np.subtract(omega[sl, None, :], bi[sl, :, None], out=d)  # (c, K, N)
        np.multiply(d, d, out=q)
        q += a2[sl, :, None]
        np.divide(1.0, q, out=q)
        d *= q
        re_im = w_q[sl] @ q + w_e[sl] @ d  # (c, 2R, N)
        out[sl] = re_im.reshape(c, 2, n_out, -1).transpose(0, 2, 3, 1)
    return g


def _bearing_kv(x: np.ndarray, drive: np.ndarray, omega: np.ndarray, k_b: np.ndarray,
                c_b: np.ndarray, x_bar: np.ndarray, orders: np.ndarray
                ) -> dict[str, np.ndarray]:
    """max over the speeds of max_t |F_b(t)| / |F_b_bar| per member (B,), as
    :func:`~hypoid_mbs.solvers.analytic.steady_state.bearing_factors`: the support
    receptances x (B, 6, S, H) per unit drive, the drive z c_h and frequencies (B, S, H),
    the bearings' k_b and c_b (B, 6) and the static state X_bar (B, 10).

    Bearing phasors B_h = (k_b + i Omega c_b) z c_h x_h (steady_state.output_phasors), built
    as (B, S, 3, H) per member: the layout norm_max's phase sampling reads without a copy.
    F_b_bar = k_b X_bar (steady_state.static_bearing_forces)."""
    static = k_b * x_bar[:, SUPPORT_DOFS]
    out = {}
    for i, member in enumerate(MEMBERS):
        j = slice(3 * i, 3 * i + 3)
        B = np.empty(omega.shape[:2] + (3, orders.size), dtype=complex)  # no temporaries
        B.real = k_b[:, None, j, None]
        np.multiply(omega[:, :, None, :], c_b[:, None, j, None], out=B.imag)
        B *= drive[:, :, None, :]
        B *= x[:, j].transpose(0, 2, 1, 3)
        out[member] = (largest_norm(static[:, j], B.swapaxes(2, 3), orders)
                       / np.linalg.norm(static[:, j], axis=1))
    return out


def batch_kv(scenarios: list[Scenario], speeds_rpm: np.ndarray | None,
             bearings: bool = False) -> BatchKv:
    """Kv curves, static mesh forces, elastic frequencies and peaks of every scenario
    (``speeds_rpm`` None: the frequencies only), and with ``bearings`` each member's largest
    bearing dynamic factor over the speeds."""
    p = _parameters(scenarios)
    M, K, C, c_mesh, _ = batch_matrices(p)
    # the rigid-body mode from the kinematics and the elastic modes on its M-orthogonal
    # complement, by the single model's own functions (linear_model, elastic_modes)
    phi0 = chain_rotation(p["lp"], p["lg"], M)
    lam, phi_e = elastic_subspace(M, K, phi0)  # (B, m), (B, 10, m) mass-normalised
    if not (np.all(np.isfinite(lam)) and np.all(resolvable_span(lam))):
        # the per-variant path then refuses the variant with its keys named
        raise ArithmeticError("a variant's elastic frequencies exceed the resolvable span")
    modal_damping(scenarios, M, lam, phi_e, C, c_mesh)
    freqs = np.sqrt(lam) / (2 * math.pi)
    if speeds_rpm is None:
        return BatchKv(np.zeros(0), np.zeros((lam.shape[0], 0)), np.zeros((lam.shape[0], 0)),
                       np.full(lam.shape[0], np.nan), freqs, ((),) * lam.shape[0])
    n = np.asarray(speeds_rpm, dtype=float)
    exc = [mesh_excitation(s) for s in scenarios]
    orders = exc[0].harmonics
    if any(e.harmonics.size != orders.size for e in exc):
        raise ValueError("the variants' LTEs have different numbers of harmonics")
    coeffs = np.array([e.coefficients for e in exc])  # (B, H)
    x_bar, f_bar = _static_state(p, M, K, phi0)
    m = lam.shape[1]
    b = lam.shape[0]
    ce = np.einsum("bim,bij,bjn->bmn", phi_e, C, phi_e)
    A1 = np.zeros((b, 2 * m, 2 * m))
    A1[:, :m, m:] = np.eye(m)
    A1[:, m:, :m] = -lam[:, :, None] * np.eye(m)
    A1[:, m:, m:] = -ce
    ev, V = np.linalg.eig(A1)
    V_inv = np.linalg.inv(V)
    h_phi = np.einsum("bi,bim->bm", p["h"], phi_e)  # (B, m)
    # output rows: the mesh deflection h, then (bearings) the support translations
    rows = h_phi[:, None, :]
    if bearings:
        rows = np.concatenate([rows, phi_e[:, SUPPORT_DOFS, :]], axis=1)  # (B, 7, m)
    r = np.einsum("bom,bmk->bok", rows, V[:, :m, :]) * np.einsum(
        "bkm,bm->bk", V_inv[:, :, m:], h_phi)[:, None, :]  # (B, R, 2m)
    omega = (p["zp"] * RPM)[:, None] * np.multiply.outer(n, orders).ravel()[None, :]  # B, SH
    g = _receptance(omega, ev, r)
    omega = omega.reshape(b, n.size, orders.size)
    z = np.empty(omega.shape, dtype=complex)  # k_bar + i Omega c, without temporaries
    z.real = p["kbar"][:, None, None]
    np.multiply(omega, c_mesh[:, None, None], out=z.imag)
    P = g[:, 0].reshape(omega.shape)
    P *= z
    P -= 1.0
    z *= coeffs[:, None, :]
    P *= z  # P_h = z c_h (z g - 1), (B, S, H)
    bearing_kv = {}
    if bearings:
        # no support dampers with modal damping (linear_model: Cs = 0 there)
        k_b, c_b = supports(p)
        c_b[[s.damping.model == "modal" for s in scenarios]] = 0.0
        bearing_kv = _bearing_kv(g[:, 1:].reshape(b, 6, n.size, orders.size), z, omega, k_b,
                                 c_b, x_bar, orders)
    fb = np.repeat(f_bar, n.size)
    fn_max, fn_min = extrema(fb, P.reshape(-1, orders.size), orders)
    kv = (fn_max / fb).reshape(b, n.size)
    peaks = []
    for row in kv:
        idx = peak_indices(row)
        idx = idx[np.argsort(-row[idx], kind="stable")]
        peaks.append(tuple((float(n[i]), float(row[i])) for i in idx))
    return BatchKv(n, kv, fn_min.reshape(b, n.size), f_bar, freqs, tuple(peaks), bearing_kv)
