"""The six-DOF members at their displaced poses in 3D, exaggerated, over a timeline, with a
force arrow per bearing.

Each member is drawn as an outline that reads as a gear at a glance: its axis from its
rearmost to its foremost bearing (or cone end), its pitch cone over the face width (the two
rims and a few generators) and a ring at each bearing seat. The outline is rigid: at a frame
with displacement X it is moved by the member's (u_O, psi) taken from X
(:func:`~hypoid_mbs.model.six_dof_model.scatter`), both multiplied by the stated ``scale``,
i.e. the point at rho from the reference point O goes to O + rho + k u_O + (R(k psi) - I)
rho, a rotation by the angle k |psi| about psi (exact for the drawing; the model's own
kinematics is the linear u_O + psi x rho, which it equals to first order in k psi). The
member's turning about its own axis is left out: it is the transmission error, and an
axisymmetric outline would not show it. The scale is in each outline's label and in the
view's name.

:func:`log_member_poses` takes any (frames x 14) displacement array on sim_time (and the
pinion speed when given): the analytic steady cycle (:mod:`.six_dof`) or a time history.
"""

from __future__ import annotations

import math

import numpy as np
import rerun as rr
import rerun.blueprint.archetypes as rrb

from hypoid_mbs.model.six_dof_model import MEMBER_LOCAL, SixDofModel, frame_matrix, scatter
from hypoid_mbs.outputs.recording.scene import MEMBERS, frustum
from hypoid_mbs.outputs.recording.stream import Recording, index_columns

ROOT = "world/poses"
COLORS = {"pinion": (30, 80, 200), "gear": (200, 110, 20)}
DYNAMIC_FORCE_RGB = (170, 30, 170)
REST_RGB = (120, 120, 120)
RIM_SEGMENTS = 48
GENERATORS = 12
SEAT_SEGMENTS = 24
SEAT_FRACTION = 0.35  # bearing seat ring radius, of the member's mean pitch radius
# The exaggeration puts the largest displacement of any outline point this fraction of the
# gear's cone distance (rounded down to 1, 2 or 5 times a power of ten).
DISPLAY_FRACTION = 0.4


def _ring(centre: np.ndarray, axis: np.ndarray, radius: float, segments: int) -> np.ndarray:
    """A closed circle (segments + 1 points) about ``axis`` through ``centre``."""
    u = np.cross(axis, [1.0, 0.0, 0.0] if abs(axis[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    psi = 2 * np.pi * np.arange(segments + 1) / segments
    return centre + radius * (np.cos(psi)[:, None] * u + np.sin(psi)[:, None] * v)


def member_outline(model: SixDofModel, member: str) -> list[np.ndarray]:
    """Line strips (m, global components, relative to the member's reference point O): the
    axis, the pitch cone's two rims and GENERATORS generators, a ring per bearing seat."""
    frame = getattr(model.geometry, member)
    a = frame.axis
    verts, _, _, _, _ = frustum(frame, model.scenario.gear_set.face_width, RIM_SEGMENTS)
    cone = verts + frame.apex - frame.center  # from the apex frame to O
    inner, outer = cone[:RIM_SEGMENTS], cone[RIM_SEGMENTS:]
    strips = [np.vstack([inner, inner[:1]]), np.vstack([outer, outer[:1]])]
    step = RIM_SEGMENTS // GENERATORS
    strips += [np.array([inner[k], outer[k]]) for k in range(0, RIM_SEGMENTS, step)]
    along = [b.position for b in model.bearings[member]] + list(cone @ a)
    strips.append(np.array([min(along) * a, max(along) * a]))
    radius = SEAT_FRACTION * float(np.linalg.norm(model.geometry.mean_point - frame.center))
    strips += [_ring(b.position * a, a, radius, SEAT_SEGMENTS) for b in model.bearings[member]]
    return strips


def member_motion(model: SixDofModel, member: str, displacements: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
    """(F, 3) u_O and (F, 3) psi of ``member`` (global components) at each row of the
    (F, 14) ``displacements``, the turning about the member's own axis removed."""
    s = scatter(member, frame_matrix(getattr(model.geometry, member)))
    s[:, MEMBER_LOCAL[member][5]] = 0.0  # no spin
    motion = np.asarray(displacements, float) @ s.T
    return motion[:, :3], motion[:, 3:]


def quaternions(rotation_vectors: np.ndarray) -> np.ndarray:
    """(F, 4) unit quaternions (x, y, z, w) of rotations by |v| about v."""
    angle = np.linalg.norm(rotation_vectors, axis=1)
    half = 0.5 * angle
    with np.errstate(invalid="ignore", divide="ignore"):
        axis = np.where(angle[:, None] > 0, rotation_vectors / angle[:, None], 0.0)
    return np.column_stack([np.sin(half)[:, None] * axis, np.cos(half)])


def pose_scale(model: SixDofModel, displacements: np.ndarray) -> float:
    """The exaggeration k that draws the largest (linear) displacement |u_O + psi x rho| of
    any outline point over the frames DISPLAY_FRACTION of the gear's cone distance, rounded
    down to 1, 2 or 5 times a power of ten (so it reads as a plain number)."""
    largest = 0.0
    for member in MEMBERS:
        u, psi = member_motion(model, member, displacements)
        rho = np.vstack(member_outline(model, member))
        moved = u[:, None, :] + np.cross(psi[:, None, :], rho[None, :, :])
        largest = max(largest, float(np.max(np.linalg.norm(moved, axis=2))))
    if largest <= 0:
        return 1.0
    raw = DISPLAY_FRACTION * model.geometry.gear.cone_distance / largest
    decade = 10.0 ** math.floor(math.log10(raw))
    return max(m * decade for m in (1.0, 2.0, 5.0) if m * decade <= raw)


def eye(model: SixDofModel) -> rrb.EyeControls3D:
    """A camera from the front, right and above (gear axis z, pinion axis x, as the
    geometry places them) on the midpoint of the mean point and the gear's reference point,
    4 gear cone distances away: both members and their bearings in view."""
    geo = model.geometry
    d = np.array([0.35, -1.0, 0.6])
    target = 0.5 * (geo.mean_point + geo.gear.center)
    return rrb.EyeControls3D(position=target + 4.0 * geo.gear.cone_distance
                             * d / np.linalg.norm(d), look_target=target, eye_up=[0, 0, 1])


def force_entity(bearing: str) -> str:
    """The entity of a bearing's dynamic force arrow (a path without whitespace)."""
    return f"{ROOT}/bearing_force/{'_'.join(bearing.split())}"


def log_member_poses(rec: Recording, model: SixDofModel, times: np.ndarray,
                     displacements: np.ndarray, bearing_forces: dict[str, np.ndarray],
                     scale: float, *, newtons_per_mm: float,
                     speeds_rpm: np.ndarray | None = None) -> None:
    """Log each member's outline at its displaced pose, exaggerated ``scale`` times, at the
    (F,) ``times`` (s, sim_time; and ``speeds_rpm``, (F,), on the pinion-speed timeline if
    given) from the (F, 14) ``displacements``; and each bearing's force on the housing,
    ``bearing_forces[name]`` (F, 3) in global components (N), as an arrow at the bearing,
    1 mm long per ``newtons_per_mm``.

    Entities: ``world/poses/<member>`` (at O, static) with ``rest`` (the outline
    undisplaced, grey), its ``body`` (the pose: translation k u_O, rotation k psi) and
    ``body/outline``, ``body/label``; :func:`force_entity` per bearing."""
    if not rec.active:
        return
    t = np.asarray(times, float)
    idx = index_columns(t, None if speeds_rpm is None else np.asarray(speeds_rpm, float))
    for member in MEMBERS:
        frame = getattr(model.geometry, member)
        u, psi = member_motion(model, member, displacements)
        rec.static(f"{ROOT}/{member}", rr.Transform3D(translation=frame.center))
        outline = member_outline(model, member)
        rec.static(f"{ROOT}/{member}/rest", rr.LineStrips3D(
            outline, colors=REST_RGB, radii=0.0004))  # the same outline undisplaced
        rec.static(f"{ROOT}/{member}/body/outline", rr.LineStrips3D(
            outline, colors=COLORS[member], radii=0.0011))
        # one label, at the far end of the axis (the outline's last-but-seats strip)
        end = outline[-1 - len(model.bearings[member])][-1]
        rec.static(f"{ROOT}/{member}/body/label", rr.Points3D(
            [end], radii=0.0015, colors=COLORS[member], labels=f"{member} displaced x{scale:g}"))
        rec.columns(f"{ROOT}/{member}/body", idx, rr.Transform3D.columns(
            translation=scale * u, quaternion=quaternions(scale * psi)))
    m_per_n = 1e-3 / newtons_per_mm
    for member in MEMBERS:
        frame = getattr(model.geometry, member)
        for b in model.bearings[member]:
            f = np.asarray(bearing_forces[b.name], float)
            at = np.broadcast_to(frame.center + b.position * frame.axis, f.shape)
            entity = force_entity(b.name)
            rec.columns(entity, idx, rr.Arrows3D.columns(vectors=m_per_n * f, origins=at))
            rec.static(entity, rr.Arrows3D.from_fields(colors=DYNAMIC_FORCE_RGB, radii=0.0015))
