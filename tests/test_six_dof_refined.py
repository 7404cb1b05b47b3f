"""The 14-DOF Kv and bearing-factor maxima resolved between the user's speeds, against dense
grids, and the resonances the refinement starts from - the Campbell crossings of the
spinning model - against an independent eigen-solve of the physical first-order system."""

from __future__ import annotations

import copy
import tomllib
from importlib import resources

import numpy as np
import pytest
from scipy.linalg import eig

from hypoid_mbs.parameters.scenario import load_scenario, scenario_from_dict
from hypoid_mbs.solvers.analytic.kv_curve import WINDOW
from hypoid_mbs.solvers.analytic.six_dof import (
    RPM,
    campbell_crossings,
    excited_model,
    six_dof_curve,
    spinning_eigenvalues,
)

COARSE = np.linspace(300.0, 12000.0, 40)  # ~300 rpm apart: every peak falls between speeds
DENSE = 30001  # speeds over each narrow band the refined maxima are checked on


def _gyroscopic_scenario():
    """The seed's gear set with a ring gear on two close, lightly damped bearings (0.3 %,
    mesh 1 %): its tilt pair (~600 Hz) whirls, the spin splitting it by more than the
    resonance windows are wide, so the standstill resonances are the wrong place to look."""
    raw = copy.deepcopy(tomllib.loads(resources.files("hypoid_mbs.parameters").joinpath(
        "builtin", "seed.toml").read_text(encoding="utf-8")))
    raw["damping"]["mesh_damping_ratio"] = 0.01
    raw["layout"] = {
        "pinion": {"diametral_inertia_kg_m2": 0.004, "bearings": [
            {"position_mm": 35.0, "radial_stiffness_n_per_m": 1.2e9,
             "axial_stiffness_n_per_m": 6e8, "tilt_stiffness_nm_per_rad": 2e4},
            {"position_mm": 105.0, "radial_stiffness_n_per_m": 8e8}]},
        "gear": {"diametral_inertia_kg_m2": 0.13, "bearings": [
            {"position_mm": -25.0, "radial_stiffness_n_per_m": 1.5e9,
             "axial_stiffness_n_per_m": 7e8, "damping_ratio": 0.003},
            {"position_mm": 25.0, "radial_stiffness_n_per_m": 1.5e9, "damping_ratio": 0.003}]},
    }
    return scenario_from_dict(raw, "gyroscopic.toml")


def _sampling_error(speeds: np.ndarray, values: np.ndarray, spacing: float) -> float:
    """How far below a smooth peak's top a grid of ``spacing`` can sample: the top lies
    within spacing / 2 of a sample, so at most 1/2 max|f''| (spacing / 2)^2 (Taylor), f''
    from the second differences of ``values`` on the (uniform, dense) ``speeds``."""
    d2 = np.abs(np.diff(values, 2)).max() / np.diff(speeds[:2])[0] ** 2
    return 0.5 * d2 * (spacing / 2) ** 2


def _spacing_at(speeds: np.ndarray, at: float) -> float:
    """The wider gap either side of ``at`` in the sorted ``speeds``."""
    i = int(np.searchsorted(speeds, at))
    return float(max(speeds[min(i + 1, speeds.size - 1)] - speeds[i],
                     speeds[i] - speeds[max(i - 1, 0)]))


def _check_resolved(n, values, grid_values, band_speeds, band_values):
    """The maximum of the resolved (n, values) inside the band equals the dense band's to
    both grids' sampling error (plus 1e-12 round-off), and the user's grid (``grid_values``
    at COARSE) alone falls short of it by more than ten times that, or has no speed in the
    band (the check can fail)."""
    inside = (n >= band_speeds[0]) & (n <= band_speeds[-1])
    got = float(np.max(values[inside]))
    at = float(n[inside][np.argmax(values[inside])])
    dense = float(np.max(band_values))
    tol = _sampling_error(band_speeds, band_values, _spacing_at(n, at)) + _sampling_error(
        band_speeds, band_values, float(np.diff(band_speeds[:2])[0])) + 1e-12
    assert got == pytest.approx(dense, rel=0, abs=tol)
    grid = grid_values[(COARSE >= band_speeds[0]) & (COARSE <= band_speeds[-1])]
    assert grid.size == 0 or float(np.max(grid)) < dense - 10 * tol
    return at


def test_final_drive_refined_maxima_equal_dense_grids():
    """final_drive with gyroscopics, 40 speeds: the reported Kv maximum and every bearing's
    factor maximum (resolved between the speeds) equal the maxima of 30 001 speeds over
    +-2 % around each (tolerance: the sampling error of both grids, from the dense curve's
    curvature; ~1e-6 here)."""
    s = load_scenario("final_drive")
    curve = six_dof_curve(s, COARSE)
    n, kv, _ = curve.resolved()
    band = np.linspace(0.98 * curve.speed_at_kv_max, 1.02 * curve.speed_at_kv_max, DENSE)
    dense = six_dof_curve(s, band, bearings=False)
    at = _check_resolved(n, kv, curve.kv, band, dense.kv)
    assert curve.kv_max == pytest.approx(float(np.max(dense.kv)), rel=1e-5)
    assert at == curve.speed_at_kv_max
    for name in curve.bearing_kv:
        k_max, k_at = curve.bearing_peak(name)
        band = np.linspace(0.98 * k_at, 1.02 * k_at, DENSE)
        dense = six_dof_curve(s, band)
        nb, kb = curve.bearing_resolved(name)
        assert _check_resolved(nb, kb, curve.bearing_kv[name], band,
                               dense.bearing_kv[name]) == k_at


def test_crossings_are_where_the_spinning_poles_meet_the_mesh_orders():
    """Each crossing speed n_c has a pole of the physical first-order system (all 14 DOFs,
    scipy's generalized eig [[-K, 0], [0, M]] y = lambda [[C + Omega G1, M], [M, 0]] y, y =
    (q, q'): no modal projection) with |lambda| = h z_p Omega_c for one of the mesh orders h, to the
    iteration's tolerance (1e-7) and the eigenvalues' round-off. And for the whirling
    tilt pair of this layout they lie more than the resonance window (WINDOW zeta n) away
    from every standstill resonance: grids started from the standstill modes would miss them."""
    s = _gyroscopic_scenario()
    model, exc = excited_model(s)
    h = np.asarray(exc.harmonics, dtype=float)
    z_p = s.gear_set.teeth_pinion
    n_c, zeta = campbell_crossings(model, h)
    M, K, C, G1 = model.M, model.K, model.C, model.G1
    zero = np.zeros_like(M)
    for n in n_c:
        spin = RPM * n
        lam = eig(np.block([[-K, zero], [zero, M]]),
                  np.block([[C + spin * G1, M], [M, zero]]), right=False)
        lam = lam[np.isfinite(lam)]
        lam = np.abs(lam[lam.imag > 1.0])  # the rigid-body pair is at 0
        err = np.abs(np.subtract.outer(lam, z_p * spin * h)) / (z_p * spin * h)
        assert err.min() < 1e-6, n
    standstill = np.abs(spinning_eigenvalues(model, [0.0])[0])[None, :] / (z_p * RPM * h[:, None])
    off = np.abs(np.subtract.outer(n_c, standstill.ravel())).min(axis=1) > WINDOW * zeta * n_c
    assert off.sum() >= 4  # forward and backward branch, at least two orders


def test_whirl_peaks_resolved_from_the_crossings():
    """The gyroscopic layout on 40 speeds: the Kv maximum near the backward whirl's first-
    order crossing (a peak 60 rpm below its standstill resonance, ~10 rpm wide) and each
    gear bearing's factor maximum equal those of 30 001 speeds over +-3 % (tolerance as
    above). Without gyroscopics the same band peaks elsewhere: the spin is what is
    resolved."""
    s = _gyroscopic_scenario()
    curve = six_dof_curve(s, COARSE)
    model, exc = excited_model(s)
    n_c, _ = campbell_crossings(model, np.asarray(exc.harmonics))
    still = np.abs(spinning_eigenvalues(model, [0.0])[0]) / (
        s.gear_set.teeth_pinion * RPM)  # order 1
    # the backward branch of the tilt pair: the crossing furthest below its standstill
    shift = n_c[:, None] / still[None, :] - 1
    k = np.unravel_index(np.argmin(np.where(np.abs(shift) < 0.05, shift, np.inf)), shift.shape)
    backward = float(n_c[k[0]])
    assert shift[k] < -0.01
    band = np.linspace(0.97 * backward, 1.03 * backward, DENSE)
    dense = six_dof_curve(s, band)
    n, kv, _ = curve.resolved()
    _check_resolved(n, kv, curve.kv, band, dense.kv)
    for name in ("gear bearing 1", "gear bearing 2"):
        nb, kb = curve.bearing_resolved(name)
        _check_resolved(nb, kb, curve.bearing_kv[name], band, dense.bearing_kv[name])
    still_band = six_dof_curve(s, band, gyroscopic=False, bearings=False)
    assert abs(band[np.argmax(still_band.kv)] - band[np.argmax(dense.kv)]) > 20.0


def test_crossing_widths_are_the_half_power_widths_in_speed():
    """The half-width zeta_jh n_jh / |1 - s| the refinement spaces its grid by equals the
    half-power half-width of the branch's own modal term 1 / |i beta n - lambda_j(n)|^2
    measured on 6001 speeds over +-6 widths (the exact speed-dependent pole, no
    linearisation), for every first-order crossing in the range: to 5e-3, the measuring
    grid's step being 2e-3 of the width. For the whirling tilt pair the plain damping ratio
    of the pole at the crossing misses it by over 1 %: the 1 / |1 - s| is what the
    speed-dependence adds."""
    s = _gyroscopic_scenario()
    model, exc = excited_model(s)
    h = np.asarray(exc.harmonics, dtype=float)
    n_c, zeta = campbell_crossings(model, h)
    m = spinning_eigenvalues(model, [0.0]).shape[1]
    assert n_c.size == h.size * m  # every branch and order (none overdamped here)
    beta = 2 * np.pi / 60 * s.gear_set.teeth_pinion * h
    plain_off = 0
    for k in np.flatnonzero(n_c[:m] < 12000.0):  # order 1: the first m crossings
        order, branch = divmod(int(k), m)
        n = np.linspace(1 - 6 * zeta[k], 1 + 6 * zeta[k], 6001) * n_c[k]
        lam = spinning_eigenvalues(model, n)[:, branch]
        g = 1.0 / np.abs(1j * beta[order] * n - lam) ** 2
        above = n[g >= g.max() / 2]
        measured = (above[-1] - above[0]) / 2 / n_c[k]
        assert measured == pytest.approx(zeta[k], rel=5e-3), k
        lam_c = spinning_eigenvalues(model, [n_c[k]])[0, branch]
        plain_off += abs(-lam_c.real / abs(lam_c) / measured - 1) > 0.01
    assert plain_off >= 2  # the backward and the forward branch
