"""Hypoid geometry in 3D: mean point, member frames, line of action, rotation radii, mesh vector.

The line-of-action unit vector n is built once, in the global frame of
:mod:`hypoid_mbs.geometry.pitch_cones` (gear axis Z, pinion axis X, offset along Y), and every
member's direction cosines are projections of that one vector (the gear's cosines are
*not* the pinion formula with gear angles; the sin(alpha) terms change sign).

n is the direction of the mesh force on the gear (drive flank):
``n = cos(alpha_n) w - sin(alpha_n) N``, with w the in-pitch-plane normal to the tooth trace
(toward the gear's pitch-line velocity) and the ``-sin`` term the separating component that
pushes the gear away from the pinion. Rotation radii: ``lambda = (r_P x n) . axis``,
so ``lambda_p = r1 cos(alpha_n) cos(b1)`` and ``lambda_g = r2 cos(alpha_n) cos(b2)``.

alpha_n is the drive flank's GENERATED pressure angle alpha_nD = alpha_dD + f_alim alpha_lim
(ISO 23509, :mod:`hypoid_mbs.geometry.flank_angles`; the seed's nominal 19 deg with
alpha_lim = -4.44 deg and f_alim = 1 gives 14.56 deg): the flank's normal at the mean point,
along which the mesh force acts. The tangential component of n is then cos alpha_n cos beta.

**Coast flank.** The other side of the tooth has its own line of action, the mirror image
across the pitch plane's normal to the trace, pushing the gear backwards and still away from
the pinion: ``n_c = -cos(alpha_nC) w - sin(alpha_nC) N`` (force on the gear, magnitude
F_c >= 0), with its generated angle alpha_nC = alpha_dC - f_alim alpha_lim (seed: 19 + 4.44 =
23.44 deg; mean-point mode has no alpha_lim, so alpha_nC = alpha_dC). Its mesh vector ``h_c``
is built from n_c exactly as h from n, so delta_c = h_c^T X > 0 compresses the coast flank and
lambda_c = (r_P x n_c) . axis < 0 (the coast flank turns the gear backwards).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.geometry.flank_angles import FlankAngles, flank_angles
from hypoid_mbs.geometry.pitch_cones import PitchCones, pitch_cones
from hypoid_mbs.parameters.scenario import GearSet, Scenario

X_AXIS = np.array([1.0, 0.0, 0.0])
Z_AXIS = np.array([0.0, 0.0, 1.0])

# Hand of spiral: the tooth trace is the gear generator turned by +beta_2 about N (and the
# pinion generator by +beta_1). With the pinion offset toward +Y this is the usual automotive
# pair (left-hand pinion below centre, right-hand gear); tests/test_geometry.py checks in basic
# mode that the trace then makes beta_1 with the pinion generator, as conjugacy requires.
HAND = 1.0


def rotate(v: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    """Rodrigues' rotation of v about the unit vector axis."""
    return (v * math.cos(angle) + np.cross(axis, v) * math.sin(angle)
            + axis * np.dot(axis, v) * (1 - math.cos(angle)))


@dataclass(frozen=True)
class MemberFrame:
    """A member (pinion or gear) at the mean point: unit tangential t, radial r, axial a
    (the document's x, y, z), with t = a x r the pitch-line velocity direction of positive
    rotation."""

    name: str
    center: np.ndarray  # point of the axis nearest the mean point (m)
    axis: np.ndarray
    radial: np.ndarray
    tangential: np.ndarray
    generator: np.ndarray  # pitch-cone element through P, from the apex outward
    mean_radius: float
    pitch_angle: float
    spiral_angle: float
    rotation_radius: float  # lambda = (r_P x n) . axis

    @property
    def cone_distance(self) -> float:
        return self.mean_radius / math.sin(self.pitch_angle)

    @property
    def mean_point(self) -> np.ndarray:
        return self.center + self.mean_radius * self.radial

    @property
    def apex(self) -> np.ndarray:
        """Pitch-cone apex on the axis."""
        return self.mean_point - self.cone_distance * self.generator


@dataclass(frozen=True)
class Comparison:
    """A derived value beside the document's table value it replaces."""

    name: str
    derived: float
    table: float | None
    unit: str

    @property
    def deviation(self) -> float | None:
        if self.table is None or self.table == 0:
            return None
        return (self.derived - self.table) / self.table

    @property
    def warn(self) -> bool:
        return self.deviation is not None and abs(self.deviation) > 0.02


@dataclass(frozen=True)
class HypoidGeometry:
    """Everything the dynamic models need from the gear set (SI)."""

    cones: PitchCones
    mean_point: np.ndarray
    pitch_plane_normal: np.ndarray  # N, out of the gear cone toward the pinion
    tooth_trace: np.ndarray
    line_of_action: np.ndarray  # n, unit, force on the gear
    pressure_angle: float  # alpha_nD, the drive flank's generated angle
    pinion: MemberFrame
    gear: MemberFrame
    offset: float
    comparisons: tuple[Comparison, ...]
    coast_line_of_action: np.ndarray | None = None  # n_c, unit, force on the gear (coast)
    coast_pressure_angle: float | None = None  # alpha_nC, the coast flank's generated angle
    flank_angles: FlankAngles | None = None  # design, generated, effective (ISO 23509)

    @property
    def lambda_p(self) -> float:
        return self.pinion.rotation_radius

    @property
    def lambda_g(self) -> float:
        return self.gear.rotation_radius

    @property
    def mesh_vector(self) -> np.ndarray:
        """The mesh vector h: the mesh deflection is delta = h^T X (X in the model's DOF order),
        the generalized mesh force -F_n h."""
        return self.mesh_vector_at(self.line_of_action)

    @property
    def coast_mesh_vector(self) -> np.ndarray:
        """h_c: delta_c = h_c^T X compresses the coast flank, generalized force -F_c h_c."""
        return self.mesh_vector_at(self.coast_line_of_action)

    def mesh_vector_at(self, n: np.ndarray, point: np.ndarray | None = None) -> np.ndarray:
        """[0, lambda_p, n.t_p, n.r_p, n.a_p, -lambda_g, -n.t_g, -n.r_g, -n.a_g, 0] of the
        line of action n (unit, force on the gear) through ``point`` (m, default the mean
        point P), lambda = (r x n) . axis with r from each member's axis to the point; the
        members' frames t, r, a stay those at P (the model's DOFs)."""
        p, g = self.pinion, self.gear
        r = self.mean_point if point is None else point
        lam_p = float(np.cross(r - p.center, n) @ p.axis)
        lam_g = float(np.cross(r - g.center, n) @ g.axis)
        return np.array([
            0.0, lam_p, n @ p.tangential, n @ p.radial, n @ p.axis,
            -lam_g, -(n @ g.tangential), -(n @ g.radial), -(n @ g.axis), 0.0,
        ])

    @property
    def warnings(self) -> tuple[str, ...]:
        return tuple(
            f"{c.name}: derived {c.derived:.4g} {c.unit} differs from the table's "
            f"{c.table:.4g} {c.unit} by {100 * c.deviation:+.1f} %"
            for c in self.comparisons if c.warn
        )


def _gear_side(cones: PitchCones, eta: float, alpha: float):
    """Gear frame, N, tooth trace and n at P(eta), from the gear's cone and spiral angle."""
    r_g, gam = cones.gear_mean_radius, cones.pitch_angle_gear
    rho = np.array([math.cos(eta), math.sin(eta), 0.0])
    tan_g = np.cross(Z_AXIS, rho)
    normal = math.cos(gam) * rho + math.sin(gam) * Z_AXIS
    gen = math.sin(gam) * rho - math.cos(gam) * Z_AXIS
    trace = rotate(gen, normal, HAND * cones.spiral_angle_gear)
    w = np.cross(normal, trace)
    if w @ tan_g < 0:
        w = -w
    n = math.cos(alpha) * w - math.sin(alpha) * normal
    return r_g * rho, rho, tan_g, gen, normal, trace, n


def _pinion_side(point: np.ndarray, offset: float, r_p: float, normal: np.ndarray):
    """Pinion axis at Y = offset on the pinion side of the pitch plane, at distance r_p."""
    dy = point[1] - offset
    if abs(dy) > r_p:
        return None
    dz = math.sqrt(r_p * r_p - dy * dy)
    center = np.array([point[0], offset, point[2] + dz])
    if (center - point) @ normal < 0:  # the pinion lies on the +N side of the pitch plane
        center = np.array([point[0], offset, point[2] - dz])
    rho = (point - center) / r_p
    return center, rho, np.cross(X_AXIS, rho)


def _placement_residual(eta: float, cones: PitchCones, offset: float, alpha: float) -> float:
    """lambda_g/u - lambda_p: zero where the pinion placement is conjugate."""
    point, _, tan_g, _, normal, _, n = _gear_side(cones, eta, alpha)
    side = _pinion_side(point, offset, cones.pinion_mean_radius, normal)
    if side is None:
        return math.nan
    _, _, tan_p = side
    u = cones.gear_mean_radius * math.cos(cones.spiral_angle_gear) / (
        cones.pinion_mean_radius * math.cos(cones.spiral_angle_pinion))
    return cones.gear_mean_radius * (n @ tan_g) / u - cones.pinion_mean_radius * (n @ tan_p)


# A mean-point root is accepted only if it is one (issue: a jump of the residual through a
# discontinuity was taken for a root, giving lambda_g/lambda_p = 3.171 for z2/z1 = 41/11):
# |residual| below ROOT_TOLERANCE of the mean radius r1, the residual continuous across the
# root (its values CONTINUITY_STEPS x the bracket width either side on the line through the
# root, slope checked), lambda_g/lambda_p = z2/z1 to RATIO_TOLERANCE, and the pitch cones
# tangent at P within MAX_TANGENCY_MISS_DEG. The document's literal table angles (built-in
# seed_table) miss by 10.9 deg: the mean-point mode exists to reproduce such tables, so the
# limit is set above that; beyond it the given pitch angles are no hypoid pair at this offset.
ROOT_TOLERANCE = 1e-9
RATIO_TOLERANCE = 1e-12
MAX_TANGENCY_MISS_DEG = 15.0
MEAN_POINT_KEYS = ("pitch_angle_pinion_deg", "pitch_angle_gear_deg", "spiral_angle_pinion_deg",
                   "spiral_angle_gear_deg", "offset_mm")


def _mean_point_error(cones: PitchCones, offset: float, why: str) -> HypoidInputError:
    deg = math.degrees
    values = (deg(cones.pitch_angle_pinion), deg(cones.pitch_angle_gear),
              deg(cones.spiral_angle_pinion), deg(cones.spiral_angle_gear), offset / 1e-3)
    return HypoidInputError(
        "gear_set." + ", ".join(MEAN_POINT_KEYS),
        ", ".join(f"{v:g}" for v in values),
        "a mean-point geometry with a consistent solution (pinion placed conjugately, "
        f"lambda_g/lambda_p = z2/z1, pitch cones tangent at P within "
        f"{MAX_TANGENCY_MISS_DEG:g} deg): {why}")


def _is_root(eta: float, width: float, cones: PitchCones, offset: float, alpha: float) -> bool:
    """A verified zero of the placement residual: small, and the residual continuous and
    crossing there (not a jump through a discontinuity)."""
    scale = cones.pinion_mean_radius
    f0 = _placement_residual(eta, cones, offset, alpha)
    if not (math.isfinite(f0) and abs(f0) <= ROOT_TOLERANCE * scale):
        return False
    h = 1e-3 * width
    fl = _placement_residual(eta - h, cones, offset, alpha)
    fr = _placement_residual(eta + h, cones, offset, alpha)
    if not (math.isfinite(fl) and math.isfinite(fr)):
        return False
    # Continuous with a finite slope: both sides lie within the slope of the wider bracket.
    f_lo = _placement_residual(eta - width, cones, offset, alpha)
    f_hi = _placement_residual(eta + width, cones, offset, alpha)
    if not (math.isfinite(f_lo) and math.isfinite(f_hi)):
        return True  # at the end of the placeable range: the local check above suffices
    bound = 10.0 * max(abs(f_lo), abs(f_hi)) * h / width + ROOT_TOLERANCE * scale
    return abs(fl) <= bound and abs(fr) <= bound


def _solve_eta(cones: PitchCones, offset: float, alpha: float) -> float:
    """Mean-point mode: the gear offset angle that places the pinion conjugately (the
    verified root nearest the first estimate asin(a/r2))."""
    r_g, r_p = cones.gear_mean_radius, cones.pinion_mean_radius
    lo = math.asin(max(-1.0, (offset - r_p) / r_g)) + 1e-9
    hi = math.asin(min(1.0, (offset + r_p) / r_g)) - 1e-9
    grid = np.linspace(lo, hi, 401)
    res = np.array([_placement_residual(e, cones, offset, alpha) for e in grid])
    start = math.asin(min(1.0, offset / r_g))
    brackets = [(grid[i], grid[i + 1]) for i in range(len(grid) - 1)
                if np.isfinite(res[i]) and np.isfinite(res[i + 1]) and res[i] * res[i + 1] <= 0]
    roots = []
    for b in brackets:
        eta = brentq(_placement_residual, *b, args=(cones, offset, alpha), xtol=1e-15,
                     rtol=4 * np.finfo(float).eps)
        if _is_root(eta, b[1] - b[0], cones, offset, alpha):
            roots.append(eta)
    if not roots:
        why = ("no gear offset angle places the pinion conjugately" if not brackets else
               f"the residual only jumps through zero ({len(brackets)} sign change(s), none a "
               "root)")
        raise _mean_point_error(cones, offset, why)
    return min(roots, key=lambda e: abs(e - start))


def _comparisons(s: Scenario, cones: PitchCones) -> tuple[Comparison, ...]:
    t = s.reference_table

    def mid(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None else math.degrees(0.5 * (a + b))

    deg = math.degrees
    rows = [
        Comparison("pinion mean pitch diameter", 2e3 * cones.pinion_mean_radius,
                   None if t.pinion_pitch_diameter is None else 1e3 * t.pinion_pitch_diameter,
                   "mm"),
        Comparison("gear mean pitch diameter", 2e3 * cones.gear_mean_radius,
                   1e3 * s.gear_set.gear_mean_pitch_diameter, "mm"),
        Comparison("gear spiral angle", deg(cones.spiral_angle_gear),
                   None if t.spiral_angle_gear is None else deg(t.spiral_angle_gear), "deg"),
        Comparison("pinion pitch angle (table: mid of face and root cone)",
                   deg(cones.pitch_angle_pinion), mid(t.face_angle_pinion, t.root_angle_pinion),
                   "deg"),
        Comparison("gear pitch angle (table: mid of face and root cone)",
                   deg(cones.pitch_angle_gear), mid(t.face_angle_gear, t.root_angle_gear), "deg"),
        Comparison("pitch-plane offset angle eps'", deg(cones.offset_angle_pitch_plane), None,
                   "deg"),
        Comparison("pinion mean cone distance", 1e3 * cones.pinion_cone_distance, None, "mm"),
        Comparison("gear mean cone distance", 1e3 * cones.gear_cone_distance, None, "mm"),
    ]
    if cones.limit_pressure_angle is not None:
        rows.append(Comparison("limit pressure angle", deg(cones.limit_pressure_angle), None,
                               "deg"))
        rows.append(Comparison("limit curvature radius (= cutter radius)",
                               1e3 * cones.limit_curvature_radius,
                               1e3 * s.gear_set.cutter_radius, "mm"))
    return tuple(rows)


def hypoid_geometry(scenario: Scenario) -> HypoidGeometry:
    """Consistent mean-point geometry of the scenario's gear set (ISO 23509 Method 1 in basic
    mode, the user's angles in mean-point mode); an input error names the keys involved and
    the scenario file."""
    try:
        geo = _hypoid_geometry(scenario)
    except HypoidInputError as exc:
        if exc.source is not None or scenario.source is None:
            raise
        raise HypoidInputError(exc.field, exc.value, exc.allowed, scenario.source) from None
    return geo


def _verify_mean_point(geo: HypoidGeometry, g) -> None:
    """lambda_g/lambda_p = z2/z1 and tangency at P, or the input error naming the keys."""
    ratio = geo.lambda_g / geo.lambda_p
    if not (math.isfinite(ratio) and abs(ratio / g.ratio - 1.0) <= RATIO_TOLERANCE):
        raise _mean_point_error(geo.cones, g.offset,
                                f"lambda_g/lambda_p = {ratio:.12g} instead of z2/z1 = "
                                f"{g.ratio:.12g}")
    miss = next(c.derived for c in geo.comparisons if c.name.startswith("pitch-cone tangency"))
    if not miss <= MAX_TANGENCY_MISS_DEG:
        raise _mean_point_error(geo.cones, g.offset,
                                f"the pitch cones miss tangency at P by {miss:.3g} deg")


def scenario_flank_angles(g: GearSet, cones: PitchCones) -> FlankAngles:
    """The gear set's flank angles with the cones' alpha_lim; an error names the key that set
    the offending design angle (the per-flank key, else the nominal one)."""
    keys = tuple(k if v is not None else "normal_pressure_angle_deg" for k, v in (
        ("design_pressure_angle_drive_deg", g.design_pressure_angle_drive),
        ("design_pressure_angle_coast_deg", g.design_pressure_angle_coast)))
    return flank_angles(g.design_angle_drive, g.design_angle_coast, cones.limit_pressure_angle,
                        g.limit_pressure_angle_factor, keys)


def _hypoid_geometry(scenario: Scenario) -> HypoidGeometry:
    g = scenario.gear_set
    cones = pitch_cones(g)
    flanks = scenario_flank_angles(g, cones)
    alpha = flanks.generated_drive  # the drive flank's line of action (ISO 23509)
    eta = cones.gear_offset_angle
    if eta is None:
        eta = _solve_eta(cones, g.offset, alpha)
        cones = PitchCones(**{**cones.__dict__, "gear_offset_angle": eta})
    point, rho_g, tan_g, gen_g, normal, trace, n = _gear_side(cones, eta, alpha)
    side = _pinion_side(point, g.offset, cones.pinion_mean_radius, normal)
    if side is None:
        raise HypoidInputError("gear_set.offset_mm", 1e3 * g.offset,
                               "an offset the pinion mean radius can reach")
    center_p, rho_p, tan_p = side
    gen_p = math.sin(cones.pitch_angle_pinion) * rho_p + math.cos(cones.pitch_angle_pinion) * X_AXIS
    gear = MemberFrame("gear", np.zeros(3), Z_AXIS.copy(), rho_g, tan_g, gen_g,
                       cones.gear_mean_radius, cones.pitch_angle_gear, cones.spiral_angle_gear,
                       float(np.cross(point, n) @ Z_AXIS))
    pinion = MemberFrame("pinion", center_p, X_AXIS.copy(), rho_p, tan_p, gen_p,
                         cones.pinion_mean_radius, cones.pitch_angle_pinion,
                         cones.spiral_angle_pinion,
                         float(np.cross(point - center_p, n) @ X_AXIS))
    rows = _comparisons(scenario, cones)
    if cones.mode == "mean_point":
        # Given angles need not make the cones tangent at P: say by how much they miss.
        nu_p = (math.cos(cones.pitch_angle_pinion) * rho_p
                - math.sin(cones.pitch_angle_pinion) * X_AXIS)
        miss = math.degrees(math.acos(max(-1.0, min(1.0, -(nu_p @ normal)))))
        rows += (Comparison("pitch-cone tangency miss at P (0 when consistent)", miss, None,
                            "deg"),
                 Comparison("pinion spiral angle at the placed mean point",
                            math.degrees(math.acos(abs(trace @ gen_p))),
                            math.degrees(cones.spiral_angle_pinion), "deg"))
    alpha_c = flanks.generated_coast
    # The coast flank: the same in-plane trace normal w, reversed; separating like the drive.
    w = (n + math.sin(alpha) * normal) / math.cos(alpha)
    n_c = -math.cos(alpha_c) * w - math.sin(alpha_c) * normal
    geo = HypoidGeometry(cones, point, normal, trace, n, alpha, pinion, gear, g.offset, rows,
                         n_c, alpha_c, flanks)
    if cones.mode == "mean_point":
        _verify_mean_point(geo, g)
    return geo

