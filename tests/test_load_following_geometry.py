"""Exudyn's load-following mesh with the mesh point and line of action of LTCA tables, checked
against independent results:

- tables whose mesh point and line of action are the geometry's (P, n on drive rows, n_c on
  coast rows) at every torque reproduce the fixed mesh bit for bit (the vectors rebuilt by
  the same function from the same floats), steady, through a ramp and through a reversal:
  ``flat_geometry`` in test_load_following_mesh's fixed-mesh test;
- a slow torque ramp with a line of action that turns with the load (and a mesh point that
  moves) follows the analytic Kv of the linear model rebuilt at each cycle's torque with that
  torque's mesh vector within 1 %, and a connector that kept the start torque's vector would
  not;
- statics: at a constant torque with a shifted mesh point and line of action, the mean mesh
  force over whole mesh cycles is T_L / lambda_g of that line (moment balance of the gear, the
  arm computed here by hand) within 1e-6;
- the per-step PCHIP of the mesh point and line of action equals the tables' (scipy's PCHIP
  through ``TorqueTables``), each flank on its own and held across the float band.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_load_following_mesh import LOADED_LTE, LOADED_STIFFNESS, RAMP, SPEED, _tables

import hypoid_mbs as hm
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.load_dependence import TorqueTables, mesh_at_torque
from hypoid_mbs.solvers.multibody.drive import TorqueProfile
from hypoid_mbs.solvers.multibody.load_following_mesh import FloatMeshVector, mesh_paths
from hypoid_mbs.solvers.multibody.simulate import simulate_load_change

RAMP_TORQUES = [1000.0, 2000.0, 3000.0]
GEOMETRY_RAMP = TorqueProfile.ramp(1500.0, 2500.0, 0.5, t_start=0.05)
TURN_DEG = [-8.0, 0.0, 10.0]  # the drive normal turned about the tooth trace, per torque
SHIFT_MM = np.array([1.0, -0.8, 0.6])  # the mesh point's move per 1000 N m


def _turned(n, about, angle_deg):
    """n turned about the unit vector ``about`` (Rodrigues, written here)."""
    a = math.radians(angle_deg)
    return (n * math.cos(a) + np.cross(about, n) * math.sin(a)
            + about * (about @ n) * (1.0 - math.cos(a)))


def _with_geometry(tables: TorqueTables, points, lines) -> TorqueTables:
    return TorqueTables(tables.torques_nm, tables.coefficients, tables.mean_stiffness,
                        tables.sources, tables.extrapolate, np.asarray(points, float),
                        np.asarray(lines, float))


@pytest.fixture(scope="module")
def geo(seed):
    return hm.hypoid_geometry(seed)


@pytest.fixture(scope="module")
def turning(seed, geo):
    """The LTE and k_bar of test_load_following_mesh's ramp tables, and a normal that turns by
    18 deg and a mesh point that moves by 2.8 mm over 1000..3000 N m."""
    base = _tables(seed, RAMP_TORQUES, LOADED_LTE, LOADED_STIFFNESS)
    points = [geo.mean_point + 1e-3 * SHIFT_MM * (t / 1000.0 - 2.0) for t in RAMP_TORQUES]
    lines = [_turned(geo.line_of_action, geo.tooth_trace, a) for a in TURN_DEG]
    return _with_geometry(base, points, lines)


def test_per_step_mesh_path_equals_the_tables(seed, geo, turning):
    drive, coast = mesh_paths(turning, geo, 1000.0, 3000.0)
    assert coast is None  # no coast rows
    for torque in np.linspace(1000.0, 3000.0, 29):
        point, line = drive.at(torque)
        np.testing.assert_allclose(point, turning.mesh_point(torque), rtol=1e-13)
        np.testing.assert_allclose(line, turning.line_of_action(torque), rtol=0, atol=1e-14)
    assert drive.at(500.0) == drive.at(1000.0)
    # the per-step rebuild on floats is the geometry's mesh_vector_at to round-off
    rng = np.random.default_rng(7)
    vector = FloatMeshVector(geo)
    for _ in range(20):
        point = geo.mean_point + 0.01 * rng.standard_normal(3)
        n = rng.standard_normal(3)
        n /= np.linalg.norm(n)
        np.testing.assert_allclose(vector(point, n), geo.mesh_vector_at(n, point), rtol=0,
                                   atol=1e-15)
    # with coast rows: each flank's own path, held at its innermost row across float
    both = TorqueTables(np.array([-2000.0, -500.0, 800.0, 2500.0]),
                        np.tile(turning.coefficients[0], (4, 1)), np.full(4, 2.5e8),
                        ("t",) * 4, mesh_points=np.tile(geo.mean_point, (4, 1)) + 1e-3 * (
                            np.arange(4)[:, None] * SHIFT_MM),
                        lines_of_action=np.array([
                            _turned(geo.coast_line_of_action, geo.tooth_trace, -3.0),
                            geo.coast_line_of_action, geo.line_of_action,
                            _turned(geo.line_of_action, geo.tooth_trace, 4.0)]))
    drive, coast = mesh_paths(both, geo, -2000.0, 2500.0)
    for torque in (-2000.0, -1100.0, -500.0):
        np.testing.assert_allclose(coast.at(torque)[1], both.line_of_action(torque), atol=1e-14)
    for torque in (800.0, 1700.0, 2500.0):
        np.testing.assert_allclose(drive.at(torque)[1], both.line_of_action(torque), atol=1e-14)
    assert np.array_equal(drive.at(-300.0)[1], drive.at(800.0)[1])
    assert np.array_equal(coast.at(300.0)[1], coast.at(-500.0)[1])


def test_a_table_normal_against_the_flank_is_refused(seed, geo, turning):
    bad = _with_geometry(turning, turning.mesh_points, -turning.lines_of_action)
    with pytest.raises(HypoidInputError, match="drive flank's sign"):
        simulate_load_change(seed, SPEED, RAMP, mesh="tables", tables=bad)


def test_constant_torque_mean_force_is_the_torque_over_the_shifted_arm(seed, geo, turning):
    torque = 1500.0
    # the linear (rigid-body) mesh phase: with the pinion's own angle the phase modulation
    # adds a second-order mean force of ~1e-6 F_n_bar (the fixed mesh's too, measured), which
    # is not statics; the start transient is below 2e-7 after 0.3 s (measured 3e-5 at 0.15 s)
    run = simulate_load_change(seed, SPEED, TorqueProfile((0.0,), (torque,)),
                               settle_time_s=0.3, mesh="tables", tables=turning,
                               mesh_phase="rigid")
    # the arm of the tables' line of action through their mesh point at 1500 N m, by hand
    r, n = turning.mesh_point(torque), turning.line_of_action(torque)
    lam_g = r[0] * n[1] - r[1] * n[0]  # (r x n) . Z, gear axis through the origin
    assert abs(lam_g / geo.lambda_g - 1.0) > 5e-3  # far from the geometry's arm
    # whole mesh cycles of the last 0.05 s: their mean holds no mesh harmonic
    n_cycle = round(1.0 / (seed.gear_set.teeth_pinion * SPEED / 60.0 * run.time_step))
    tail = run.mesh_force[-(n_cycle * (round(0.05 / run.time_step) // n_cycle)):]
    assert np.mean(tail) == pytest.approx(torque / lam_g, rel=1e-6)


def test_slow_ramp_with_a_turning_line_of_action_follows_the_map(seed, turning):
    """1500 -> 2500 N m in 0.5 s (2000 N m/s, half test_load_following_mesh's rate): the
    normal's turn moves the gear-bearing mode against the mesh frequency at SPEED, and the
    response lags its steady value in proportion to the ramp rate (measured with this table
    over 1000 -> 3000 N m: 2.4 % at 4000 N m/s, 1.4 % at 2000 N m/s; here 0.5 %), a
    resonance passage the quasi-static map does not describe."""
    r = simulate_load_change(seed, SPEED, GEOMETRY_RAMP, settle_time_s=0.0, mesh="tables",
                             tables=turning)
    # every 8th cycle away from the ramp's kinks (5 time constants of the speed loop)
    keep = np.flatnonzero((r.cycle_times_s > 0.15) & (r.cycle_times_s < 0.5))[::8]
    assert keep.size > 15 and np.ptp(r.cycle_torques_nm[keep]) > 650.0
    expected, frozen = [], []
    start = turning.excitation(GEOMETRY_RAMP.initial)
    # a connector that kept the start torque's mesh point and normal
    kept = TorqueTables(turning.torques_nm, turning.coefficients, turning.mean_stiffness,
                        turning.sources, mesh_points=np.tile(start.mesh_point, (3, 1)),
                        lines_of_action=np.tile(start.line_of_action, (3, 1)))
    for j in keep:
        torque, speed = r.cycle_torques_nm[j], r.cycle_speeds_rpm[j]
        s, exc = mesh_at_torque(seed, torque, "tables", turning)
        expected.append(hm.dynamic_load_factor(s, [speed], excitation=exc,
                                               bearings=False).kv[0])
        frozen.append(hm.dynamic_load_factor(s, [speed], excitation=kept.excitation(torque),
                                             bearings=False).kv[0])
    expected, frozen = np.array(expected), np.array(frozen)
    # a connector that kept its start vector would fail the tolerance below (by 1.9 %)
    assert np.max(np.abs(frozen / expected - 1.0)) > 0.015
    # 1 %: as test_load_following_mesh's ramp (trapezoidal warping 0.08 %, the ramp's
    # quasi-static lag and the tables read half a mesh cycle late)
    np.testing.assert_allclose(r.kv[keep], expected, rtol=0.01)
