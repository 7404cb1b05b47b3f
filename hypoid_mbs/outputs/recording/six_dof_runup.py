"""Recording of an Exudyn run-up or coast-down of the 14-DOF model (members with free tilts
on their bearings) against the analytic 14-DOF Kv: the Kv envelope beside the analytic Kv at
the instantaneous speed (and + the ramp's inertia load), the mesh force, each bearing's force
and the misalignment at the mesh (Delta E, P, G, Sigma) over time and speed; in 3D the pitch
cones, the bearings and their static force arrows (:mod:`six_dof`), and the members at their
displaced poses over the run, exaggerated by a stated factor, with each bearing's force
(:mod:`member_poses`); the summary for ``hypoid-mbs review``."""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from hypoid_mbs.model.six_dof_model import SixDofModel
from hypoid_mbs.outputs.recording.blueprint import TIMELINES, _plot
from hypoid_mbs.outputs.recording.documents import record_summary, scenario_markdown
from hypoid_mbs.outputs.recording.kv_curve import AT_SPEED_RGB, PLUS_RAMP_RGB
from hypoid_mbs.outputs.recording.member_poses import eye, log_member_poses, pose_scale
from hypoid_mbs.outputs.recording.scene import record_scene
from hypoid_mbs.outputs.recording.six_dof import (
    MISALIGNMENT_LABELS,
    arrow_scale_n_per_mm,
    global_bearing_forces,
    members_blueprint,
    record_bearings,
    static_force_vectors,
)
from hypoid_mbs.outputs.recording.stream import Recording, index_columns
from hypoid_mbs.outputs.recording.summary import RunSummary, intervals
from hypoid_mbs.outputs.recording.target import RecordingTarget, speed_detail
from hypoid_mbs.outputs.recording.time_series import times_at_speeds
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.comparison import RunupComparison
from hypoid_mbs.results.six_dof_runup import SixDofSweep

COMMAND = "run"
EXUDYN_RGB = (30, 90, 200)
# Poses drawn in 3D: evenly spaced samples of the run (a transform per member and an arrow
# per bearing each; the whole run would repeat the drawing ~1e5 times for no visible gain).
POSE_FRAMES = 1200


def pose_frames(model: SixDofModel, runup: SixDofSweep, frames: int = POSE_FRAMES
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """Evenly spaced samples of the run for the 3D poses: times (s), speeds (rpm), the
    (F, 14) displacements and each bearing's force on the housing (F, 3), global (N)."""
    t = np.asarray(runup.t, float)
    rows = np.unique(np.linspace(0, t.size - 1, min(frames, t.size)).round().astype(int))
    loads = {b: np.asarray(f)[rows] for b, f in runup.bearing_forces.items()}
    return (t[rows], np.asarray(runup.speed_rpm, float)[rows], np.asarray(runup.dofs)[rows],
            global_bearing_forces(model, loads))


def six_dof_runup_blueprint(scale_n_per_mm: float, pose_scale_factor: float | None = None,
                            camera: rrb.archetypes.EyeControls3D | None = None
                            ) -> rrb.Blueprint:
    kv = _plot("/kv", "Kv: blue Exudyn envelope (14-DOF) · green analytic 14-DOF at n(t) · "
               "magenta + ramp load")
    tabs = rrb.Tabs(
        _plot("/bearing_force", "Bearing force |F| (t, r, a) on the housing (N), per bearing"),
        _plot("/misalignment/translation_um", "Misalignment at the mesh (um)"),
        _plot("/misalignment/shaft_angle_mrad", "Shaft angle change (mrad)"),
        _plot("/mesh_force", "Mesh force Fn (N), Exudyn"),
        name="Bearings, misalignment, mesh force")
    left = rrb.Vertical(kv, tabs, row_shares=[2, 3])
    name = f"Bearings, static bearing forces red (arrow 1 mm = {scale_n_per_mm:g} N)"
    if pose_scale_factor is not None:
        name += (f"; members displaced x{pose_scale_factor:g} with each bearing's force "
                 "(magenta), over the run")
    return members_blueprint(left, name, camera, ("/docs/report", "Report"), TIMELINES[0])


def write_six_dof_runup(s: Scenario, model: SixDofModel, runup: SixDofSweep, *,
                        comparison: RunupComparison, report: str = "",
                        target: RecordingTarget | None = None, command: str = COMMAND,
                        notes: Iterable[str] = ()) -> RunSummary:
    """Record the 14-DOF sweep ``runup`` of ``model`` against the analytic 14-DOF Kv
    (``comparison``: :func:`hypoid_mbs.results.comparison.runup_comparison` of the two);
    ``report``: the command's printed text (a document). Returns the stored summary."""
    c = comparison
    t = np.asarray(runup.t, float)
    speed = np.asarray(runup.speed_rpm, float)
    kv_speeds = np.asarray(runup.kv_speeds_rpm, float)
    detail = speed_detail(runup.rpm_from, runup.rpm_to, suffix=f"{runup.duration_s:g}s-14dof")
    largest = max((float(np.linalg.norm(f)) for f in static_force_vectors(model).values()),
                  default=0.0)
    scale = arrow_scale_n_per_mm(model, largest)
    times, speeds, moved, forces = pose_frames(model, runup)
    exaggeration = pose_scale(model, moved)
    with Recording(s.name, command, detail, target,
                   six_dof_runup_blueprint(scale, exaggeration, eye(model))) as rec:
        md = rr.MediaType.MARKDOWN
        rec.static("docs/scenario", rr.TextDocument(scenario_markdown(s), media_type=md))
        rec.static("docs/report", rr.TextDocument(f"```\n{report}\n```", media_type=md))
        record_scene(rec, model.geometry, s)
        bearings_doc = record_bearings(rec, model, scale) if rec.active else ""
        log_member_poses(rec, model, times, moved, forces, exaggeration, newtons_per_mm=scale,
                         speeds_rpm=speeds)
        bearings_doc += (f"\n\nMembers in 3D: displaced x{exaggeration:g} (translation and "
                         "tilt; the turning about their own axes, the transmission error, is "
                         "not drawn),"
                         f" at {times.size} instants of the run, with each bearing's force "
                         f"on the housing as a magenta arrow (1 mm = {scale:g} N).")
        rec.static("docs/bearings", rr.TextDocument(bearings_doc, media_type=md))
        idx = index_columns(t, speed)
        at_kv = index_columns(times_at_speeds(t, speed, kv_speeds), kv_speeds)
        if kv_speeds.size:
            rec.scalars("kv/exudyn", runup.kv, at_kv, "Kv Exudyn envelope (14-DOF)",
                        EXUDYN_RGB)
            rec.scalars("kv/analytic_plus_ramp_load", c.reference, at_kv,
                        "analytic 14-DOF Kv + ramp inertia load", PLUS_RAMP_RGB)
        rec.scalars("kv/analytic_at_speed", c.kv_at_speed, idx, "analytic 14-DOF Kv at n(t)",
                    AT_SPEED_RGB, 1.2)
        rec.scalars("mesh_force", runup.mesh_force, idx, "Fn Exudyn (N)", EXUDYN_RGB)
        names = list(runup.bearing_forces)
        rec.scalars("bearing_force", np.column_stack(
            [np.linalg.norm(runup.bearing_forces[b][:, :3], axis=1) for b in names]), idx, names)
        mis = np.asarray(runup.misalignment, float)
        rec.scalars("misalignment/translation_um", 1e6 * mis[:, :3], idx,
                    list(MISALIGNMENT_LABELS))
        rec.scalars("misalignment/shaft_angle_mrad", 1e3 * mis[:, 3], idx, "delta Sigma (mrad)")
        summary = {}
        if kv_speeds.size:
            k = int(np.argmax(runup.kv))
            summary = dict(kv_exudyn=float(runup.kv[k]),
                           speed_at_kv_exudyn_rpm=float(kv_speeds[k]),
                           deviation=c.deviation.as_dict(),
                           kv_reference_at_exudyn_peak=float(c.reference[k]))
        ka = int(np.argmax(c.kv))
        peak_force = {b: float(np.max(np.linalg.norm(f[:, :3], axis=1)))
                      for b, f in runup.bearing_forces.items()}
        out = RunSummary(
            scenario=s.name, description=s.description, source=s.source, command=command,
            detail=detail, static_mesh_force_n=float(runup.static_mesh_force),
            speeds_rpm=[float(runup.rpm_from), float(runup.rpm_to)],
            kv_analytic=float(c.kv[ka]), speed_at_kv_analytic_rpm=float(c.speeds_rpm[ka]),
            contact_loss={"exudyn": intervals(t, np.asarray(runup.mesh_force) < 0),
                          "analytic": intervals(c.speeds_rpm, c.fn_min < 0),
                          "unit": {"exudyn": "s", "analytic": "rpm"}},
            complete=bool(runup.complete), ramp_load=c.ramp_load,
            notes=["14-DOF model in Exudyn: members with free tilts on one "
                   "RigidBodySpringDamper per bearing, gyroscopic moments from the rigid "
                   "bodies; the analytic reference is the 14-DOF model with G(Omega)",
                   *[f"bearing {b}: max |F| {v / 1e3:.3f} kN over the run"
                     for b, v in peak_force.items()],
                   f"3D view: static bearing forces as arrows, 1 mm = {scale:g} N; the "
                   f"members displaced x{exaggeration:g} over the run", *notes],
            **summary)
        record_summary(rec, out)
    return out
