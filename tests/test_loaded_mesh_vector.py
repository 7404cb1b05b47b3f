"""The mesh vector at an LTCA table's mesh point and line of action, checked independently.

- A mesh point and line of action equal to the geometry's mean point P and the flank's normal
  give the model without them: bit for bit on the drive flank (the same arithmetic), to
  round-off on the coast flank (whose chain ratio is then lambda_c,p / lambda_c,g, equal to
  the geometry's z1/z2 ratio to round-off);
- a shifted mesh point moves the lever arms by the cross product written out here by hand,
  lambda = ((r - c) x n) . axis (gear axis Z through the origin, pinion axis X through c_p);
  a turned line of action moves the translational rows to its projections on the member
  frames; the static mesh force is then T_L / lambda_g of those arms (moment balance of the
  gear), and the rigid-body rotation with their ratio leaves the mesh undeformed (K phi_0 = 0);
- the map at a torque whose tables carry such a mesh equals ``dynamic_load_factor`` built with
  that mesh (a second route through the solver), and differs from the map without it;
- the angular DTE divides by the rotation radius of the flank the mesh is on (coast: the
  closed form r2 cos(alpha_nC) cos(beta_2), not the drive's).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import hypoid_mbs as hm
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.excitation import mesh_excitation
from hypoid_mbs.mesh.load_dependence import TorqueTables, scenario_at_torque
from hypoid_mbs.model.linear_model import (
    GEAR_TRANSLATIONS,
    PINION_TRANSLATIONS,
    TG,
    TP,
    linear_model,
)
from hypoid_mbs.model.mesh_dynamics import mesh_dynamics
from hypoid_mbs.solvers.analytic.operating_map import operating_map
from hypoid_mbs.solvers.analytic.transmission_error import transmission_error

SPEEDS = np.linspace(1000.0, 9000.0, 25)
FIELDS = ("M", "Ks", "K", "Cs", "C", "mesh_vector", "rigid_body_mode", "static_load",
          "static_state", "elastic_omega2", "elastic_shapes")
SHIFT = np.array([2e-3, -1.5e-3, 1e-3])  # m: a contact 2.7 mm from P


def _lever_arms(geo, point, n) -> tuple[float, float]:
    """lambda_p = ((r - c_p) x n)_x, lambda_g = (r x n)_z, components written out."""
    d = point - geo.pinion.center
    lam_p = d[1] * n[2] - d[2] * n[1]  # pinion axis +X (geometry frame)
    lam_g = point[0] * n[1] - point[1] * n[0]  # gear axis +Z through the origin
    return float(lam_p), float(lam_g)


def _turned(n, about, angle):
    """n turned by ``angle`` about the unit vector ``about`` (Rodrigues, written here)."""
    return (n * math.cos(angle) + np.cross(about, n) * math.sin(angle)
            + about * (about @ n) * (1.0 - math.cos(angle)))


def test_geometry_s_own_point_and_normal_give_the_same_model(seed):
    geo = hm.hypoid_geometry(seed)
    plain = linear_model(seed)
    given = linear_model(seed, mesh_point=geo.mean_point, line_of_action=geo.line_of_action)
    for name in FIELDS:  # drive: the same floats through the same operations
        assert np.array_equal(getattr(given, name), getattr(plain, name)), name
    assert given.static_mesh_force == plain.static_mesh_force
    coast = scenario_at_torque(seed, -1500.0)
    plain_c = linear_model(coast, "coast")
    given_c = linear_model(coast, "coast", mesh_point=geo.mean_point,
                           line_of_action=geo.coast_line_of_action)
    assert np.array_equal(given_c.mesh_vector, plain_c.mesh_vector)
    # coast: the chain ratio is h_c's own lambda_c,p / lambda_c,g, the drive's to round-off
    # (conjugate at P to the geometry's 1e-12 ratio check); the model follows to 1e-10. The
    # mode shapes are left out: the seed has repeated frequencies (symmetric supports), whose
    # shapes within the repeated pair are any basis, so round-off may turn them
    for name in FIELDS[:-1]:
        a, b = getattr(given_c, name), getattr(plain_c, name)
        np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * np.max(np.abs(b)),
                                   err_msg=name)


def test_flat_tables_at_the_geometry_s_mesh_give_the_map_without_them(seed):
    """Tables with the geometry's point and normal on every row: the same map as without them,
    bit for bit on drive (PCHIP reproduces constant rows exactly, and a unit vector is used as
    given), to round-off on coast (its chain ratio, first test)."""
    geo = hm.hypoid_geometry(seed)
    ex = mesh_excitation(seed)
    torques = np.array([-2000.0, -500.0, 800.0, 2500.0])
    lines = np.array([geo.coast_line_of_action if t < 0 else geo.line_of_action
                      for t in torques])
    base = dict(torques_nm=torques, coefficients=np.tile(ex.coefficients, (4, 1)),
                mean_stiffness=np.full(4, ex.mean_stiffness), sources=("flat",) * 4)
    with_mesh = TorqueTables(**base, mesh_points=np.tile(geo.mean_point, (4, 1)),
                             lines_of_action=lines)
    at = [-1200.0, 1500.0]
    a = operating_map(seed, at, SPEEDS, mesh="tables", tables=with_mesh)
    b = operating_map(seed, at, SPEEDS, mesh="tables", tables=TorqueTables(**base))
    assert np.array_equal(a.kv[1], b.kv[1]) and a.static_mesh_force[1] == b.static_mesh_force[1]
    np.testing.assert_allclose(a.kv[0], b.kv[0], rtol=1e-9)
    np.testing.assert_allclose(a.static_mesh_force[0], b.static_mesh_force[0], rtol=1e-12)


@pytest.mark.parametrize("flank", ["drive", "coast"])
def test_shifted_point_and_turned_line_of_action(seed, flank):
    torque = 1800.0 if flank == "drive" else -1800.0
    s = scenario_at_torque(seed, torque)
    geo = hm.hypoid_geometry(s)
    n0 = geo.line_of_action if flank == "drive" else geo.coast_line_of_action
    point = geo.mean_point + SHIFT
    # the normal turned 3 deg about the tooth trace (a pressure-angle change under load)
    n = _turned(n0, geo.tooth_trace, math.radians(3.0))
    model = linear_model(s, flank, mesh_point=point, line_of_action=n)
    h = model.mesh_vector
    lam_p, lam_g = _lever_arms(geo, point, n)
    assert h[TP] == pytest.approx(lam_p, rel=1e-13)
    assert -h[TG] == pytest.approx(lam_g, rel=1e-13)
    # they did move: by far more than the tolerance
    assert abs(lam_g / (-geo.mesh_vector_at(n0)[TG]) - 1.0) > 1e-2
    for dofs, frame, sign in ((PINION_TRANSLATIONS, geo.pinion, 1.0),
                              (GEAR_TRANSLATIONS, geo.gear, -1.0)):
        np.testing.assert_allclose(
            h[list(dofs)], sign * np.array([n @ frame.tangential, n @ frame.radial,
                                            n @ frame.axis]), rtol=0, atol=1e-15)
    # statics: the gear's moment balance lambda_g F = T_L (both signs on coast)
    assert model.static_mesh_force == pytest.approx(torque / lam_g, rel=1e-9)
    # the rigid rotation theta_g / theta_p = lambda_p / lambda_g leaves this mesh undeformed
    phi0 = model.rigid_body_mode
    assert phi0[TG] / phi0[TP] == pytest.approx(lam_p / lam_g, rel=1e-13)
    assert np.max(np.abs(model.K @ phi0)) < 1e-12 * np.max(np.abs(model.K)) * np.max(
        np.abs(phi0))
    # the point alone: the flank's own normal through the shifted point
    alone = linear_model(s, flank, mesh_point=point).mesh_vector
    assert -alone[TG] == pytest.approx(_lever_arms(geo, point, n0)[1], rel=1e-13)


def test_the_map_at_a_torque_equals_kv_with_that_mesh(seed):
    geo = hm.hypoid_geometry(seed)
    ex = mesh_excitation(seed)
    torques = np.array([1000.0, 2000.0, 3000.0])
    # the contact moves toward the toe and the normal turns as the load grows
    points = np.array([geo.mean_point + f * SHIFT for f in (-1.0, 0.0, 1.5)])
    lines = np.array([_turned(geo.line_of_action, geo.tooth_trace, math.radians(a))
                      for a in (-2.0, 0.0, 4.0)])
    tables = TorqueTables(torques, np.tile(ex.coefficients, (3, 1)),
                          np.full(3, ex.mean_stiffness), ("t",) * 3,
                          mesh_points=points, lines_of_action=lines)
    torque = 2600.0
    m = operating_map(seed, [torque], SPEEDS, mesh="tables", tables=tables)
    exc = tables.excitation(torque)
    s = scenario_at_torque(seed, torque)
    curve = hm.dynamic_load_factor(s, SPEEDS, excitation=exc)
    np.testing.assert_allclose(m.kv[0], curve.kv, rtol=1e-12)
    lam_g = _lever_arms(geo, exc.mesh_point, exc.line_of_action)[1]
    assert m.static_mesh_force[0] == pytest.approx(torque / lam_g, rel=1e-9)
    # and the mesh did matter: without the point and normal the map differs
    plain = operating_map(seed, [torque], SPEEDS, mesh="tables", tables=dataclasses.replace(
        tables, mesh_points=None, lines_of_action=None))
    assert np.max(np.abs(plain.kv[0] / m.kv[0] - 1.0)) > 1e-3


def test_a_line_of_action_against_the_flank_is_refused(seed):
    geo = hm.hypoid_geometry(seed)
    with pytest.raises(HypoidInputError, match="drive flank's sign"):
        linear_model(seed, line_of_action=-geo.line_of_action)
    with pytest.raises(HypoidInputError, match="unit vector"):
        linear_model(seed, line_of_action=1.01 * geo.line_of_action)
    with pytest.raises(HypoidInputError, match="mesh_point"):
        linear_model(seed, mesh_point=[0.1, np.nan, 0.0])


def test_coast_dte_in_microradians_uses_the_coast_radius(seed):
    s = scenario_at_torque(seed, -1500.0)
    md = mesh_dynamics(s, dataclasses.replace(mesh_excitation(s), flank="coast"))
    spectrum = transmission_error(s, SPEEDS, dynamics=md, resolve=False)
    c = hm.hypoid_geometry(s).cones
    alpha_c = hm.hypoid_geometry(s).coast_pressure_angle
    # closed form of the coast flank's gear rotation radius (geometry docstring)
    lam_c = c.gear_mean_radius * math.cos(alpha_c) * math.cos(c.spiral_angle_gear)
    assert spectrum.lambda_g == pytest.approx(lam_c, rel=1e-12)
    assert abs(spectrum.lambda_g / hm.hypoid_geometry(s).lambda_g - 1.0) > 0.03
    np.testing.assert_allclose(spectrum.angular_amplitudes_urad,
                               1e6 * np.abs(spectrum.phasors) / lam_c, rtol=1e-12)
