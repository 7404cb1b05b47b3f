"""The members at their displaced poses in the ``sixdof`` recording, read back with rerun's
reader: the poses are the 14-DOF displacement times the stated scale, the cycle they come
from is the steady solution at the speed of maximum Kv (a direct solve, the mesh force's
maximum over the cycle), each bearing's arrows obey Newton's second law on its member with
the mesh force, and ``review`` accepts the file."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_mbs.model.six_dof_model import FGR, FGT, FPR, FPT, TG, TP, XG, XP
from hypoid_mbs.outputs.recording.member_poses import ROOT, force_entity, pose_scale
from hypoid_mbs.outputs.recording.six_dof import (
    CYCLE_FRAMES,
    arrow_scale_n_per_mm,
    cycle_frames,
)
from hypoid_mbs.outputs.review import read_entities, read_summary, review
from hypoid_mbs.solvers.analytic.six_dof import RPM, excited_model

DOFS = {"pinion": (XP, FPT, FPR), "gear": (XG, FGT, FGR)}


def translations(moved: np.ndarray, frame, x: int) -> np.ndarray:
    """(F, 3) global translation of a member whose x, y, z DOFs start at column ``x``, built
    from its frame vectors (not from the model's scatter matrix)."""
    return moved[:, x:x + 3] @ np.array([frame.tangential, frame.radial, frame.axis])


def _rows(path, entity, component):
    return np.array([v[0] for v in read_entities(path, {entity}, component)[entity].values],
                    dtype=float)


def test_logged_poses_are_the_displacements_times_the_scale(final_drive_recording):
    """At every frame the body's translation is k (x t + y r + z a) and its rotation vector
    k (phi_t t + phi_r r) of the member's DOFs (built here from the frame vectors, not from
    the model's scatter matrix); k is the one the labels and the summary state. rerun stores
    3D data as float32: 1e-6 of the largest value."""
    path, _, model, curve, _ = final_drive_recording
    summary = read_summary(path)
    _, moved, _ = cycle_frames(model, curve.cycle_at_kv_max)
    k = pose_scale(model, moved)
    assert any(f"displaced x{k:g}" in note for note in summary.notes)
    geo = model.geometry
    for member, (x, ft, fr) in DOFS.items():
        frame = getattr(geo, member)
        u = translations(moved, frame, x)
        psi = np.outer(moved[:, ft], frame.tangential) + np.outer(moved[:, fr], frame.radial)
        body = f"{ROOT}/{member}/body"
        t = _rows(path, body, "Transform3D:translation")
        q = _rows(path, body, "Transform3D:quaternion")  # x, y, z, w
        assert t.shape == (CYCLE_FRAMES, 3) and q.shape == (CYCLE_FRAMES, 4)
        np.testing.assert_allclose(t, k * u, rtol=0, atol=1e-6 * np.abs(k * u).max())
        angle = 2 * np.arctan2(np.linalg.norm(q[:, :3], axis=1), q[:, 3])
        vec = angle[:, None] * q[:, :3] / np.linalg.norm(q[:, :3], axis=1)[:, None]
        np.testing.assert_allclose(vec, k * psi, rtol=0, atol=1e-5 * np.abs(k * psi).max())
        assert np.abs(k * u).max() > 1e-3  # drawn millimetres, not micrometres
        label = read_entities(path, {f"{ROOT}/{member}/body/label"}, "Points3D:labels")
        assert label[f"{ROOT}/{member}/body/label"].values[-1] == [f"{member} displaced x{k:g}"]


def test_the_cycle_is_the_steady_solution_at_the_kv_maximum(final_drive_recording):
    """X_h of the recorded cycle equals a plain direct solve of (K - w^2 M + i w (C + Omega
    G1)) X = F at its speed (1e-9, conditioning), and the mesh force rebuilt from the
    cycle's displacements and velocities, F_bar + k (h^T dX - e) + c (h^T X' - e'), peaks
    over 4096 phases at Kv_max F_bar (phase sampling error (pi/4096)^2 ~ 1e-6 of the
    dynamic part)."""
    _, s, _, curve, _ = final_drive_recording
    cycle = curve.cycle_at_kv_max
    assert cycle.speed_rpm == curve.speed_at_kv_max
    model, exc = excited_model(s)
    c = np.asarray(exc.coefficients, dtype=complex)
    spin = RPM * cycle.speed_rpm
    for j, order in enumerate(cycle.harmonics):
        w = s.gear_set.teeth_pinion * spin * order
        z = model.mesh_stiffness + 1j * w * model.mesh_damping
        D = model.K - w**2 * model.M + 1j * w * (model.C + spin * model.G1)
        expected = np.linalg.solve(D, z * c[j] * model.mesh_vector)
        np.testing.assert_allclose(cycle.dof_phasors[j], expected, rtol=0,
                                   atol=1e-9 * np.abs(expected).max())
    phi = cycle.phases(4096)
    rot = np.exp(1j * np.outer(phi, cycle.harmonics))
    e, e_dot = (rot @ c).real, (rot @ (1j * cycle.mesh_frequency * cycle.harmonics * c)).real
    h = model.mesh_vector
    dx = cycle.displacements(phi) - model.static_state
    fn = (model.static_mesh_force + model.mesh_stiffness * (dx @ h - e)
          + model.mesh_damping * (cycle.velocities(phi) @ h - e_dot))
    dynamic = curve.kv_max * model.static_mesh_force - model.static_mesh_force
    assert fn.max() == pytest.approx(curve.kv_max * model.static_mesh_force,
                                     rel=0, abs=1e-5 * dynamic)


def test_bearing_arrows_obey_newtons_second_law(final_drive_recording):
    """Per member at every frame: the bearings' loads on the housing (the recorded arrows
    times their stated scale) plus m times the centre of mass's acceleration equal the mesh
    force on the member, Fn(t) / F_bar times its static value (the static bearing loads'
    sum): the shafts carry torque only and the gyroscopic moments act on the tilts, so
    nothing else has a net force. Accelerations -(h w_m)^2 X_h from the cycle's phasors,
    Fn from the mesh law. float32 arrows: 1e-5 of F_bar."""
    path, s, model, curve, _ = final_drive_recording
    cycle = curve.cycle_at_kv_max
    largest = max(np.linalg.norm(f[:3]) for f in curve.static_bearing_forces.values())
    n_per_m = arrow_scale_n_per_mm(model, largest) * 1e3
    phi = cycle.phases(CYCLE_FRAMES)
    rot = np.exp(1j * np.outer(phi, cycle.harmonics))
    acc = (rot @ (-(cycle.mesh_frequency * cycle.harmonics[:, None]) ** 2
                  * cycle.dof_phasors)).real
    _, exc = excited_model(s)
    c = np.asarray(exc.coefficients, dtype=complex)
    w = cycle.mesh_frequency * cycle.harmonics
    p = (model.mesh_stiffness + 1j * w * model.mesh_damping) * (
        cycle.dof_phasors @ model.mesh_vector - c)
    fn = model.static_mesh_force + (rot @ p).real
    f_bar = model.static_mesh_force
    geo = model.geometry
    for member, (x, ft, fr) in DOFS.items():
        frame = getattr(geo, member)
        spin_dof = TP if member == "pinion" else TG
        body = model.bodies[member]
        r = np.array([frame.tangential, frame.radial, frame.axis])
        a_o = acc[:, x:x + 3] @ r
        alpha = (np.outer(acc[:, ft], frame.tangential) + np.outer(acc[:, fr], frame.radial)
                 + np.outer(acc[:, spin_dof], frame.axis))
        a_cm = a_o + np.cross(alpha, body.centre_of_mass * frame.axis)
        arrows = sum(_rows(path, force_entity(b.name), "Arrows3D:vectors") * n_per_m
                     for b in model.bearings[member])
        static = sum(r.T @ curve.static_bearing_forces[b.name][:3]
                     for b in model.bearings[member])
        lhs = arrows + body.mass * a_cm
        np.testing.assert_allclose(lhs, np.outer(fn / f_bar, static), rtol=0,
                                   atol=1e-5 * f_bar)
        assert np.ptp(fn) > 0.1 * f_bar  # a dynamic cycle, not the static load


def test_review_accepts_the_file(final_drive_recording):
    path, s, _, curve, _ = final_drive_recording
    back = review(path)
    assert back.scenario == s.name and back.kv_analytic == curve.kv_max
