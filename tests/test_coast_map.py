"""The coast side of the operating map: negative torque = the coast flank.

Independent results checked:
- the coast-flank linear model's mesh vector against the coast normal built here by hand
  from the pitch-plane frame (n_c = -cos(alpha_nC) w - sin(alpha_nC) N, w the in-plane normal
  to the trace), projected on each member's frame, and the rotation radii against the closed
  forms r cos(alpha_nC) cos(beta) of the pitch cones;
- the static mesh force on coast against |T_L| / |lambda_c,g| (closed form, moment balance of
  the gear), and the gear bearings' reaction along n_c (force balance);
- the coast map at a torque against ``dynamic_load_factor`` built on the coast flank (the same
  solver by a second route), and against Exudyn's two-flank mesh with backlash running on the
  coast flank (a second solver);
- the tooth pairs on coast: the contact ratio from ISO 10300's formulas at the coast flank's
  effective angle (ISO 23509: alpha_eC = alpha_dC at f_alim = 1) and the pitch errors seen
  from the teeth's other side (sign flipped, scaled by the coast rotation radius).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from click.testing import CliRunner

import hypoid_mbs as hm
from hypoid_mbs.cli.main import main
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.excitation import mesh_excitation
from hypoid_mbs.mesh.load_dependence import check_torques, mesh_at_torque, scenario_at_torque
from hypoid_mbs.mesh.tooth_pairs import (
    EFFECTIVE_FACE_WIDTH_SHARE,
    contact_ratio,
    tooth_pair_mesh,
    virtual_contact_ratios,
)
from hypoid_mbs.model.linear_model import GEAR_TRANSLATIONS, TG, TP, linear_model
from hypoid_mbs.parameters.scenario import Load, scenario_from_dict
from hypoid_mbs.solvers.analytic.operating_map import operating_map

SPEEDS = np.linspace(500.0, 12000.0, 60)


def _coast(seed, torque=-2000.0):
    return seed.replace(load=Load(load_torque=torque))


def _alpha_coast(s) -> float:
    """alpha_nC = alpha_dC - f_alim alpha_lim (ISO 23509), from the scenario's inputs."""
    g = s.gear_set
    cones = hm.hypoid_geometry(s).cones
    return g.design_angle_coast - g.limit_pressure_angle_factor * cones.limit_pressure_angle


def test_coast_mesh_vector_from_the_coast_normal(seed):
    c = _coast(seed)
    model = linear_model(c, flank="coast")
    geo = model.geometry
    alpha_c = _alpha_coast(seed)
    # The pitch-plane frame: N, the trace, and w = the in-plane normal to the trace on the
    # drive flank's side (n . w = cos alpha_nD > 0).
    N, trace = geo.pitch_plane_normal, geo.tooth_trace
    w = np.cross(N, trace)
    w /= np.linalg.norm(w)
    w *= np.sign(w @ geo.line_of_action)
    n_c = -math.cos(alpha_c) * w - math.sin(alpha_c) * N
    p, g = geo.pinion, geo.gear
    by_hand = np.array([
        0.0, np.cross(geo.mean_point - p.center, n_c) @ p.axis,
        n_c @ p.tangential, n_c @ p.radial, n_c @ p.axis,
        -(np.cross(geo.mean_point - g.center, n_c) @ g.axis),
        -(n_c @ g.tangential), -(n_c @ g.radial), -(n_c @ g.axis), 0.0])
    # Unit vectors from a few products: 1e-12.
    np.testing.assert_allclose(model.mesh_vector, by_hand, rtol=0, atol=1e-12)
    cones = geo.cones
    # Rotation radii, closed forms of the pitch cones: the coast flank turns both backwards.
    assert model.mesh_vector[TP] == pytest.approx(
        -cones.pinion_mean_radius * math.cos(alpha_c) * math.cos(cones.spiral_angle_pinion),
        rel=1e-12)
    assert -model.mesh_vector[TG] == pytest.approx(
        -cones.gear_mean_radius * math.cos(alpha_c) * math.cos(cones.spiral_angle_gear),
        rel=1e-12)
    # Default: the drive flank, as before (the geometry's drive vector, exactly).
    drive = linear_model(seed)
    assert drive.flank == "drive" and model.flank == "coast"
    np.testing.assert_array_equal(drive.mesh_vector, geo.mesh_vector)


@pytest.mark.parametrize("torque", [-300.0, -2000.0])
def test_static_mesh_force_on_coast_is_torque_over_coast_radius(seed, torque):
    model = linear_model(_coast(seed, torque), flank="coast")
    cones = model.geometry.cones
    lam_cg = cones.gear_mean_radius * math.cos(_alpha_coast(seed)) * math.cos(
        cones.spiral_angle_gear)
    f_c = abs(torque) / lam_cg
    # Moment balance of the gear: 1e-9 as the drive flank's static test (one linear solve).
    assert model.static_mesh_force == pytest.approx(f_c, rel=1e-9)
    assert model.static_mesh_deflection > 0.0  # the coast flank is compressed
    # Force balance of the gear: its bearings carry F_c along n_c (member frame t, r, a).
    geo = model.geometry
    frame = np.vstack([geo.gear.tangential, geo.gear.radial, geo.gear.axis])
    g = list(GEAR_TRANSLATIONS)
    bearing = np.diag(model.Ks)[g] * model.static_state[g]
    np.testing.assert_allclose(bearing, f_c * (frame @ geo.coast_line_of_action),
                               rtol=1e-9, atol=1e-9 * f_c)
    # The map's coast rows carry the same force (closed form again).
    m = operating_map(seed, [torque], SPEEDS[:4], mesh="scenario")
    assert m.static_mesh_force[0] == pytest.approx(f_c, rel=1e-9)


def test_flank_choice_is_checked(seed):
    with pytest.raises(HypoidInputError, match="load_torque_nm.*< 0 on the coast flank"):
        linear_model(seed, flank="coast")
    with pytest.raises(HypoidInputError, match="flank.*drive, coast"):
        linear_model(seed, flank="left")


def test_coast_map_row_is_the_coast_kv_curve(seed):
    t = -1200.0
    m = operating_map(seed, [t, -400.0, 400.0, -t], SPEEDS)
    s = scenario_at_torque(seed, t)
    mesh = tooth_pair_mesh(s, flank="coast")
    curve = hm.dynamic_load_factor(s, SPEEDS, excitation=mesh)
    # Same arithmetic on the same inputs: equal to round-off (1e-12 relative).
    np.testing.assert_allclose(m.kv[0], curve.kv, rtol=1e-12)
    np.testing.assert_allclose(m.max_kv[0], curve.max_kv, rtol=1e-12)
    for member, v in curve.bearing_kv.items():
        np.testing.assert_allclose(m.bearing_kv[member][0], v, rtol=1e-12)
    # The coast modes are those of the coast-flank model at the mesh's k_bar.
    st = dataclasses.replace(s.stiffness, mesh_mean=mesh.mean_stiffness)
    coast_model = linear_model(s.replace(stiffness=st), flank="coast")
    np.testing.assert_allclose(m.natural_frequencies_hz[0],
                               hm.modal_analysis(coast_model).frequencies_hz[1:], rtol=1e-12)
    # Premise: the flank matters (another line of action moves the modes and Kv by far more
    # than round-off): the coast and drive rows at |T| = 1200 N m differ.
    assert abs(m.max_kv[0] - m.max_kv[3]) > 1e-3
    assert list(m.flanks) == ["coast", "coast", "drive", "drive"]


def test_scenario_lte_on_coast_is_the_kinematic_error(seed):
    # A kinematic error e (the gear turned ahead by e / lambda_g) closes the coast flank by
    # rho e, rho = lambda_c,g / lambda_g = cos(alpha_nC) / cos(alpha_nD) (same r2, beta_2).
    _, exc = mesh_at_torque(seed, -1000.0, "scenario")
    rho = math.cos(_alpha_coast(seed)) / math.cos(hm.hypoid_geometry(seed).pressure_angle)
    np.testing.assert_allclose(exc.coefficients, -rho * mesh_excitation(seed).coefficients,
                               rtol=1e-12)
    assert exc.flank == "coast"


def test_exudyn_on_coast_follows_the_coast_map(seed):
    # Exudyn's Fourier mesh with backlash (its coast flank: own h_c, unloaded error -rho e,
    # the drive flank's k and c) under T_L = -2000 N m at 1500 rpm (off the resonances). Its
    # mesh-force harmonics against the analytic coast flank's: 1 %. At these settings (10
    # cycles after 0.2 s, default time step) the same comparison on the drive flank agrees to
    # 0.5 %, the time discretisation; the coast and drive harmonics differ by ~10 % at h = 1,
    # so 1 % tells the flanks apart.
    from hypoid_mbs.solvers.multibody.simulate import simulate_steady

    rpm, t = 1500.0, -2000.0
    s, exc = mesh_at_torque(seed, t, "scenario")
    run = simulate_steady(s, rpm, backlash_um=5.0, excitation=mesh_excitation(seed),
                          cycles=10, settle_time_s=0.2)
    assert run.complete and run.fn_max < 0.0  # coast contact throughout
    curve = hm.dynamic_load_factor(s, [rpm], excitation=exc)
    np.testing.assert_allclose(run.mesh_force_amplitudes, curve.mesh_force_amplitudes[0],
                               rtol=0.01)
    assert -run.mean_mesh_force == pytest.approx(curve.static_mesh_force, rel=1e-3)
    drive = hm.dynamic_load_factor(seed, [rpm])
    assert abs(drive.mesh_force_amplitudes[0, 0] / curve.mesh_force_amplitudes[0, 0] - 1) > 0.03


def test_coast_contact_ratio_takes_the_coast_angle(seed_raw):
    # A coast design angle of 22 deg against 19 on drive: at f_alim = 1 the coast flank's
    # effective angle is its design angle (ISO 23509), 22 deg exactly.
    seed_raw["gear_set"]["design_pressure_angle_coast_deg"] = 22.0
    s = scenario_from_dict(seed_raw)
    assert s.gear_set.limit_pressure_angle_factor == 1.0
    geo = hm.hypoid_geometry(s)
    drive, coast = contact_ratio(s, geo), contact_ratio(s, geo, "coast")
    c = geo.cones
    eps_a, eps_b, *_ = virtual_contact_ratios(
        (2 * c.pinion_mean_radius, 2 * c.gear_mean_radius), (c.pitch_angle_pinion,
                                                               c.pitch_angle_gear),
        (c.spiral_angle_pinion, c.spiral_angle_gear),
        (coast.mean_addendum_pinion, coast.mean_addendum_gear), coast.normal_module,
        math.radians(22.0), EFFECTIVE_FACE_WIDTH_SHARE * s.gear_set.face_width,
        c.spiral_angle_pinion - c.spiral_angle_gear, c.gear_offset_angle or 0.0)
    assert coast.total == pytest.approx(eps_a + eps_b, rel=1e-12)
    assert coast.transverse < drive.transverse  # a steeper flank: a shorter path of contact


def test_coast_pitch_errors_are_seen_from_the_other_side(seed_raw):
    seed_raw.setdefault("tooth_pairs", {})["pitch_errors"] = "iso17485"
    s = scenario_from_dict(seed_raw)
    c = _coast(s, -1500.0)
    drive = tooth_pair_mesh(s).pair_set
    coast_mesh = tooth_pair_mesh(c, flank="coast")
    coast = coast_mesh.pair_set
    geo = hm.hypoid_geometry(s)
    h_c = geo.coast_mesh_vector
    # A tooth ahead of its place closes its drive side and opens its coast side by the same
    # rotation: -lambda_c / lambda of the drive flank's error (1e-12: two products).
    np.testing.assert_allclose(coast.pinion_errors,
                               -abs(h_c[TP]) / geo.lambda_p * drive.pinion_errors, rtol=1e-12)
    np.testing.assert_allclose(coast.gear_errors,
                               -abs(h_c[TG]) / geo.lambda_g * drive.gear_errors, rtol=1e-12)
    assert np.any(drive.pinion_errors != 0.0)  # premise: there are errors to flip
    lam_cg = abs(h_c[TG])
    assert coast_mesh.static_mesh_force == pytest.approx(1500.0 / lam_cg, rel=1e-9)
    assert coast_mesh.flank == "coast"


@pytest.mark.parametrize(("torques", "match"), [
    ([-100.0, 0.0, 100.0], "float"), ([1e-9], "torques_nm.*1e-06 <= \\|T_L\\|"),
    ([100.0, -100.0], "increasing")])
def test_float_and_tiny_torques_are_refused(seed, torques, match):
    with pytest.raises(HypoidInputError, match=match):
        operating_map(seed, torques, SPEEDS[:3])


def test_both_flanks_in_one_map_command(tmp_path):
    out = tmp_path / "map.png"
    r = CliRunner().invoke(main, ["map", "seed", "--torques", "-300,-100,100,300",
                                  "--mesh", "scenario", "--points", "30", "--plot", str(out),
                                  "--no-record"])
    assert r.exit_code == 0, r.output
    rows = [line for line in r.output.splitlines()
            if line.strip().startswith(("-300.0", "-100.0", "100.0", "300.0"))]
    assert len(rows) == 4 and all("coast" in x for x in rows[:2]) and all(
        "drive" in x for x in rows[2:])
    assert out.stat().st_size > 10_000
    assert (tmp_path / "map-campbell.png").stat().st_size > 10_000
    bad = CliRunner().invoke(main, ["map", "seed", "--torques", "-100,0,100"])
    assert bad.exit_code != 0 and "float" in bad.output


def test_check_torques_takes_both_flanks():
    np.testing.assert_array_equal(check_torques([-300, -100, 100, 300]),
                                  [-300.0, -100.0, 100.0, 300.0])


def test_coast_pairs_close_their_ease_off_with_load(seed):
    # The Done-when trend on the coast flank too: more loaded pairs as |T| grows (the ease-off
    # closes), and the LTE's shape changes (the second order's share of the first).
    torques = np.array([-3000.0, -1000.0, -300.0, -100.0, -30.0])
    m = operating_map(seed, torques, SPEEDS[:3])
    pairs = m.loaded_pairs
    assert np.all(np.diff(pairs) <= 0.0), pairs  # |T| falls along the array
    eps = contact_ratio(seed, hm.hypoid_geometry(seed), "coast").total
    assert pairs[-1] < eps - 0.2
    # full load: every engaged pair carries load (one sample per 1/256 cycle per boundary)
    assert pairs[0] == pytest.approx(eps, abs=2.0 / seed.tooth_pairs.samples_per_cycle)
    _, light = mesh_at_torque(seed, torques[-1])
    _, full = mesh_at_torque(seed, torques[0])
    ratio = [abs(x.coefficients[1]) / abs(x.coefficients[0]) for x in (light, full)]
    assert abs(ratio[0] - ratio[1]) > 0.05, ratio
