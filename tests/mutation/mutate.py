"""Mutation harness: do the tests fail when the physics is wrong?

Each mutation below is one small, meaningful physics error: (file, exact original snippet,
replacement, what it breaks, the tests aimed at it). For each, the tracked files (their
working-tree contents) are copied to a scratch directory, the snippet replaced there, and the
tests run with this interpreter and PYTHONPATH pointing at the scratch copy (the harness
checks that the scratch package is the one imported). A mutation is

* ``killed``        - a test aimed at what it breaks fails;
* ``incidental``    - the aimed tests pass but another test of the suite fails;
* ``survived``      - the whole suite passes;
* ``not applicable``- the original snippet is no longer found exactly once (the code
  changed: re-point the mutation).

Usage (from the repository root; not part of CI, about 5 min on 2 cores)::

    python tests/mutation/mutate.py            # every mutation: aimed tests, then the suite
    python tests/mutation/mutate.py --full     # always run the whole suite (pytest -x -q)
    python tests/mutation/mutate.py --only mesh_damper_exudyn --only bearing_damper_dropped
    python tests/mutation/mutate.py --list
    python tests/mutation/mutate.py --check    # dry: every snippet found once, aimed tests exist

Exit status 0 only if every applicable mutation is killed by an aimed test.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


@dataclass(frozen=True)
class Mutation:
    name: str
    path: str  # file inside the repository
    original: str | tuple[str, ...]  # exact snippet(s), each must occur once
    replacement: str | tuple[str, ...]  # one per original snippet, applied together
    breaks: str  # the physics it breaks
    aimed: tuple[str, ...]  # pytest node ids aimed at it


M = Mutation
G, PC = "hypoid_mbs/geometry/hypoid.py", "hypoid_mbs/geometry/pitch_cones.py"
LM, MO = "hypoid_mbs/model/linear_model.py", "hypoid_mbs/model/modal.py"
EX, TPR = "hypoid_mbs/mesh/excitation.py", "hypoid_mbs/mesh/tooth_pairs.py"
PE, SS = "hypoid_mbs/mesh/pitch_errors.py", "hypoid_mbs/solvers/analytic/steady_state.py"
MR, HB = "hypoid_mbs/model/complex_modes.py", \
    "hypoid_mbs/solvers/analytic/harmonic_balance.py"
FL, EM = "hypoid_mbs/solvers/analytic/floquet.py", "hypoid_mbs/solvers/empirical.py"
ME, MF = "hypoid_mbs/solvers/multibody/mesh_element.py", \
    "hypoid_mbs/solvers/multibody/mesh_force.py"
MD, DA = "hypoid_mbs/model/mesh_dynamics.py", "hypoid_mbs/model/damping.py"
TE, CA = "hypoid_mbs/solvers/analytic/transmission_error.py", \
    "hypoid_mbs/solvers/analytic/campbell.py"
SE, BK = "hypoid_mbs/studies/sensitivity.py", "hypoid_mbs/studies/batch_kv.py"
EM_, OT = "hypoid_mbs/model/elastic_modes.py", "hypoid_mbs/results/order_tracks.py"
SC, FA = "hypoid_mbs/solvers/analytic/stability_chart.py", "hypoid_mbs/geometry/flank_angles.py"
SIM, TPC = "hypoid_mbs/solvers/multibody/simulate.py", \
    "hypoid_mbs/solvers/multibody/tooth_pair_connector.py"
T_GEO = "tests/test_independent_geometry.py"
T_MOD = "tests/test_independent_modes.py"
T_AN = "tests/test_independent_analytic.py"
T_EXU = "tests/test_independent_exudyn.py"
T_TP = "tests/test_independent_tooth_pairs.py"
T_EMP = "tests/test_independent_empirical.py"
T_PIN = "tests/test_regression_pins.py"
T_F3 = "tests/test_iso23509_example.py"
T_CO = "tests/test_coast_flank.py"
T_FA, T_CR = "tests/test_flank_angles.py", "tests/test_contact_ratio.py"

MUTATIONS: tuple[Mutation, ...] = (
    # ---- geometry ---------------------------------------------------------------------------
    M("separating_component_sign", G,
      "n = math.cos(alpha) * w - math.sin(alpha) * normal",
      "n = math.cos(alpha) * w + math.sin(alpha) * normal",
      "the line of action pulls the members together (sin alpha_n term of n)",
      (f"{T_GEO}::test_spiral_bevel_limit_mesh_vector",)),
    M("gear_radial_sign", G,
      "-(n @ g.radial)", "(n @ g.radial)",
      "gear radial component of the mesh vector (opposite in sign to the pinion's)",
      (f"{T_GEO}::test_spiral_bevel_limit_mesh_vector",)),
    M("spiral_hand", G,
      "HAND = 1.0", "HAND = -1.0",
      "hand of spiral: the axial/radial thrusts of the drive flank swap sign",
      (f"{T_GEO}::test_spiral_bevel_limit_mesh_vector",)),
    M("pinion_rotation_radius_gear_axis", G,
      "float(np.cross(point - center_p, n) @ X_AXIS))",
      "float(np.cross(point, n) @ X_AXIS))",
      "lambda_p taken about the wrong axis position (moment arm)",
      (f"{T_GEO}::test_spiral_bevel_limit_mesh_vector",)),
    M("mean_point_pinion_radius", PC,
      "math.cos(g.spiral_angle_gear) / math.cos(g.spiral_angle_pinion)",
      "math.cos(g.spiral_angle_pinion) / math.cos(g.spiral_angle_gear)",
      "mean-point pinion radius no longer conjugate (r2 cos b2 = u r1 cos b1)",
      (f"{T_GEO}::test_mean_point_mode_is_conjugate",)),
    M("rho_lim_sin_for_tan", PC,
      "rho = (math.tan(beta_p) - math.tan(beta_g))",
      "rho = (math.sin(beta_p) - math.sin(beta_g))",
      "ISO 23509 limit curvature radius (pitch angles 18 -> 12 deg)",
      (f"{T_F3}::test_annex_f3_method1_chain",)),
    M("pitch_plane_offset_angle", PC,
      "math.sin(eta) / math.cos(gamma_p)", "math.sin(eta) * math.cos(gamma_p)",
      "pitch-plane offset angle eps' of the cone pair (cones no longer tangent/conjugate)",
      ("tests/test_geometry.py::test_basic_tooth_trace_angles_equal_offset_angle",)),
    # ---- model ------------------------------------------------------------------------------
    M("equivalent_mass_gear_inertia", LM,
      "geometry.lambda_g**2 / s.mass.gear_inertia",
      "geometry.lambda_g**2 / s.mass.pinion_inertia",
      "equivalent mesh mass m_e, hence the mesh damper c = 2 zeta sqrt(k m_e)",
      (f"{T_AN}::test_reduced_single_dof_damping_ratio",)),
    M("support_damper_uses_k_over_m", LM,
      "2 * d.support_ratio * math.sqrt(k * mass)",
      "2 * d.support_ratio * math.sqrt(k / mass)",
      "support dampers: c = 2 zeta sqrt(k m)",
      (f"{T_MOD}::test_decoupled_support_modes_damping_ratio",)),
    M("shaft_damper_inertia", LM,
      "math.sqrt(k * j1 * j2 / (j1 + j2))", "math.sqrt(k * j1)",
      "shaft damper with the wrong inertia (J1 J2 / (J1 + J2))",
      (f"{T_MOD}::test_shaft_mode_damping_ratio",)),
    M("rigid_mode_ratio", LM,
      "ratio = np.asarray(lambda_p / lambda_g, dtype=float)",
      "ratio = np.asarray(lambda_g / lambda_p, dtype=float)",
      "rigid-body mode of the chain (speed ratio) and the static state bordered on it",
      ("tests/test_linear_model.py::test_rigid_body_mode_does_not_strain_the_mesh",)),
    M("input_torque_ratio", LM,
      "t_in = t_load * lam_p / lam_g",
      "t_in = t_load * lam_g / lam_p",
      "input torque no longer balances T_L (static load not self-equilibrated)",
      ("tests/test_linear_model.py::test_static_mesh_force_is_torque_over_lambda_g",)),
    M("modal_labels_swapped", MO,
      '"pinion bearings": "pinion bearing", "gear bearings": "gear bearing"',
      '"pinion bearings": "gear bearing", "gear bearings": "pinion bearing"',
      "mode labels: the 405 Hz mode reads 'pinion bearing'",
      (f"{T_MOD}::test_decoupled_support_modes_closed_form",)),
    M("kinetic_split_swapped", MO,
      '"pinion torsion": (TP,), "pinion bearings": PINION_TRANSLATIONS,',
      '"pinion torsion": (TP,), "pinion bearings": GEAR_TRANSLATIONS,',
      "kinetic energy split: gear translations booked as pinion bearings",
      (f"{T_MOD}::test_decoupled_support_modes_closed_form",)),
    M("bearing_strain_swapped", MO,
      ("zip(kp, PINION_TRANSLATIONS", "zip(kg, GEAR_TRANSLATIONS"),
      ("zip(kg, GEAR_TRANSLATIONS", "zip(kp, PINION_TRANSLATIONS"),
      "pinion and gear bearing strain energies swapped (405 Hz mode reads 'pinion bearing')",
      (f"{T_MOD}::test_decoupled_support_modes_closed_form",)),
    M("strain_split_gear_k", MO,
      "zip(kg, GEAR_TRANSLATIONS", "zip(kp, GEAR_TRANSLATIONS",
      "gear bearing strain energy with the pinion's support stiffness",
      ("tests/test_modal.py::test_element_strain_energies_sum_to_modal_strain_energy",)),
    M("resonance_speed_harmonic", MO,
      "float(60.0 * f[j] / (h * z_p))", "float(60.0 * f[j] * h / z_p)",
      "pinion speed at which mesh harmonic h excites a mode",
      (f"{T_MOD}::test_resonance_speeds_excite_the_mode",)),
    # ---- excitation -------------------------------------------------------------------------
    M("lte_phase_sign", EX,
      "complex(math.cos(p), math.sin(p))", "complex(math.cos(p), -math.sin(p))",
      "LTE phases: A cos(n phi + p) becomes A cos(n phi - p)",
      (f"{T_AN}::test_lte_with_phases_is_the_cosine_series",)),
    M("lte_derivative_factor", EX,
      "1j * self.harmonics * self.coefficients", "self.harmonics * self.coefficients",
      "dLTE/dphi loses its quarter-period phase",
      ("tests/test_excitation_fourier.py::test_derivative_matches_central_difference",)),
    # ---- analytic solver --------------------------------------------------------------------
    M("mesh_force_forgets_lte", SS,
      "P = z * (out[..., 0] - md.coefficients)", "P = z * out[..., 0]",
      "dynamic mesh force k (delta - e): e dropped",
      (f"{T_AN}::test_reduced_single_dof_force_at_resonance",)),
    M("mesh_impedance_sign", MD,
      "self.model.mesh_stiffness + 1j * omega * self.model.mesh_damping",
      "self.model.mesh_stiffness - 1j * omega * self.model.mesh_damping",
      "mesh damper force in the excitation/force (k + i Omega c)",
      (f"{T_AN}::test_reduced_single_dof_force_at_resonance",)),
    M("bearing_damper_dropped", SS,
      "B = (md.bearing_stiffness + 1j * omega[..., None] * md.bearing_damping) * out[..., 1:]",
      "B = md.bearing_stiffness * out[..., 1:]",
      "dynamic bearing force without its damper c x'",
      (f"{T_AN}::test_bearing_factor_against_direct_solve",)),
    M("bearing_k_c_swapped", MD,
      ("bearing_stiffness=np.diag(model.Ks)[list(dofs)],",
       "bearing_damping=np.diag(model.Cs)[list(dofs)],"),
      ("bearing_stiffness=np.diag(model.Ks)[list(dofs[3:] + dofs[:3])],",
       "bearing_damping=np.diag(model.Cs)[list(dofs[3:] + dofs[:3])],"),
      "pinion and gear support k, c swapped in the dynamic bearing force",
      (f"{T_AN}::test_bearing_factor_against_direct_solve",)),
    M("complex_modes_participation", MR,
      "force_participation=V_inv[:, m:] @ phi_e.T",
      "force_participation=V_inv[:, :m] @ phi_e.T",
      "complex-mode superposition (left eigenvectors' velocity block)",
      (f"{T_AN}::test_reduced_single_dof_force_at_resonance",)),
    M("complex_modes_damping_sign", MR,
      "[-np.diag(lam), -ce]", "[-np.diag(lam), ce]",
      "damping enters the first-order modes with the wrong sign",
      (f"{T_AN}::test_reduced_single_dof_damping_ratio",)),
    # ---- Hill / Floquet ---------------------------------------------------------------------
    M("hill_damper_forcing", HB,
      "np.outer(ke_n + 1j * n * w0 * c_mesh * e_n, h)", "np.outer(ke_n, h)",
      "Hill's right-hand side without the damper's c e' forcing",
      ("tests/test_harmonic_balance.py::test_constant_stiffness_equals_lti",)),
    M("floquet_rk4_stage", FL,
      "k3 = a1 @ (Y + 0.5 * dt * k2)", "k3 = a1 @ (Y + dt * k2)",
      "monodromy integration (RK4 stage) -> wrong multipliers",
      (f"{T_AN}::test_floquet_without_variation_equals_complex_modes",)),
    M("floquet_damping_dropped", FL,
      "base = np.block([[np.zeros((m, m)), np.eye(m)], [-np.diag(lam), -D]])\n    lower",
      "base = np.block([[np.zeros((m, m)), np.eye(m)], [-np.diag(lam), 0 * D]])\n    lower",
      "monodromy without damping: multipliers on the unit circle",
      (f"{T_AN}::test_floquet_without_variation_equals_complex_modes",)),
    # ---- multibody --------------------------------------------------------------------------
    M("mesh_damper_exudyn", ME,
      "fn = k * (delta - e) + c * (delta_t - de * zp * q_t[3])",
      "fn = k * (delta - e)",
      "Exudyn's (fast) mesh connector without its damper",
      (f"{T_EXU}::test_kv_at_the_mesh_mode_resonance", f"{T_EXU}::test_power_balance")),
    M("mesh_damper_generic", MF,
      "return k * gap + c * rate, k, c", "return k * gap, k, c",
      "the generic mesh force law (contact loss, tables) without its damper",
      (f"{T_EXU}::test_scalar_force_law_with_phases_equals_the_series",)),
    M("scalar_lte_phase", MF,
      "e += a * cn - b * sn", "e += a * cn + b * sn",
      "the user function's LTE with phased harmonics",
      (f"{T_EXU}::test_scalar_force_law_with_phases_equals_the_series",)),
    M("exudyn_lte_phase_fast", ME,
      "e = a1 * c1 - b1 * s1 + a2 * c2", "e = a1 * c1 + b1 * s1 + a2 * c2",
      "the fast connector's LTE with a phased first harmonic",
      (f"{T_EXU}::test_phased_lte_against_analytic",)),
    M("exudyn_bearing_damper_output", SIM,
      "np.diag(model.Ks)[d] * X[:, d] + np.diag(model.Cs)[d] * V[:, d]",
      "np.diag(model.Ks)[d] * X[:, d]",
      "Exudyn's reported bearing forces without the damper",
      (f"{T_EXU}::test_bearing_forces_against_analytic",)),
    M("phasor_fit_conjugate", SIM,
      "return float(coef[0]), coef[1::2] - 1j * coef[2::2]",
      "return float(coef[0]), coef[1::2] + 1j * coef[2::2]",
      "Exudyn's mesh-force phasors conjugated (phase sign)",
      (f"{T_EXU}::test_kv_at_the_mesh_mode_resonance",)),
    # ---- tooth pairs, pitch errors ----------------------------------------------------------
    M("contact_ratio_without_cos_beta", TPR,
      "eps_a = g_va * math.cos(beta_v) /", "eps_a = g_va /",
      "transverse contact ratio without cos beta_v (transverse base pitch)",
      (f"{T_TP}::test_transverse_contact_ratio_by_a_second_method",
       f"{T_CR}::test_tr10300_30_sample1_spiral_bevel")),
    M("face_ratio_sin", TPR,
      "eps_b = b_v_eff * math.sin(beta_v)", "eps_b = b_v_eff * math.tan(beta_v)",
      "face contact ratio (b sin beta / (pi m_n))",
      (f"{T_TP}::test_face_contact_ratio_by_a_second_method",
       f"{T_CR}::test_tr10300_30_sample1_spiral_bevel")),
    M("virtual_diameter_sin_delta", TPR,
      "d_v = dm / math.cos(d)", "d_v = dm / math.sin(d)",
      "virtual pitch diameter d_m / sin(delta) (a cone distance) for d_m / cos(delta) (A.1)",
      (f"{T_CR}::test_tr10300_30_sample1_spiral_bevel",)),
    M("full_face_width", TPR,
      "b2_eff = (EFFECTIVE_FACE_WIDTH_SHARE * g.face_width",
      "b2_eff = (1.0 * g.face_width",
      "face contact ratio of the full face width b, not b_2,eff = 0.85 b (A.2.4)",
      (f"{T_CR}::test_tr10300_30_sample2_end_to_end",)),
    M("virtual_face_width_offset_sign", TPR,
      "(b2_eff / math.cos(half) - g_va", "(b2_eff / math.cos(half) + g_va",
      "b_v,eff of a hypoid with the offset term's sign flipped (A.19)",
      (f"{T_CR}::test_tr10300_30_sample2_hypoid_published_inputs",)),
    M("contact_ratio_generated_angle", TPR,
      "alpha_e = flanks.effective_drive if", "alpha_e = flanks.generated_drive if",
      "virtual gears at the generated, not the effective, pressure angle",
      (f"{T_CR}::test_tr10300_30_sample2_end_to_end",)),
    M("drive_line_of_action_design_angle", G,
      "alpha = flanks.generated_drive", "alpha = flanks.design_drive",
      "the drive flank's line of action at the design angle, not the generated one (ISO 23509)",
      (f"{T_FA}::test_seed_drive_line_of_action_takes_the_generated_angle",)),
    M("effective_drive_sign", FA,
      "return self.generated_drive - self.limit", "return self.generated_drive + self.limit",
      "effective drive angle alpha_nD + alpha_lim (ISO 23509: alpha_nD - alpha_lim)",
      (f"{T_FA}::test_tr10300_30_sample4_f_alim_zero",)),
    M("gear_pitch_errors_lambda_p", TPR,
      "ratio.mean_addendum_gear, geometry.lambda_g,",
      "ratio.mean_addendum_gear, geometry.lambda_p,",
      "gear pitch errors mapped to the line of action with lambda_p",
      (f"{T_TP}::test_one_gear_tooth_deviation_shifts_only_its_pairs",)),
    M("gear_error_index", TPR,
      "self.pinion_errors[j % z1] + self.gear_errors[j % z2]",
      "self.pinion_errors[j % z1] + self.gear_errors[(j + 1) % z2]",
      "pair j meets the wrong gear tooth",
      (f"{T_TP}::test_one_gear_tooth_deviation_shifts_only_its_pairs",)),
    M("iso17485_module_constant", PE,
      "(0.003 * d_mm + 0.3 * m_mm + 5.0)", "(0.003 * d_mm + 0.03 * m_mm + 5.0)",
      "ISO 17485 single pitch tolerance (module term)",
      (f"{T_TP}::test_single_pitch_tolerance_hand_values",)),
    M("iso17485_cumulative_diameter_constant", PE,
      "(0.025 * d_mm + 0.3 * m_mm + 19.0)", "(0.0025 * d_mm + 0.3 * m_mm + 19.0)",
      "ISO 17485 cumulative pitch tolerance (diameter term)",
      ("tests/test_pitch_tolerances.py::test_cumulative_pitch_tolerance_hand_values",)),
    M("pitch_draw_ignores_cumulative_tolerance", PE,
      "((f_pt, np.max(np.abs(f))), (big, cumulative_span(f)))", "((f_pt, np.max(np.abs(f))),)",
      "drawn pitch deviations scaled to f_ptT only (most 41-tooth draws then exceed F_pT)",
      ("tests/test_pitch_tolerances.py::"
       "test_uniform_single_pitch_draws_are_not_gears_of_the_grade_but_ours_are",)),
    M("hunting_rounding_bound_too_small", "hypoid_mbs/studies/hunting_maximum.py",
      "ROUNDING_FACTOR = 8.0", "ROUNDING_FACTOR = 0.001",
      "the single-precision samples' rounding bound below the FFT's actual error",
      ("tests/test_tolerance_hunting_bounds.py::"
       "test_single_precision_samples_stay_within_their_rounding_bound",)),
    M("hunting_cycle_maximum_drops_odd_cycle", "hypoid_mbs/studies/hunting_maximum.py",
      "            np.maximum(y[:, :1], x[:, 2 * half:], out=y[:, :1])\n",
      "            pass\n",
      "the per-phase bound U_k leaves out a part's last cycle (41 gear cycles: odd)",
      ("tests/test_tolerance_rotation_orders.py::"
       "test_hunting_maximum_equals_the_full_series_maximum",)),
    M("tolerance_grid_without_resonances", "hypoid_mbs/studies/tolerance.py",
      "    return np.union1d(n, extra[near])", "    return n",
      "tolerance Monte Carlo on the user's coarse grid alone (steps over the resonance peaks)",
      ("tests/test_tolerance.py::"
       "test_error_free_peak_on_the_default_grid_matches_a_fine_grid",)),
    M("pair_profile_mean", TPR,
      'PROFILE_MEAN = {"sine2": 0.5, "parabolic": 2.0 / 3.0}',
      'PROFILE_MEAN = {"sine2": 0.5, "parabolic": 0.5}',
      "parabolic pair stiffness scaled to the wrong mean mesh stiffness",
      ("tests/test_tooth_pairs.py::test_mean_stiffness_equals_k_bar_without_separation",)),
    M("three_pair_fraction", TPR,
      "s = (phi[:, None] - 2.0 * math.pi * j) / span",
      "s = (phi[:, None] - 2.0 * math.pi * j) / (2.0 * math.pi * self.pairs)",
      "engagement length of a pair no longer eps_g mesh cycles",
      (f"{T_TP}::test_three_pair_fraction_is_eps_minus_two",)),
    M("pair_damper_pulls", TPC,
      "if unilateral and f <= 0.0:", "if False:",
      "a compressed tooth pair's damper may pull (adhesion)",
      (f"{T_TP}::test_pair_damper_never_pulls",)),
    # ---- empirical --------------------------------------------------------------------------
    M("iso_method_c_exponent", EM,
      "x = 0.25 * (grade - 4.0) ** 0.667", "x = 0.25 * (grade - 5.0) ** 0.667",
      "ISO 10300-1:2023 Method C exponent X with the other edition's grade offset",
      ("tests/test_empirical.py::test_grade_6_constants_by_hand",)),
    M("outer_pitch_radius", EM,
      "gear.mean_radius + 0.5 * g.face_width * math.sin(gear.pitch_angle)",
      "gear.mean_radius + g.face_width * math.sin(gear.pitch_angle)",
      "outer (heel) pitch radius of the wheel, hence v_et2",
      (f"{T_EMP}::test_wheel_outer_pitch_radius_from_the_cone_distance",)),
    M("empirical_wheel_velocity_ratio", EM,
      "gear_outer_pitch_radius(scenario) * g.teeth_pinion / g.teeth_gear",
      "gear_outer_pitch_radius(scenario) * g.teeth_gear / g.teeth_pinion",
      "wheel's pitch-line velocity omega_2 r_e2 with omega_2 = Omega_p z2/z1 (z1/z2 inverted)",
      ("tests/test_empirical.py::test_curve_uses_the_wheels_outer_pitch_velocity",)),
    # ---- added with the standards fixes -----------------------------------------------------
    M("rho_lim_without_tan_beta_factors", PC,
      "-tan_alim * (math.tan(beta_p) / (big_p * tp) + math.tan(beta_g) / (big_g * tg))",
      "-tan_alim * (1.0 / (big_p * tp) + 1.0 / (big_g * tg))",
      "ISO 23509 rho_lim denominator without its tan(beta) factors (R_m1 off by 1.2 mm)",
      (f"{T_F3}::test_annex_f3_method1_chain",)),
    M("alpha_lim_sign", PC,
      "tan_alim = -(tp * tg / math.cos(eps)) * (",
      "tan_alim = (tp * tg / math.cos(eps)) * (",
      "ISO 23509 limit pressure angle with the wrong sign (F.3: alpha_lim = -2.253 deg)",
      (f"{T_F3}::test_annex_f3_method1_chain",)),
    M("coast_alpha_lim_sign", FA,
      "return self.design_coast - self.factor * self.limit",
      "return self.design_coast + self.factor * self.limit",
      "coast flank's generated pressure angle takes +alpha_lim (ISO 23509: alpha_nC = "
      "alpha_dC - f_alim alpha_lim)",
      (f"{T_CO}::test_coast_line_of_action_closed_forms",
       f"{T_FA}::test_tr10300_30_sample2_f_alim_one")),
    M("coast_mesh_vector_sign", G,
      "n_c = -math.cos(alpha_c) * w - math.sin(alpha_c) * normal",
      "n_c = -math.cos(alpha_c) * w + math.sin(alpha_c) * normal",
      "coast line of action pulls the members together (sin alpha_nC term of n_c)",
      (f"{T_CO}::test_coast_line_of_action_closed_forms",
       f"{T_CO}::test_static_balance_of_a_reversed_torque_uses_the_coast_vector")),
    M("contact_ratio_sum_form", TPR,
      'total, source = eps_a + eps_b, "iso10300"',
      'total, source = math.hypot(eps_a, eps_b), "iso10300"',
      "virtual contact ratio as the root sum of squares (AGMA 2003's modified contact ratio)"
      " again (ISO 10300-1 A.25: the sum)",
      (f"{T_CR}::test_default_is_the_sum", f"{T_CR}::test_tr10300_30_sample2_end_to_end")),
    M("pitch_error_sign", TPR,
      'sign = -1.0 if m.name == "pinion" else 1.0', "sign = 1.0",
      "pinion and gear pitch deviations mapped with the same sign (a pinion tooth ahead "
      "closes its pair's gap)",
      ("tests/test_pitch_error_sign.py::test_pinion_tooth_ahead_lowers_the_lte",)),
    M("mesh_clamp_damper_pulls", MF,
      ("(f, k, c) if f > 0.0 else (0.0, 0.0, 0.0)",
       "fn = np.maximum(np.where(gap > eps, fn, _onset(k, c, gap, rate, eps)), 0.0)"),
      ("(f, k, c)",
       "fn = np.where(gap > eps, fn, np.maximum(_onset(k, c, gap, rate, eps), 0.0))"),
      "unilateral mesh: the damper may pull a compressed mesh (no clamp at Fn = 0)",
      (f"{T_CO}::test_contact_loss_never_pulls",)),
    M("modal_damping_factor_two", DA,
      "(Mphi * (2.0 * zeta * omega)) @ Mphi.T", "(Mphi * (zeta * omega)) @ Mphi.T",
      "modal damping matrix with zeta_j omega_j instead of 2 zeta_j omega_j",
      ("tests/test_damping_report.py::test_modal_model_gives_the_entered_ratios_back",)),
    # ---- added with the input hardening -----------------------------------------------------
    M("elastic_subspace_not_mass_orthogonal", EM_,
      'y0 = np.einsum("...ji,...j->...i", L, phi0)', "y0 = phi0",
      "elastic modes on the Euclidean, not the M-orthogonal, complement of the kinematic "
      "rigid-body mode",
      ("tests/test_hardening.py::test_elastic_subspace_of_a_two_mass_chain",)),
    # ---- added with the NVH views and design studies ----------------------------------------
    M("dte_angular_lambda_p", TE,
      "lambda_g=abs(float(md.model.mesh_vector[TG]))",
      "lambda_g=abs(float(md.model.mesh_vector[TP]))",
      "angular transmission error at the gear divided by lambda_p instead of lambda_g",
      ("tests/test_transmission_error.py::test_angular_te_at_the_gear",)),
    M("campbell_mesh_order", CA,
      "float(h * teeth_pinion)", "float(teeth_pinion)",
      "Campbell crossing speed of mesh harmonic h at 60 f / z_p instead of 60 f / (h z_p)",
      ("tests/test_campbell.py::test_crossing_speeds_are_60_f_over_h_zp",)),
    M("sensitivity_mass_term_sign", SE,
      '- lam[:, None] * np.einsum("ij,pik,kj->jp", phi, dM, phi))',
      '+ lam[:, None] * np.einsum("ij,pik,kj->jp", phi, dM, phi))',
      "eigenvalue derivative phi^T (dK + lambda dM) phi (a mass raises the frequency)",
      ("tests/test_sensitivity.py::test_frequency_derivatives_match_central_differences",)),
    M("batch_support_damper", BK,
      'return k_b, 2 * p["zs"][:, None] * np.sqrt(k_b * mass)',
      'return k_b, 2 * p["zs"][:, None] * np.sqrt(k_b / mass)',
      "batch Kv solver's support dampers c = 2 zeta sqrt(k / m) (a wrong damping entry)",
      ("tests/test_batch_kv.py::test_kv_curves_equal_the_public_path",)),
    # (Inverting lambda_p/lambda_g in the batch solver's bordering mode phi0 is an equivalent
    # mutation: with a self-equilibrated load the multiplier vanishes and h^T X_bar does not
    # depend on the border. The input torque that equilibrates T_L does.)
    M("batch_input_torque_ratio", BK,
      'F[:, TM] = p["TL"] * p["lp"] / p["lg"]', 'F[:, TM] = p["TL"] * p["lg"] / p["lp"]',
      "batch Kv solver's input torque T_L lambda_p/lambda_g inverted (load not "
      "self-equilibrated, static mesh force wrong)",
      ("tests/test_batch_kv.py::test_kv_curves_equal_the_public_path",)),
    M("order_track_hann_gain", OT,
      "* (\n        2.0 / hann.sum())", "* (\n        1.0 / hann.sum())",
      "order-track amplitudes without the one-sided factor 2 of the Hann-window gain",
      ("tests/test_order_tracks.py::test_synthetic_orders_are_recovered",)),
    M("stability_resonance_order", SC,
      "n = 60.0 * (a.frequency_hz + b.frequency_hz) / (p * z_p)",
      "n = 60.0 * (a.frequency_hz + b.frequency_hz) / z_p",
      "parametric resonances f_m = (f_i + f_j) / p labelled without their order p",
      ("tests/test_stability_chart.py::test_tongue_centres_at_2_fj_over_p",)),
    # ---- added with one answer per path (damping-coupled sensitivities, stacked studies) ----
    M("sensitivity_support_damper_dk_factor_two", SE,
      "dC[p] += zs * math.sqrt(mass / k) * u", "dC[p] += 2.0 * zs * math.sqrt(mass / k) * u",
      "dc/dk of a support damper c = 2 zeta sqrt(k m) twice zeta sqrt(m/k)",
      ("tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences",)),
    M("sensitivity_shaft_damper_dj_factor_two", SE,
      "dC[_I[s1]] += zh * math.sqrt(k / jj) * (j2 / (j1 + j2)) ** 2 * u",
      "dC[_I[s1]] += 2.0 * zh * math.sqrt(k / jj) * (j2 / (j1 + j2)) ** 2 * u",
      "dc/dJ1 of a shaft damper c = 2 zeta sqrt(k J1 J2/(J1 + J2)) doubled",
      ("tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences",)),
    M("sensitivity_mesh_damper_dk_factor_two", SE,
      "dc_mesh[p] = zm * math.sqrt(m_e / k_bar)", "dc_mesh[p] = 2.0 * zm * math.sqrt(m_e / k_bar)",
      "dc/dk_bar of the mesh damper c = 2 zeta sqrt(k_bar m_e) doubled",
      ("tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences",)),
    M("sensitivity_mesh_damper_dinertia_dropped", SE,
      "dc_mesh[_I[\"I_p\"]] = dcdme * m_e**2 * geo.lambda_p**2 / m.pinion_inertia**2",
      "dc_mesh[_I[\"I_p\"]] = 0.0",
      "the mesh damper's dependence on the pinion inertia (through m_e) lost",
      ("tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences",)),
    M("modal_damping_derivative_mass_scaling_dropped", DA,
      "return d[:, :, None] * C + C * d[:, None, :] + np.outer(s, s) * dF",
      "return np.outer(s, s) * dF",
      "dC/dm of the modal damping matrix without the M^1/2 factors' own derivative",
      ("tests/test_sensitivity.py::test_damping_matrix_derivatives_match_central_differences",
       "tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences")),
    M("modal_damping_derivative_slope_factor_two", DA,
      "slope = np.concatenate([[0.0], zeta / omega[1:]])",
      "slope = np.concatenate([[0.0], 2.0 * zeta / omega[1:]])",
      "d(2 zeta sqrt(lambda))/dlambda doubled (the eigenvalue term of dC/dp, modal damping)",
      ("tests/test_sensitivity.py::test_damping_matrix_derivatives_match_central_differences",
       "tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences")),
    M("modal_damping_derivative_divided_difference", DA,
      "(f[:, None] - f[None, :]) / gap)", "(f[:, None] + f[None, :]) / gap)",
      "the Daleckii-Krein divided difference (f_j - f_k)/(lambda_j - lambda_k) (mode-shape "
      "term of dC/dp, modal damping)",
      ("tests/test_sensitivity.py::test_damping_matrix_derivatives_match_central_differences",
       "tests/test_sensitivity.py::test_damping_coupled_terms_against_central_differences")),
    M("batch_modal_damping_ignored", BK,
      "        if s.damping.model == \"modal\":", "        if False:",
      "the stacked study solver uses element dampers for a modal-damping scenario",
      ("tests/test_batch_kv.py::test_study_rows_equal_the_single_path_for_both_damping_models",
       "tests/test_batch_kv.py::test_modal_damping_matrix_and_ratios_as_the_single_model")),
    M("batch_modal_damping_keeps_mesh_damper", BK,
      "            c_mesh[b] = 0.0", "            pass",
      "stacked solver: modal damping plus the mesh damper's term in the mesh force",
      ("tests/test_batch_kv.py::test_study_rows_equal_the_single_path_for_both_damping_models",)),
    M("batch_rigid_mode_inverted_ratio", BK,
      'phi0 = chain_rotation(p["lp"], p["lg"], M)', 'phi0 = chain_rotation(p["lg"], p["lp"], M)',
      "stacked solver's kinematic rigid-body mode with the speed ratio inverted (its elastic "
      "modes then hold part of the rigid rotation)",
      ("tests/test_batch_kv.py::test_kv_curves_equal_the_public_path",)),
    M("refinement_of_the_first_quantity_only", "hypoid_mbs/solvers/analytic/kv_curve.py",
      "    for col in maxima:\n", "    for col in maxima[:1]:\n",
      "only the first reported maximum (Kv, or the DTE of h = 1) refined around its peaks; "
      "the bearing factors and higher DTE orders read between the coarse resonance points",
      ("tests/test_kv_coarse_grid.py::test_dte_peaks_are_the_dense_maxima",
       "tests/test_kv_coarse_grid.py::test_bearing_factors_are_the_dense_maxima")),
    M("dte_peak_on_the_grid_only", "hypoid_mbs/results/transmission_error.py",
      "if self.resonance_phasors is not None and self.resonance_speeds_rpm.size:",
      "if False:",
      "the printed DTE peak read on the user's grid (kv --points 50: 3.567 um at the grid's "
      "end against 9.53 um at the resonance)",
      ("tests/test_kv_coarse_grid.py::test_dte_peaks_are_the_dense_maxima",)),
    M("figure_digest_of_its_own", "hypoid_mbs/outputs/naming.py",
      "{digest or run_digest(s, kind, options)}", "{run_digest(s, kind, options)}",
      "a run's figures named by a digest other than its recording's",
      ("tests/test_run_digest.py::test_figure_name_takes_the_run_digest",)),
    # ---- added with the kernel-independent verdicts, Sobol' and order-track checks ----------
    M("floquet_verdict_by_sign", "hypoid_mbs/results/parametric.py",
      "np.where(rho - 1.0 > e, UNSTABLE,", "np.where(rho - 1.0 > 0.0, UNSTABLE,",
      "Floquet verdict by the sign of max|mu| - 1 (round-off decides on the unit circle)",
      ("tests/test_stability_verdict.py::test_three_verdicts_against_closed_forms",)),
    M("floquet_margin_without_second_step", FL,
      "return mu, _modulus_difference(mu, np.linalg.eigvals(coarse)) + floor",
      "return mu, floor",
      "Floquet error bound without the RK4 truncation estimate (N vs N/2 steps)",
      ("tests/test_stability_verdict.py::test_error_bound_covers_the_true_error",)),
    M("undamped_pole_not_refused", MR,
      "hit = np.abs(1j * omega[..., None] - self.eigenvalues[near]) <= resolution",
      "hit = np.abs(1j * omega[..., None] - self.eigenvalues[near]) < 0.0",
      "an excitation on an undamped mode's pole returns 0/0 = NaN instead of a refusal",
      ("tests/test_undamped_resonance.py::test_every_undamped_pole_is_refused_by_name",)),
    M("sobol_first_total_swapped", "hypoid_mbs/studies/sobol.py",
      ('np.asarray(r["S1"]),', 'np.asarray(r["ST"]),'),
      ('np.asarray(r["ST"]),', 'np.asarray(r["S1"]),'),
      "first-order and total Sobol' indices swapped",
      ("tests/test_sobol_ishigami.py::test_first_order_and_total_indices_match_the_closed_form",
       "tests/test_sobol_ishigami.py::test_interaction_separates_first_order_from_total")),
    M("sobol_total_as_first", "hypoid_mbs/studies/sobol.py",
      'np.asarray(r["ST"]),', 'np.asarray(r["S1"]),',
      "total Sobol' indices computed as the first-order ones (interactions lost)",
      ("tests/test_sobol_ishigami.py::test_first_order_and_total_indices_match_the_closed_form",
       "tests/test_sobol_ishigami.py::test_interaction_separates_first_order_from_total")),
    M("order_track_symmetric_hann", OT,
      "np.arange(length) / length)  # periodic", "np.arange(length) / (length - 1))",
      "order tracks with the symmetric Hann window (its DFT leaks at whole bins)",
      ("tests/test_order_track_amplitude.py::test_whole_order_tones_come_back_to_1e4",
       "tests/test_order_track_amplitude.py::test_half_bin_tone_reads_the_hann_scalloping_loss")),
    M("order_track_rectangular_window", OT,
      "hann = 0.5 - 0.5 * np.cos(2.0 * math.pi * np.arange(length) / length)  # periodic",
      "hann = np.ones(length)",
      "order tracks without the Hann window (rectangular: scalloping and leakage)",
      ("tests/test_order_track_amplitude.py::test_half_bin_tone_reads_the_hann_scalloping_loss",)),
    M("order_track_gain_by_length", OT,
      "2.0 / hann.sum())", "2.0 / length)",
      "order-track amplitude normalised by the window length, not its coherent gain sum(w)",
      ("tests/test_order_track_amplitude.py::test_whole_order_tones_come_back_to_1e4",)),
    # ---- added with the coast map, the load-following mesh and the six-DOF outputs --------
    M("coast_model_on_drive_vector", LM,
      "return geometry.coast_mesh_vector if coast else geometry.mesh_vector",
      "return geometry.mesh_vector if coast else geometry.mesh_vector",
      "the coast-flank linear model built on the drive flank's line of action",
      ("tests/test_coast_map.py::test_coast_mesh_vector_from_the_coast_normal",)),
    M("load_table_coast_hold_row", "hypoid_mbs/solvers/multibody/load_following_mesh.py",
      "pieces.append((t[rows][-1:], _constant(y[rows[-1]])))",
      "pieces.append((t[rows][-1:], _constant(y[rows[0]])))",
      "the load-following mesh holds the wrong coast table across the float band",
      ("tests/test_load_following_mesh.py::"
       "test_per_step_pchip_interpolates_each_flank_on_its_own",)),
    M("crossings_at_standstill", "hypoid_mbs/solvers/analytic/six_dof.py",
      "        new = np.abs(lam) / rate\n",
      "        new = n\n",
      "14-DOF resonance grids placed at the standstill modes, not where the whirling poles "
      "meet the mesh orders",
      ("tests/test_six_dof_refined.py::"
       "test_crossings_are_where_the_spinning_poles_meet_the_mesh_orders",)),
    M("poses_not_exaggerated", "hypoid_mbs/outputs/recording/member_poses.py",
      "translation=scale * u, quaternion=quaternions(scale * psi)",
      "translation=u, quaternion=quaternions(scale * psi)",
      "the recorded member poses' translation not multiplied by the stated scale",
      ("tests/test_member_poses.py::"
       "test_logged_poses_are_the_displacements_times_the_scale",)),
)


def tracked_files() -> list[str]:
    out = subprocess.run(["git", "ls-files"], cwd=REPO, check=True, capture_output=True,
                         text=True).stdout
    return [line for line in out.splitlines() if line]


def make_scratch(root: Path) -> None:
    for rel in tracked_files():
        src = REPO / rel
        if src.is_file():  # a deleted-but-tracked file is skipped
            dst = root / rel
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)


def scratch_env(root: Path) -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(root)
    env.pop("CI", None)
    env["HYPOTHESIS_PROFILE"] = "ci"  # derandomized: a kill is reproducible
    env["HYPOID_MBS_LOGS"] = str(root / "logs")
    return env


def check_import(root: Path, env: dict[str, str]) -> None:
    """The scratch package must be the one the tests import, not the editable install."""
    out = subprocess.run([sys.executable, "-c", "import hypoid_mbs; print(hypoid_mbs.__file__)"],
                         cwd=root, env=env, capture_output=True, text=True, check=True).stdout
    got = Path(out.strip()).resolve()
    if root.resolve() not in got.parents:
        raise SystemExit(f"the scratch copy is not imported: hypoid_mbs from {got}")


def run_pytest(root: Path, env: dict[str, str], targets: list[str]) -> tuple[bool, str]:
    """(passed, first failing test or error line)."""
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *targets]
    r = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True)
    if r.returncode == 0:
        return True, ""
    for line in r.stdout.splitlines():
        if line.startswith(("FAILED", "ERROR")):
            return False, line.split(" - ")[0]
    tail = (r.stdout + r.stderr).strip().splitlines()
    return False, tail[-1] if tail else f"exit {r.returncode}"


def apply(root: Path, m: Mutation) -> str | None:
    """Apply m in the scratch copy; the original text to restore, or None if not found once."""
    path = root / m.path
    if not path.is_file():
        return None
    text = path.read_text()
    originals = (m.original,) if isinstance(m.original, str) else m.original
    replacements = (m.replacement,) if isinstance(m.replacement, str) else m.replacement
    if any(text.count(o) != 1 for o in originals):
        return None
    # all snippets at once (a swap of two snippets must not re-replace the first)
    spots = sorted(((text.index(o), o, r) for o, r in zip(originals, replacements,
                                                          strict=True)), reverse=True)
    mutated = text
    for start, o, r in spots:
        mutated = mutated[:start] + r + mutated[start + len(o):]
    path.write_text(mutated)
    return text


def dry_check(chosen: list[Mutation]) -> int:
    """Report mutations whose snippet is not found exactly once or whose aimed test is not
    defined in its file; 0 if there is none."""
    bad = 0
    for m in chosen:
        path = REPO / m.path
        text = path.read_text() if path.is_file() else ""
        originals = (m.original,) if isinstance(m.original, str) else m.original
        problems = [f"snippet found {text.count(o)} times in {m.path}" for o in originals
                    if text.count(o) != 1]
        for node in m.aimed:
            file, _, test = node.partition("::")
            source = (REPO / file).read_text() if (REPO / file).is_file() else ""
            if f"def {test.split('[')[0]}(" not in source:
                problems.append(f"aimed test {node} not defined")
        if problems:
            bad += 1
            print(f"not applicable  {m.name:34s} {'; '.join(problems)}")
    print(f"{len(chosen) - bad} of {len(chosen)} mutations applicable")
    return 0 if bad == 0 else 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--full", action="store_true",
                    help="run the whole suite for every mutation (not only if aimed tests pass)")
    ap.add_argument("--only", action="append", default=[], help="mutation name (repeatable)")
    ap.add_argument("--list", action="store_true", help="list the mutations and exit")
    ap.add_argument("--check", action="store_true",
                    help="dry check: each snippet found once and each aimed test defined")
    args = ap.parse_args(argv)
    chosen = [m for m in MUTATIONS if not args.only or m.name in args.only]
    if args.list:
        for m in chosen:
            print(f"{m.name:34s} {m.path}: {m.breaks}")
        return 0
    if args.check:
        return dry_check(chosen)
    counts = {"killed": 0, "incidental": 0, "survived": 0, "not applicable": 0}
    with tempfile.TemporaryDirectory(prefix="hypoid-mutation-") as tmp:
        root = Path(tmp)
        make_scratch(root)
        env = scratch_env(root)
        check_import(root, env)
        ok, first = run_pytest(root, env, [])
        if not ok:
            print(f"the unmutated suite fails in the scratch copy: {first}")
            return 2
        for i, m in enumerate(chosen, 1):
            t0 = time.monotonic()
            original = apply(root, m)
            if original is None:
                verdict, detail = "not applicable", f"snippet not found once in {m.path}"
            else:
                try:
                    aimed_ok, aimed_fail = run_pytest(root, env, list(m.aimed))
                    verdict, detail = ("killed", aimed_fail) if not aimed_ok else ("", "")
                    if args.full or aimed_ok:
                        suite_ok, suite_fail = run_pytest(root, env, [])
                        if aimed_ok:
                            verdict, detail = (("survived", "") if suite_ok else
                                               ("incidental", suite_fail))
                finally:
                    (root / m.path).write_text(original)
            counts[verdict] += 1
            print(f"[{i:2d}/{len(chosen)}] {verdict:14s} {m.name:34s} "
                  f"({time.monotonic() - t0:5.1f} s) {detail}", flush=True)
    applicable = len(chosen) - counts["not applicable"]
    print(f"\n{counts['killed']} of {applicable} applicable mutations killed by an aimed test; "
          f"{counts['incidental']} only incidentally, {counts['survived']} survived, "
          f"{counts['not applicable']} not applicable.")
    return 0 if counts["killed"] == applicable else 1


if __name__ == "__main__":
    sys.exit(main())
