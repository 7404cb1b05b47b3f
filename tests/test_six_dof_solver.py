"""The analytic solver on the 14-DOF model against independent results: today's 10-DOF Kv
curve and bearing factors in the limit (tilts locked), a plain direct solve, the power
balance with gyroscopics (gyroscopic moments do no work), the whirl
frequencies at rest against the symmetric eigenproblem, and the misalignment rows against
finite rotations of the members (central differences)."""

from __future__ import annotations

import copy
import math
import tomllib
from importlib import resources

import numpy as np
import pytest

from hypoid_mbs.geometry.hypoid import rotate
from hypoid_mbs.model.six_dof_model import MEMBER_LOCAL, TEN_DOF, point_layout, six_dof_model
from hypoid_mbs.parameters.scenario import load_scenario, scenario_from_dict
from hypoid_mbs.solvers.analytic.kv_curve import dynamic_load_factor
from hypoid_mbs.solvers.analytic.six_dof import (
    RPM,
    dof_phasors,
    excited_model,
    six_dof_curve,
    whirl_frequencies,
    whirl_scores,
)

SEED = load_scenario("seed")
SPEEDS = np.linspace(300.0, 12000.0, 400)


def _layout_scenario():
    raw = copy.deepcopy(tomllib.loads(resources.files("hypoid_mbs.parameters").joinpath(
        "builtin", "seed.toml").read_text(encoding="utf-8")))
    raw["layout"] = {
        "pinion": {"diametral_inertia_kg_m2": 0.004, "centre_of_mass_mm": 30.0, "bearings": [
            {"position_mm": 35.0, "radial_stiffness_n_per_m": 1.2e9,
             "axial_stiffness_n_per_m": 6e8, "tilt_stiffness_nm_per_rad": 2e4},
            {"position_mm": 105.0, "radial_stiffness_n_per_m": 8e8}]},
        "gear": {"diametral_inertia_kg_m2": 0.15, "bearings": [
            {"position_mm": -40.0, "radial_stiffness_n_per_m": 1.5e9,
             "axial_stiffness_n_per_m": 7e8},
            {"position_mm": 120.0, "radial_stiffness_n_per_m": 1.5e9}]},
    }
    return scenario_from_dict(raw, "layout.toml")


@pytest.mark.parametrize("gyroscopic", [True, False])
def test_tilts_locked_kv_and_bearing_factors_equal_the_ten_dof_curve(gyroscopic):
    """Direct solve on the constrained 14-DOF model against the 10-DOF solver's complex-mode
    superposition: two methods, one system. Round-off: both are exact; their difference is
    the conditioning of the dynamic stiffness (~1e4 near resonance) times eps, 1e-10. With
    the tilts locked the spin acts on nothing (G1 lives on the tilts), so the Campbell
    crossings are the standstill resonances and the refined maxima (Kv and each bearing's
    factor, resolved between the speeds) are the 10-DOF curve's, at the same speeds (the
    resonance grids differ by the eigenvalues' round-off, ~1e-9 rpm)."""
    ten = dynamic_load_factor(SEED, SPEEDS)
    six = six_dof_curve(SEED, SPEEDS, layout=point_layout(SEED, (0.004, 0.15)),
                        lock_tilts=True, gyroscopic=gyroscopic)
    np.testing.assert_allclose(six.kv, ten.kv, rtol=1e-10)
    np.testing.assert_allclose(six.fn_min, ten.fn_min, rtol=0, atol=1e-10 * ten.fn_max.max())
    for member in ("pinion", "gear"):
        name = f"{member} support"
        np.testing.assert_allclose(six.bearing_kv[name], ten.bearing_kv[member], rtol=1e-10)
        (k6, n6), (k10, n10) = six.bearing_peak(name), ten.bearing_peak(member)
        assert k6 == pytest.approx(k10, rel=1e-10) and n6 == pytest.approx(n10, abs=1e-6)
        assert k6 > float(np.max(ten.bearing_kv[member]))  # resolved above the grid's
    assert six.kv_max == pytest.approx(ten.max_kv, rel=1e-10)
    assert six.speed_at_kv_max == pytest.approx(ten.speed_of_max_kv, abs=1e-6)
    assert six.kv_max > float(np.max(ten.kv)) + 1e-4  # the refinement does act here
    # every 10-DOF resonance sample has a 14-DOF one at its speed (degenerate modes give
    # grids equal to round-off that np.unique may keep twice, so the counts may differ)
    near = np.abs(np.subtract.outer(ten.resonance_speeds_rpm, six.resonance_speeds_rpm))
    assert near.min(axis=1).max() < 1e-6


def test_phasors_equal_a_direct_solve_with_and_without_gyroscopics():
    """The solver's X_h (complex modes for the spin-free part, Woodbury for the gyroscopic
    tilts) equals a plain direct solve of (K - w^2 M + i w (C + Omega G1)) X = F on the
    free DOFs, 1e-9 of max |X| (conditioning near resonance)."""
    model, exc = excited_model(_layout_scenario())
    h, c = np.asarray(exc.harmonics), np.asarray(exc.coefficients, dtype=complex)
    speeds = np.array([800.0, 2300.0, 7000.0, 12000.0])
    z_p = model.scenario.gear_set.teeth_pinion
    for gyro in (False, True):
        X, z = dof_phasors(model, speeds, h, c, gyroscopic=gyro)
        for i, n in enumerate(speeds):
            for j, order in enumerate(h):
                w = z_p * RPM * n * order
                D = (model.K - w**2 * model.M
                     + 1j * w * (model.C + (RPM * n if gyro else 0.0) * model.G1))
                expected = np.linalg.solve(D, z[i, j] * c[j] * model.mesh_vector)
                np.testing.assert_allclose(X[i, j], expected, rtol=0,
                                           atol=1e-9 * np.abs(expected).max())


def test_power_balance_with_gyroscopics():
    """Steady harmonic response D X = F with D = K - w^2 M + i w (C + Omega G): the power the
    excitation delivers, (w/2) Im(X^H F), equals the dampers' dissipation (w^2/2) X^H C X,
    because G is skew and does no work - at every speed, the spin changing X. Relative
    tolerance 1e-9: the two sides are sums of ~1e2 terms of both signs."""
    model, exc = excited_model(_layout_scenario())
    h, c = np.asarray(exc.harmonics), np.asarray(exc.coefficients, dtype=complex)
    speeds = np.array([1000.0, 5000.0, 12000.0])
    X, z = dof_phasors(model, speeds, h, c, gyroscopic=True)
    X0, _ = dof_phasors(model, speeds, h, c, gyroscopic=False)
    assert np.abs(X - X0).max() > 1e-4 * np.abs(X0).max()  # the spin does act
    z_p = model.scenario.gear_set.teeth_pinion
    for i, n in enumerate(speeds):
        for j, order in enumerate(h):
            w = z_p * RPM * n * order
            F = z[i, j] * c[j] * model.mesh_vector
            x = X[i, j]
            supplied = 0.5 * w * np.imag(np.conj(x) @ F)
            dissipated = 0.5 * w**2 * np.real(np.conj(x) @ model.C @ x)
            assert supplied == pytest.approx(dissipated, rel=1e-9)


def test_whirl_frequencies_at_rest_and_their_split_with_speed():
    """At zero speed (or with the switch off) the first-order eigenvalues are the symmetric
    eigenproblem's frequencies (1e-9). With speed the tilt pairs split: the sum of squared
    frequencies moves while, without gyroscopics, nothing does."""
    model = six_dof_model(_layout_scenario())
    f0 = np.sqrt(model.elastic_omega2) / (2 * np.pi)
    np.testing.assert_allclose(whirl_frequencies(model, [0.0])[0], f0, rtol=1e-9)
    np.testing.assert_allclose(whirl_frequencies(model, [12000.0], gyroscopic=False)[0], f0,
                               rtol=1e-9)
    spun = whirl_frequencies(model, [12000.0])[0]
    assert np.abs(spun / f0 - 1).max() > 1e-3


def _exact_point_motion(model, X, member):
    """Displacement of the material point at P and the member axis after the finite rigid
    motion of X (Rodrigues rotation of the body about O by psi, translation u_O)."""
    geo = model.geometry
    frame = getattr(geo, member)
    r = np.column_stack([frame.tangential, frame.radial, frame.axis])
    loc = X[list(MEMBER_LOCAL[member])]
    u, psi = r @ loc[:3], r @ np.r_[loc[3:5], 0.0]  # no spin (misalignment excludes it)
    angle = np.linalg.norm(psi)
    rot = (lambda v: rotate(v, psi / angle, angle)) if angle > 0 else (lambda v: v)
    return u + rot(geo.mean_point - frame.center) - (geo.mean_point - frame.center), \
        rot(frame.axis)


def test_misalignment_rows_against_finite_rotations():
    """Central differences of the exact rigid motion (step 1e-6 of each DOF's scale: the
    O(step^2) error is ~1e-12 of the row): the relative displacement of P projected on the
    offset direction and both axes, and the change of the shaft angle acos(a_p . a_g)."""
    model = six_dof_model(_layout_scenario())
    geo = model.geometry
    w = np.cross(geo.gear.axis, geo.pinion.axis)
    w /= np.linalg.norm(w)
    e_hat = w if w @ (geo.pinion.center - geo.gear.center) > 0 else -w

    def exact(X):
        (up, ap), (ug, ag) = (_exact_point_motion(model, X, m) for m in ("pinion", "gear"))
        rel = up - ug
        return np.array([e_hat @ rel, geo.pinion.axis @ rel, -(geo.gear.axis @ rel),
                         math.acos(np.clip(ap @ ag, -1, 1))])

    step = 1e-6
    rows = np.zeros((4, 14))
    for k in range(14):
        dx = np.zeros(14)
        dx[k] = step
        rows[:, k] = (exact(dx) - exact(-dx)) / (2 * step)
    np.testing.assert_allclose(model.misalignment_outputs, rows, rtol=0, atol=1e-8)
    assert np.abs(rows[3]).max() > 0.5  # the tilts do change the shaft angle


def test_locked_static_misalignment_is_the_ten_dof_relative_translation():
    """No tilts: the misalignment is the relative translation of the members (10-DOF static
    state, u = x t + y r + z a per member) on the offset direction and the two axes."""
    six = six_dof_model(SEED, point_layout(SEED, (0.004, 0.15)), lock_tilts=True)
    geo = six.geometry
    x = six.static_state[list(TEN_DOF)]
    u_p = x[2] * geo.pinion.tangential + x[3] * geo.pinion.radial + x[4] * geo.pinion.axis
    u_g = x[6] * geo.gear.tangential + x[7] * geo.gear.radial + x[8] * geo.gear.axis
    rel = u_p - u_g
    expected = [rel[1], rel[0], -rel[2], 0.0]  # pinion axis X, gear axis Z, offset along +Y
    np.testing.assert_allclose(six.static_misalignment(), expected, rtol=0,
                               atol=1e-12 * np.abs(rel).max())


@pytest.mark.parametrize("speed_rpm", [4000.0, 12000.0])
def test_forward_whirl_stiffens_and_backward_softens(speed_rpm):
    """First-order perturbation of the Hermitian K - w^2 M + i w Omega G1 (iG1 Hermitian):
    dw/dOmega = w v^H (iG1) v / (2 w v^H M v - Omega v^H (iG1) v), and v^H (iG1) v =
    -2 I_p a . (Re psi x Im psi) per member: the sign of the whirl score (from the mode
    shape) must be that of the frequency's slope over speed (central difference +-1 %,
    from the eigenvalues alone). Modes scoring below 0.05 (planar) are left out: their slope
    is below the difference's error."""
    model = six_dof_model(_layout_scenario())
    f, score = whirl_scores(model, speed_rpm)
    np.testing.assert_allclose(f, whirl_frequencies(model, [speed_rpm])[0], rtol=1e-12)
    up, _ = whirl_scores(model, 1.01 * speed_rpm)
    down, _ = whirl_scores(model, 0.99 * speed_rpm)
    slope = up - down
    whirling = np.abs(score) > 0.05
    assert whirling.sum() >= 2
    assert np.all(np.sign(slope[whirling]) == np.sign(score[whirling]))
