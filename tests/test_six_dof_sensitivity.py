"""Bearing sensitivities of the 14-DOF modes (central differences on rebuilt layouts) against
the eigenvalue derivative d(omega_j^2)/dp = phi_j^T (dK/dp) phi_j of mass-normalised,
distinct modes (the bearings do not enter M), with dK/dp in closed form: for the stiffness
scale the bearing's own T^T K_b T, for its position s the derivative of T(s a)^T K_b T(s a),
dT/ds = [[0, -[a]x], [0, 0]]."""

from __future__ import annotations

import numpy as np

import hypoid_mbs as hm
from hypoid_mbs.model.six_dof_model import (
    bearing_output,
    frame_matrix,
    scatter,
    six_dof_model,
    skew,
)
from hypoid_mbs.solvers.analytic.six_dof_sensitivity import bearing_sensitivities


def test_frequency_sensitivities_equal_the_eigenvalue_derivative():
    """Tolerance, of the largest derivative of each row: for the stiffness scale 1e-5 (the
    frequencies are smooth in k: truncation (1e-3)^2 times O(1), round-off 1e-10 / 1e-3);
    for the position 1e-3 (truncation (ds / L)^2 with ds = 0.5 mm against lever arms L of
    20-150 mm: up to ~1e-3)."""
    s = hm.load_scenario("final_drive")
    model = six_dof_model(s)
    w2, phi = model.elastic_omega2, model.elastic_shapes
    rows = {(r.bearing, r.parameter): r for r in bearing_sensitivities(s, [2000.0, 3000.0])}
    for member in ("pinion", "gear"):
        r = frame_matrix(getattr(model.geometry, member))
        S = scatter(member, r)
        q = np.kron(np.eye(2), r)
        for b in model.bearings[member]:
            d = bearing_output(b, r)
            dd = np.zeros((6, 6))
            dd[:3, 3:] = -skew(r[:, 2])
            dd = q.T @ dd  # d(D)/ds, D = Q^T T(s a)
            k_b = b.stiffness
            dk_scale = S.T @ (d.T @ k_b @ d) @ S
            dk_pos = S.T @ (dd.T @ k_b @ d + d.T @ k_b @ dd) @ S
            dw2_scale = np.einsum("ij,ik,kj->j", phi, dk_scale, phi)
            dw2_pos = np.einsum("ij,ik,kj->j", phi, dk_pos, phi)
            expected_scale = 0.5 * dw2_scale / w2  # dlog f / dlog k
            expected_pos = dw2_pos / (2 * np.sqrt(w2)) / (2 * np.pi) * 1e-3  # Hz per mm
            for got, expected, tol in (
                    (rows[b.name, "stiffness"].frequencies, expected_scale, 1e-5),
                    (rows[b.name, "position"].frequencies, expected_pos, 1e-3)):
                np.testing.assert_allclose(got, expected, rtol=0,
                                           atol=tol * np.abs(expected).max())


def test_refined_kv_max_equals_a_dense_grid_maximum():
    """From a 300-point grid (40 rpm apart, coarser than the 3480 rpm peak's width), the
    refined maximum equals that of a 0.05 rpm grid around the peak: to 1e-6 (the parabola
    through three points 1 rpm apart misses a smooth crest by O(h^3 f''')), while the coarse
    grid's own maximum is off by over ten times that (asserted: the refinement is needed)."""
    from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve
    from hypoid_mbs.solvers.analytic.six_dof_sensitivity import refined_kv_max

    s = hm.load_scenario("final_drive")
    coarse = np.linspace(100.0, 12000.0, 300)
    got = refined_kv_max(s, s.layout, coarse)
    kv = six_dof_curve(s, coarse, bearings=False).kv  # the grid's own values
    grid_max, n0 = float(np.max(kv)), float(coarse[int(np.argmax(kv))])
    dense = six_dof_curve(s, np.arange(n0 - 60.0, n0 + 60.0, 0.05), bearings=False).kv_max
    assert abs(got - dense) <= 1e-6
    assert dense - grid_max > 1e-5
