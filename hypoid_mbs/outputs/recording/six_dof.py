"""Recording of the 14-DOF analytic curve (members on their bearings) on the pinion-speed
timeline: Kv of the 14-DOF model beside the 10-DOF model's, each bearing's peak force and
dynamic factor, the misalignment amplitudes at the mesh and the DTE per mesh order; in 3D the
pitch cones, each member's axis through its bearings, the bearings as points and a static
force arrow per bearing (its scale in the view's name and a document), and the members at
their displaced poses, exaggerated, over one mesh cycle at the speed of maximum Kv with each
bearing's force at each instant (:mod:`.member_poses`)."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np
import rerun as rr
import rerun.blueprint as rrb
import rerun.blueprint.archetypes as rrba

from hypoid_mbs.model.six_dof_model import SixDofModel, frame_matrix
from hypoid_mbs.outputs.recording.blueprint import TIMELINES, _plot, _text
from hypoid_mbs.outputs.recording.documents import record_summary, scenario_markdown
from hypoid_mbs.outputs.recording.kv_curve import ANALYTIC_RGB, ANALYTIC_WIDTH
from hypoid_mbs.outputs.recording.member_poses import eye, log_member_poses, pose_scale
from hypoid_mbs.outputs.recording.scene import MEMBERS, record_scene
from hypoid_mbs.outputs.recording.stream import Recording, index_columns
from hypoid_mbs.outputs.recording.summary import RunSummary, intervals
from hypoid_mbs.outputs.recording.target import RecordingTarget, speed_detail
from hypoid_mbs.outputs.reports.six_dof import ten_dof_kv
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.analytic import KvCurve
from hypoid_mbs.results.six_dof import SixDofCurve, SteadyCycle

COMMAND = "sixdof"
TEN_DOF_RGB = (40, 110, 200)
BEARING_RGB = (30, 30, 30)
FORCE_RGB = (200, 40, 40)
# The largest static bearing force is drawn at least this fraction of the gear's cone
# distance long (the scale rounded down to 1-2-5, so it reads as a plain number and the
# smaller arrows stay visible beside the cones).
ARROW_FRACTION = 1.0
MISALIGNMENT_LABELS = ("delta E (um)", "delta P (um)", "delta G (um)")


def bearing_peak_forces(curve: SixDofCurve) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """(speeds, max_t |F(t)| (N)) of each bearing's force (t, r, a) on the housing, its
    peaks resolved between the speeds: its dynamic factor times its static force's
    magnitude."""
    out = {}
    for name in curve.bearing_kv:
        n, k = curve.bearing_resolved(name)
        out[name] = n, k * float(np.linalg.norm(curve.static_bearing_forces[name][:3]))
    return out


def bearing_points(model: SixDofModel) -> dict[str, np.ndarray]:
    """Each bearing's centre (global, m): its position along its member's axis from the
    member's reference point O."""
    out = {}
    for member in MEMBERS:
        frame = getattr(model.geometry, member)
        for b in model.bearings[member]:
            out[b.name] = frame.center + b.position * frame.axis
    return out


def static_force_vectors(model: SixDofModel) -> dict[str, np.ndarray]:
    """Each bearing's static force (t, r, a) on the housing in global components (N)."""
    static = model.static_bearing_forces()
    out = {}
    for member in MEMBERS:
        r = frame_matrix(getattr(model.geometry, member))
        for b in model.bearings[member]:
            out[b.name] = r @ static[b.name][:3]
    return out


def arrow_scale_n_per_mm(model: SixDofModel, largest_n: float) -> float:
    """Newtons per millimetre of arrow: the largest force ARROW_FRACTION of the gear's cone
    distance long, the scale rounded down to 1, 2 or 5 times a power of ten (so that arrow
    is 1 to 2.5 times that long)."""
    raw = largest_n / (ARROW_FRACTION * model.geometry.gear.cone_distance * 1e3)
    if raw <= 0:
        return 1.0
    decade = 10.0 ** math.floor(math.log10(raw))
    return max(m * decade for m in (1.0, 2.0, 5.0) if m * decade <= raw)


CYCLE_FRAMES = 32  # frames of the mesh cycle the members are animated over


def cycle_frames(model: SixDofModel, cycle: SteadyCycle, frames: int = CYCLE_FRAMES
                 ) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
    """One mesh cycle of the steady response ``cycle``: the times (s), the (frames, 14)
    displacements X_bar + Re sum_h X_h e^{i h phi} and each bearing's force on the housing
    (frames, 3) in global components (N)."""
    phi = cycle.phases(frames)
    forces = global_bearing_forces(model, cycle.bearing_loads(model, phi))
    return phi / cycle.mesh_frequency, cycle.displacements(phi), forces


def global_bearing_forces(model: SixDofModel, loads: dict[str, np.ndarray]
                          ) -> dict[str, np.ndarray]:
    """Each bearing's force on the housing (F, 3) in global components (N) from its (F, >= 3)
    loads in its member's frame (F_t, F_r, F_a, ...)."""
    forces = {}
    for member in MEMBERS:
        r = frame_matrix(getattr(model.geometry, member))
        for b in model.bearings[member]:
            forces[b.name] = np.asarray(loads[b.name], float)[:, :3] @ r.T
    return forces


def six_dof_blueprint(scale_n_per_mm: float, harmonics: np.ndarray,
                      pose: tuple[float, float] | None = None,
                      camera: rrba.EyeControls3D | None = None) -> rrb.Blueprint:
    """``pose``: (exaggeration, speed in rpm) of the members' animated cycle, if recorded;
    ``camera``: the 3D view's eye (rerun's fit-all if None)."""
    kv = _plot("/kv", "Kv = max Fn / static Fn: 14-DOF orange, 10-DOF blue")
    tabs = rrb.Tabs(
        _plot("/bearing_force/peak_n", "Bearing force max_t |F(t)| (N), per bearing"),
        _plot("/bearing_force/factor", "Bearing dynamic factor max|F| / |F_bar|"),
        _plot("/misalignment/translation_um", "Misalignment amplitude (um)"),
        _plot("/misalignment/shaft_angle_mrad", "Shaft angle change amplitude (mrad)"),
        _plot("/dte/amplitude_um", "DTE |D_h| (um), orders "
              + ", ".join(str(int(h)) for h in harmonics)),
        name="Bearings, misalignment, DTE")
    left = rrb.Vertical(kv, tabs, row_shares=[2, 3])
    name = f"Bearings, static bearing forces red (arrow 1 mm = {scale_n_per_mm:g} N)"
    if pose is not None:
        name = (f"Members displaced x{pose[0]:g} over one mesh cycle at {pose[1]:.0f} rpm "
                f"(max Kv; play sim_time), bearing forces: static red, dynamic purple "
                f"(1 mm = {scale_n_per_mm:g} N)")
    return members_blueprint(left, name, camera, ("/docs/six_dof", "14-DOF report"),
                             TIMELINES[1])


def members_blueprint(left: rrb.Container, view_name: str,
                      camera: rrba.EyeControls3D | None, report: tuple[str, str],
                      timeline: str) -> rrb.Blueprint:
    """A 14-DOF recording's layout: ``left`` (its plots) beside the 3D view of the members
    and the documents (summary, ``report`` = (entity, title), bearings, scenario)."""
    view = rrb.Spatial3DView(origin="/world", name=view_name, eye_controls=camera)
    docs = rrb.Tabs(_text("/docs/summary", "Summary"), _text(*report),
                    _text("/docs/bearings", "Bearings"), _text("/docs/scenario", "Scenario"),
                    name="Documents")
    return rrb.Blueprint(rrb.Horizontal(left, rrb.Vertical(view, docs, row_shares=[3, 2]),
                                        column_shares=[3, 2]),
                         rrb.TimePanel(timeline=timeline, state="expanded"),
                         rrb.SelectionPanel(state="collapsed"), collapse_panels=False)


def record_bearings(rec: Recording, model: SixDofModel, scale_n_per_mm: float) -> str:
    """The 3D bearings (points on each member's axis, the axis drawn through them and O) and
    a static force arrow per bearing; returns the bearings document (markdown)."""
    points, forces = bearing_points(model), static_force_vectors(model)
    names = list(points)
    m_per_n = 1e-3 / scale_n_per_mm
    for member in MEMBERS:
        frame = getattr(model.geometry, member)
        s = [0.0] + [b.position for b in model.bearings[member]]
        ends = [frame.center + min(s) * frame.axis, frame.center + max(s) * frame.axis]
        rec.static(f"world/shafts/{member}", rr.LineStrips3D(
            [np.array(ends)], colors=BEARING_RGB, radii=0.0008, labels=f"{member} shaft"))
    labels = [f"{n}: {np.linalg.norm(forces[n]) / 1e3:.2f} kN" for n in names]
    rec.static("world/bearings", rr.Points3D(
        np.array([points[n] for n in names]), radii=0.003, colors=BEARING_RGB, labels=labels))
    rec.static("world/bearings/static_force", rr.Arrows3D(
        origins=np.array([points[n] for n in names]),
        vectors=np.array([m_per_n * forces[n] for n in names]), colors=FORCE_RGB,
        radii=0.002))  # unlabelled: the point beside it is, and the scale is in the view's name
    rows = [f"| {b.name} | {member} | {1e3 * b.position:+.1f} | "
            f"{np.linalg.norm(forces[b.name]) / 1e3:.3f} |"
            for member in MEMBERS for b in model.bearings[member]]
    return "\n".join([
        "# Bearings in the 3D view", "",
        "Each bearing is a black point on its member's axis (the black line through the "
        "bearings and the member's reference point O, the foot of the perpendicular from "
        "the mean point P). The red arrow at each bearing is its static force on the "
        f"housing (t, r, a at the load), drawn 1 mm long per {scale_n_per_mm:g} N.", "",
        "| bearing | member | position from O along the axis (mm) | static force (kN) |",
        "|---|---|---|---|", *rows])


def poses_markdown(scale: float, speed_rpm: float, scale_n_per_mm: float) -> str:
    """What the animated members in the 3D view are."""
    return "\n".join([
        "## The members over one mesh cycle", "",
        f"The blue (pinion) and orange (gear) outlines - axis, pitch cone rims and generators, "
        f"a ring at each bearing seat - are the members at their displaced poses, translations "
        f"and tilts **exaggerated {scale:g} times**, over one mesh cycle of the steady "
        f"response at {speed_rpm:.0f} rpm (the speed of maximum Kv): the static deflection "
        "under the load plus the mesh harmonics' motion. The translucent cones are the "
        "members at rest. Switch the timeline to sim_time and play it to see the cycle; on "
        "the speed timeline the view shows its last frame. The purple arrow at each "
        "bearing is its force on the housing at that instant (static plus dynamic), at the "
        f"static arrows' scale, 1 mm per {scale_n_per_mm:g} N. The members' turning about "
        "their own axes (the transmission error) is not drawn."])


def write_six_dof(s: Scenario, model: SixDofModel, curve: SixDofCurve,
                  ten: KvCurve | np.ndarray, *,
                  report: str, peaks: Iterable[dict] = (),
                  target: RecordingTarget | None = None,
                  notes: Iterable[str] = ()) -> RunSummary:
    """Record the 14-DOF curve ``curve`` of ``model`` (scenario ``s``) beside ``ten``, the
    10-DOF model's Kv curve at the same speeds (both with their peaks resolved between the
    speeds; or the 10-DOF Kv at the curve's speeds as an array); ``report``: the command's
    printed 14-DOF report (a document); ``peaks``: the attributed Kv peaks as dictionaries
    (speed_rpm, kv, harmonic, mode_label, mode_frequency_hz). In 3D, besides the bearings and
    their static forces, the members at their displaced poses over one mesh cycle at the
    speed of maximum Kv with each bearing's force (:func:`cycle_frames`,
    :func:`~.member_poses.log_member_poses`). Returns the summary stored in the file."""
    n = np.asarray(curve.speeds_rpm, float)
    detail = speed_detail(n.min(), n.max())
    peak_forces = bearing_peak_forces(curve)
    largest = max((float(np.linalg.norm(f)) for f in static_force_vectors(model).values()),
                  default=0.0)
    scale = arrow_scale_n_per_mm(model, largest)
    n_all, kv_all, fn_min_all = curve.resolved()
    n10, kv10 = ten_dof_kv(ten, n)
    cycle = curve.cycle_at_kv_max
    if cycle is not None:
        times, moved, forces = cycle_frames(model, cycle)
        k = pose_scale(model, moved)
    with Recording(s.name, COMMAND, detail, target, six_dof_blueprint(
            scale, curve.harmonics, None if cycle is None else (k, cycle.speed_rpm),
            eye(model))) as rec:
        md = rr.MediaType.MARKDOWN
        rec.static("docs/scenario", rr.TextDocument(scenario_markdown(s), media_type=md))
        rec.static("docs/six_dof", rr.TextDocument(f"```\n{report}\n```", media_type=md))
        record_scene(rec, model.geometry, s)
        bearings_doc = record_bearings(rec, model, scale) if rec.active else ""
        if cycle is not None:
            log_member_poses(rec, model, times, moved, forces, k, newtons_per_mm=scale,
                             speeds_rpm=np.full(times.size, cycle.speed_rpm))
            bearings_doc += "\n\n" + poses_markdown(k, cycle.speed_rpm, scale)
        rec.static("docs/bearings", rr.TextDocument(bearings_doc, media_type=md))
        idx = index_columns(None, n)
        rec.scalars("kv/analytic", kv_all, index_columns(None, n_all), "Kv 14-DOF",
                    ANALYTIC_RGB, ANALYTIC_WIDTH)
        rec.scalars("kv/ten_dof", kv10, index_columns(None, n10), "Kv 10-DOF", TEN_DOF_RGB)
        rec.scalars("fn_min/analytic", fn_min_all, index_columns(None, n_all),
                    "min Fn 14-DOF (N)", ANALYTIC_RGB)
        names = list(peak_forces)
        if names:
            # every bearing is resolved at the same extra speeds (curve.bearing_resolved)
            n_b = peak_forces[names[0]][0]
            idx_b = index_columns(None, n_b)
            rec.scalars("bearing_force/peak_n",
                        np.column_stack([peak_forces[b][1] for b in names]), idx_b, names)
            rec.scalars("bearing_force/factor",
                        np.column_stack([curve.bearing_resolved(b)[1] for b in names]),
                        idx_b, names)
        amp = curve.misalignment_amplitude
        if amp.size:
            rec.scalars("misalignment/translation_um", 1e6 * amp[:, :3], idx,
                        list(MISALIGNMENT_LABELS))
            rec.scalars("misalignment/shaft_angle_mrad", 1e3 * amp[:, 3], idx,
                        "delta Sigma (mrad)")
        rec.scalars("dte/amplitude_um", 1e6 * np.abs(curve.dte.phasors), idx,
                    [f"h = {int(h)}" for h in curve.harmonics])
        i10 = int(np.argmax(kv10))
        out = RunSummary(
            scenario=s.name, description=s.description, source=s.source, command=COMMAND,
            detail=detail, static_mesh_force_n=curve.static_mesh_force,
            speeds_rpm=[float(n.min()), float(n.max())],
            kv_analytic=curve.kv_max, speed_at_kv_analytic_rpm=curve.speed_at_kv_max,
            peaks=list(peaks),
            contact_loss={"analytic": intervals(n_all, fn_min_all < 0),
                          "unit": {"analytic": "rpm"}},
            notes=[f"14-DOF model, {'with' if curve.gyroscopic else 'without'} gyroscopic "
                   f"moments; 10-DOF model of the same file: max Kv {kv10[i10]:.4f} at "
                   f"{n10[i10]:.0f} rpm (both with their peaks resolved between the speeds)",
                   *[f"bearing {b}: max |F| {f.max() / 1e3:.3f} kN at "
                     f"{nb[int(np.argmax(f))]:.0f} rpm" for b, (nb, f) in peak_forces.items()],
                   *[f"DTE mesh order {int(h)}: peak {a:.3f} um at {at:.0f} rpm"
                     for h, (a, at) in zip(curve.harmonics, map(curve.dte.peak, range(
                         curve.harmonics.size)), strict=True)],
                   f"3D view: static bearing forces as arrows, 1 mm = {scale:g} N"
                   + ("" if cycle is None else
                      f"; members displaced x{k:g} over one mesh cycle at "
                      f"{cycle.speed_rpm:.0f} rpm (sim_time), dynamic bearing forces"),
                   *notes])
        record_summary(rec, out)
    return out
