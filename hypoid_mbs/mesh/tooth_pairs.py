"""The mesh from its tooth pairs: contact ratio, load sharing, LTE(phi) and k(phi).

The document's elastic mesh force is a sum over the N pairs in contact,

    F_ne = sum_j k_j(phi) [delta - e_j(phi)]_+ ,

a pair carrying load only where it is compressed (delta > e_j).

**Contact ratio** (ISO 10300-1:2023 Annex A, virtual cylindrical gears of the hypoid set at
the mean point, with ISO 23509 mean-point data): common virtual spiral angle
beta_v = (beta_m1 + beta_m2)/2 (A.8), mean normal module m_mn = d_m2 cos(beta_m2)/z2, virtual
reference diameters d_v = d_m / cos(delta) (A.1), transverse pressure angle
alpha_vet = atan(tan(alpha_eD)/cos(beta_v)) (A.10) of the drive flank's EFFECTIVE pressure
angle (ISO 23509, :mod:`hypoid_mbs.geometry.flank_angles`; = the design angle at the standard's
f_alim = 1), base diameters d_vb = d_v cos(alpha_vet), tip diameters d_va = d_v + 2 h_am and

    g_va    = 1/2 [sqrt(d_va1^2 - d_vb1^2) - d_v1 sin(alpha_vet)
                   + sqrt(d_va2^2 - d_vb2^2) - d_v2 sin(alpha_vet)]          (A.18)
    p_vet   = pi m_mn cos(alpha_vet) / cos(beta_v)                           (A.17)
    eps_va  = g_va / p_vet                              (transverse/profile, A.23)
    eps_vb  = b_v,eff sin(beta_v) / (pi m_mn)           (face/overlap, A.24)
    eps_vg  = eps_va + eps_vb                           (virtual contact ratio, A.25)

with the effective face width of the virtual gear (A.19-A.21; the wheel's contact pattern
b_2,eff projected with the pitch-plane offset angle zeta_mp = beta_m1 - beta_m2 and the axial
offset angle zeta_m):

    theta_mp = atan(sin(delta_2) tan(zeta_m)),   gamma' = theta_mp - zeta_mp/2,
    b_v,eff  = [b_2,eff / cos(zeta_mp/2) - g_va cos(alpha_vet) tan(zeta_mp/2)]
               / [1 - tan(gamma') tan(zeta_mp/2)],

b_2,eff = 0.85 b where the contact pattern is not known (A.2.4), else
``[tooth_pairs] effective_face_width_mm`` (a measured pattern or an LTCA); for a spiral bevel
pair (zeta = 0) b_v,eff = b_2,eff. The standard's text was not at hand: the formulas are as a
public implementation of the 2023 edition transcribes them, and they reproduce the worked
examples of ISO/TR 10300-30 to their printed digits (tests/test_contact_ratio.py: Sample 1,
spiral bevel, eps 1.165 + 1.227 = 2.392; Sample 2, hypoid, b_v,eff = 24.880 mm, eps 1.010 +
2.096 = 3.106). The 2014 edition's virtual radii r_m cos^2(beta_v)/(cos(delta) cos^2(beta_m))
and the full face width b are not used any more (seed: eps 1.053 + 1.886 = 2.940 with them).

The root sum of squares sqrt(eps_va^2 + eps_vb^2), the form of AGMA 2003's modified contact
ratio m_o = sqrt(m_p^2 + m_F^2), is not ISO's; it stays selectable as
``[tooth_pairs] contact_ratio_form = "root_sum_square"`` and is labelled so in every report.

Mean addenda from ISO 23509: working depth h_mw = 2 m_mn k_hap, gear h_am2 = c_ham h_mw,
pinion h_am1 = h_mw - h_am2, Gleason's c_ham = 0.21 + 0.29/u^2 unless given. (ISO formulas as
recalled; ``[tooth_pairs] contact_ratio`` overrides the total with an LTCA value.)

**Pairs**: pair j engages over phi in [2 pi j, 2 pi (j + eps_g)); its roll parameter is
s = (phi - 2 pi j)/(2 pi eps_g) in [0, 1), so ceil(eps_g) pairs are in contact at most.

- Stiffness over the engagement: ``sine2`` k_j = k_pk sin^2(pi s) (smooth, zero with zero slope
  at entry and exit: the contact ellipse of a localized bearing enters and leaves the flank
  gradually; the bell-shaped pair stiffness of Cai, ASME J. Mech. Des. 117 (1995) 460, for
  helical pairs is of this kind), or ``parabolic`` k_j = k_pk 4 s (1 - s). k_pk is set so
  that the mean mesh stiffness with every pair loaded is the scenario's k_bar:
  k_pk = k_bar/(eps_g mean(profile)), mean = 1/2 (sine2), 2/3 (parabolic).
**Coast flank** (``flank="coast"``, a reversed load T_L < 0, :mod:`hypoid_mbs.model.
linear_model`): the pairs mesh on the teeth's other side, with the coast flank's effective
pressure angle alpha_eC in the contact ratio (equal to alpha_eD at ISO 23509's f_alim = 1),
its rotation radii |lambda_c| projecting the pitch errors, whose signs flip (a tooth ahead of
its place moves its coast side away from the mating tooth), and the same ease-off and pair
stiffness (the coast flank's own are seldom known apart).

- Error e_j = ease-off + pitch errors. The contact path of a localized hypoid bearing runs
  diagonally across the flank, crossing the face width and the active profile over one
  engagement, so lengthwise crowning C_b and profile relief C_a (relief at the path's ends
  against its middle) both add as parabolas in roll: e_ease = (C_b + C_a)(2 s - 1)^2.
  Pitch errors (``pitch_errors``, sign convention in :mod:`hypoid_mbs.mesh.pitch_errors`):
  teeth are numbered in each member's direction of rotation, so tooth k + 1 meshes one cycle
  before tooth k and pair j meshes pinion tooth (-j) mod z1 and gear tooth (-j) mod z2; a
  pinion tooth ahead of its place (F_p > 0) loads its pair earlier, e_j -= lambda_p F_p /
  (d_T1/2), a gear tooth ahead unloads it, e_j += lambda_g F_p / (d_T2/2). The pattern repeats
  over the hunting-tooth cycle of lcm(z1, z2) mesh cycles (451 for 11/41).

**Quasi-static load sharing** at T_L: for each phi the deflection delta solves
sum_j k_j max(delta - e_j, 0) = F_n_bar (piecewise linear and increasing: exact solution by
sorting the e_j). LTE(phi) = delta(phi) (about its mean) and k(phi) = sum of the loaded k_j
(the tangent mesh stiffness). With no errors, LTE = F_n_bar/k(phi) up to a constant.

:class:`ToothPairMesh` has the interface of :class:`~hypoid_mbs.mesh.excitation.MeshExcitation`
(``coefficients``, ``harmonics``, ``lte``, ``dlte_dphi``, ``stiffness``, ``mean_stiffness``), so
every solver takes it. ``lte`` and ``stiffness`` evaluate the same truncated Fourier series the
analytic solvers use; the exact load-sharing values are :meth:`ToothPairMesh.load_sharing`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.geometry.hypoid import HypoidGeometry
from hypoid_mbs.mesh.excitation import MeshExcitation
from hypoid_mbs.mesh.pitch_errors import (
    PitchTolerances,
    check_user_deviations,
    draw_single_pitch_deviations,
    pitch_tolerances,
    tooth_positions,
)
from hypoid_mbs.model.linear_model import TG, TP, linear_model
from hypoid_mbs.parameters.scenario import Scenario

PROFILE_MEAN = {"sine2": 0.5, "parabolic": 2.0 / 3.0}
CHUNK_ENTRIES = 2_000_000  # complex entries per chunk of a series evaluation (32 MB)


# The forms of the total contact ratio (``[tooth_pairs] contact_ratio_form``), as reports
# name them.
CONTACT_RATIO_FORMS = {
    "sum": "ISO 10300-1 Annex A eps_v_gamma = eps_v_alpha + eps_v_beta",
    "root_sum_square": "AGMA 2003's modified contact ratio sqrt(eps_v_alpha^2 + eps_v_beta^2)",
}
# A.2.4: the contact pattern's share of the face width where it is not known.
EFFECTIVE_FACE_WIDTH_SHARE = 0.85


@dataclass(frozen=True)
class ContactRatio:
    """Virtual cylindrical gears at the mean point (ISO 10300-1 Annex A) and their ratios."""

    transverse: float  # eps_v_alpha
    face: float  # eps_v_beta
    total: float  # eps_v_gamma used by the pair model (override if given)
    virtual_spiral_angle: float  # beta_v (rad)
    normal_module: float  # m_mn (m)
    mean_addendum_pinion: float  # h_am1 (m)
    mean_addendum_gear: float  # h_am2 (m)
    transverse_pressure_angle: float  # alpha_vet (rad)
    source: str  # "iso10300", "agma2003" (root sum of squares) or "scenario"
    virtual_diameters: tuple[float, float] = (math.nan, math.nan)  # d_v1, d_v2 (m)
    path_of_contact: float = math.nan  # g_va (m)
    wheel_effective_face_width: float = math.nan  # b_2,eff (m)
    effective_face_width: float = math.nan  # b_v,eff (m)

    @property
    def description(self) -> str:
        """What the total is, for reports."""
        return {"iso10300": CONTACT_RATIO_FORMS["sum"],
                "agma2003": CONTACT_RATIO_FORMS["root_sum_square"],
                "scenario": "given: [tooth_pairs] contact_ratio"}[self.source]

    @property
    def label(self) -> str:
        """Its short name, for one-line reports."""
        return {"iso10300": "ISO 10300-1", "agma2003": "AGMA 2003's modified contact ratio",
                "scenario": "given"}[self.source]


def pair_profile(s: np.ndarray, profile: str) -> np.ndarray:
    """Unit stiffness profile over the engagement (0 outside 0 <= s < 1)."""
    inside = (s >= 0.0) & (s < 1.0)
    if profile == "sine2":
        shape = np.sin(np.pi * s) ** 2
    elif profile == "parabolic":
        shape = 4.0 * s * (1.0 - s)
    else:
        raise HypoidInputError("tooth_pairs.stiffness_profile", profile,
                               "one of " + ", ".join(repr(p) for p in PROFILE_MEAN))
    return np.where(inside, shape, 0.0)


def virtual_contact_ratios(d_m: tuple[float, float], delta: tuple[float, float],
                           beta_m: tuple[float, float], h_am: tuple[float, float],
                           m_mn: float, alpha_e: float, b2_eff: float,
                           zeta_mp: float = 0.0, zeta_m: float = 0.0,
                           ) -> tuple[float, float, float, float, float]:
    """eps_v_alpha, eps_v_beta, alpha_vet, g_va and b_v,eff of ISO 10300-1:2023 Annex A
    (module docstring) from mean diameters, pitch angles, spiral angles and mean addenda of
    pinion and wheel, the mean normal module, the drive flank's effective pressure angle, the
    wheel's effective face width and the offset angles zeta_mp, zeta_m (0: spiral bevel)."""
    beta_v = 0.5 * (beta_m[0] + beta_m[1])
    alpha_vet = math.atan(math.tan(alpha_e) / math.cos(beta_v))
    path = 0.0
    for dm, d, h in zip(d_m, delta, h_am, strict=True):
        d_v = dm / math.cos(d)
        path += math.sqrt((d_v + 2.0 * h) ** 2 - (d_v * math.cos(alpha_vet)) ** 2) \
            - d_v * math.sin(alpha_vet)
    g_va = 0.5 * path
    eps_a = g_va * math.cos(beta_v) / (math.pi * m_mn * math.cos(alpha_vet))
    half = 0.5 * zeta_mp
    gamma_p = math.atan(math.sin(delta[1]) * math.tan(zeta_m)) - half
    b_v_eff = ((b2_eff / math.cos(half) - g_va * math.cos(alpha_vet) * math.tan(half))
               / (1.0 - math.tan(gamma_p) * math.tan(half)))
    eps_b = b_v_eff * math.sin(beta_v) / (math.pi * m_mn)
    return eps_a, eps_b, alpha_vet, g_va, b_v_eff


def contact_ratio(scenario: Scenario, geometry: HypoidGeometry,
                  flank: str = "drive") -> ContactRatio:
    """Total contact ratio of the hypoid set (ISO 10300-1:2023 Annex A virtual cylindrical
    gears; module docstring) on the drive or the coast flank."""
    g, tp = scenario.gear_set, scenario.tooth_pairs
    cones = geometry.cones
    b1, b2 = cones.spiral_angle_pinion, cones.spiral_angle_gear
    m_mn = 2.0 * cones.gear_mean_radius * math.cos(b2) / g.teeth_gear
    h_mw = 2.0 * m_mn * tp.working_depth_factor
    c_ham = tp.gear_addendum_ratio if tp.gear_addendum_ratio is not None else (
        0.21 + 0.29 / g.ratio**2)
    h_am2 = c_ham * h_mw
    h_am1 = h_mw - h_am2
    b2_eff = (EFFECTIVE_FACE_WIDTH_SHARE * g.face_width if tp.effective_face_width is None
              else tp.effective_face_width)
    if not b2_eff <= g.face_width:
        raise HypoidInputError("tooth_pairs.effective_face_width_mm", b2_eff * 1e3,
                               f"at most face_width_mm = {g.face_width * 1e3:g} (the contact "
                               "pattern lies on the face)")
    flanks = geometry.flank_angles
    if flank == "coast":
        alpha_e = (flanks.effective_coast if flanks is not None
                   else geometry.coast_pressure_angle)
    else:
        alpha_e = flanks.effective_drive if flanks is not None else geometry.pressure_angle
    d_m = (2.0 * cones.pinion_mean_radius, 2.0 * cones.gear_mean_radius)
    delta = (cones.pitch_angle_pinion, cones.pitch_angle_gear)
    # zeta_mp = beta_m1 - beta_m2 (ISO 23509), zeta_m: the axial-plane offset angle eta of the
    # placement (both 0 for a spiral bevel pair).
    zeta_m = cones.gear_offset_angle or 0.0
    eps_a, eps_b, alpha_vet, g_va, b_v_eff = virtual_contact_ratios(
        d_m, delta, (b1, b2), (h_am1, h_am2), m_mn, alpha_e, b2_eff, b1 - b2, zeta_m)
    if not b_v_eff > 0.0:
        given = tp.effective_face_width is not None
        raise HypoidInputError(
            "tooth_pairs.effective_face_width_mm" if given else "gear_set.face_width_mm",
            (b2_eff if given else g.face_width) * 1e3,
            f"a contact pattern (b_2,eff = {b2_eff * 1e3:.4g} mm) wide enough that the virtual "
            f"gear's effective face width (ISO 10300-1 A.19) is > 0: got "
            f"{b_v_eff * 1e3:.4g} mm at the pitch-plane offset angle "
            f"{math.degrees(b1 - b2):.3f} deg")
    # ISO 10300-1 Annex A, formula A.25 (module docstring); AGMA 2003's form on request.
    if tp.contact_ratio_form == "sum":
        total, source = eps_a + eps_b, "iso10300"
    else:
        total, source = math.hypot(eps_a, eps_b), "agma2003"
    if tp.contact_ratio is not None:
        total, source = tp.contact_ratio, "scenario"
    if not total > 1.0:
        raise HypoidInputError(
            "tooth_pairs.contact_ratio" if source == "scenario" else "gear_set.face_width_mm",
            round(total, 4) if source == "scenario" else g.face_width * 1e3,
            f"a total contact ratio > 1 (got {total:.4f} from {source}); with a pair stiffness "
            "vanishing at entry and exit, eps <= 1 leaves the mesh without stiffness at the "
            "hand-over")
    return ContactRatio(eps_a, eps_b, total, 0.5 * (b1 + b2), m_mn, h_am1, h_am2, alpha_vet,
                        source, tuple(dm / math.cos(d) for dm, d in zip(d_m, delta,
                                                                         strict=True)),
                        g_va, b2_eff, b_v_eff)


@dataclass(frozen=True)
class MemberPitch:
    """One member's single pitch deviations f_pt,i (m, teeth in the direction of rotation),
    the tolerances they were drawn to (None for a user's list), d_T and lambda (m)."""

    name: str
    single_pitch: np.ndarray
    tolerances: PitchTolerances | None
    tolerance_diameter: float
    lam: float


def member_pitch_deviations(scenario: Scenario, geometry: HypoidGeometry,
                            ratio: ContactRatio) -> tuple[MemberPitch, MemberPitch]:
    """The pinion's and the gear's single pitch deviations (drawn or the user's)."""
    g, tp = scenario.gear_set, scenario.tooth_pairs
    z = (g.teeth_pinion, g.teeth_gear)
    cones = geometry.cones
    members = (("pinion", cones.pinion_mean_radius, cones.pitch_angle_pinion,
                ratio.mean_addendum_pinion, geometry.lambda_p, tp.single_pitch_tolerance_pinion,
                tp.pitch_errors_pinion),
               ("gear", cones.gear_mean_radius, cones.pitch_angle_gear,
                ratio.mean_addendum_gear, geometry.lambda_g, tp.single_pitch_tolerance_gear,
                tp.pitch_errors_gear))
    rng = np.random.default_rng(tp.pitch_error_seed)
    out = []
    for (name, r_m, delta, h_am, lam, tol, user), teeth in zip(members, z, strict=True):
        d_t = 2.0 * r_m + 2.0 * h_am * math.cos(delta)  # ISO 17485 tolerance diameter
        if tp.pitch_errors == "user":
            f = check_user_deviations(user, teeth, f"tooth_pairs.pitch_errors_{name}_um")
            tols = None
        else:
            tols = pitch_tolerances(g.accuracy_grade, d_t, ratio.normal_module, tol)
            f = draw_single_pitch_deviations(teeth, tols, rng,
                                             f"tooth_pairs.single_pitch_tolerance_{name}_um")
        out.append(MemberPitch(name, f, tols, d_t, lam))
    return out[0], out[1]


def _tooth_position_errors(scenario: Scenario, geometry: HypoidGeometry,
                           ratio: ContactRatio, flank: str = "drive"
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Per-tooth position errors along the flank's line of action (m), pinion and gear."""
    g, tp = scenario.gear_set, scenario.tooth_pairs
    if tp.pitch_errors == "none":
        return np.zeros(g.teeth_pinion), np.zeros(g.teeth_gear)
    out = []
    h_c = geometry.coast_mesh_vector if flank == "coast" else None
    for m in member_pitch_deviations(scenario, geometry, ratio):
        # arc at d_T/2 -> rotation -> displacement along the line of action (lambda),
        # with the measuring convention of mesh.pitch_errors: F_p > 0 = tooth ahead in the
        # member's direction of rotation; a pinion tooth ahead closes its pair's gap (e -= ...),
        # a gear tooth ahead opens it (e += ...). Tooth k + 1 is ahead of tooth k, so it meshes
        # one mesh cycle earlier: pair j meshes tooth (-j) mod z (mesh_order).
        sign = -1.0 if m.name == "pinion" else 1.0
        lam = m.lam
        if h_c is not None:  # the coast side: signs flip, the coast flank's |lambda_c|
            sign, lam = -sign, abs(float(h_c[TP if m.name == "pinion" else TG]))
        out.append(mesh_order(sign * tooth_positions(m.single_pitch) * lam
                              / (0.5 * m.tolerance_diameter)))
    return out[0], out[1]


def mesh_order(per_tooth: np.ndarray) -> np.ndarray:
    """Per-tooth values (teeth numbered in the direction of rotation) in the order the teeth
    enter the mesh: entry j is tooth (-j) mod z."""
    z = per_tooth.size
    return per_tooth[(-np.arange(z)) % z]


@dataclass(frozen=True)
class LoadSharing:
    """Exact quasi-static load sharing at phases ``phi`` (arrays over phi, pairs)."""

    phi: np.ndarray  # (N,)
    deflection: np.ndarray  # delta (N,), absolute (m)
    stiffness: np.ndarray  # k(phi) = sum of loaded k_j (N,)
    pair_stiffness: np.ndarray  # k_j (N, P)
    pair_error: np.ndarray  # e_j (N, P), inf where not engaged
    pair_force: np.ndarray  # k_j max(delta - e_j, 0) (N, P)

    @property
    def loaded_pairs(self) -> np.ndarray:
        return np.sum(self.pair_force > 0.0, axis=1)

    @property
    def engaged_pairs(self) -> np.ndarray:
        return np.sum(self.pair_stiffness > 0.0, axis=1)


def share_load(k: np.ndarray, e: np.ndarray, force: float) -> np.ndarray:
    """delta with sum_j k_j max(delta - e_j, 0) = force, row by row (k: (N, P), e: (N, P)).

    The left side is piecewise linear and increasing in delta, with kinks at the e_j: sort
    them, and on the segment where m pairs are loaded delta = (F + sum k e)/(sum k); the answer
    is the first segment whose delta does not reach the next pair's error.
    """
    e_fin = np.where(k > 0.0, e, np.inf)
    order = np.argsort(e_fin, axis=1)
    ks = np.take_along_axis(np.where(k > 0.0, k, 0.0), order, axis=1)
    es = np.take_along_axis(e_fin, order, axis=1)
    ke = np.where(ks > 0.0, ks * np.where(np.isfinite(es), es, 0.0), 0.0)
    k_cum, ke_cum = np.cumsum(ks, axis=1), np.cumsum(ke, axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        cand = (force + ke_cum) / k_cum
    nxt = np.concatenate([es[:, 1:], np.full((len(es), 1), np.inf)], axis=1)
    valid = (k_cum > 0.0) & (cand <= nxt)
    if not np.all(valid.any(axis=1)):
        raise HypoidInputError("tooth_pairs", "no loaded pair",
                               "a mesh with at least one engaged pair at every phase")
    first = np.argmax(valid, axis=1)
    return cand[np.arange(len(cand)), first]


@dataclass(frozen=True)
class ToothPairSet:
    """The pairs themselves: engagement, stiffness profile and errors (module docstring)."""

    contact_ratio: float  # eps_g: engagement length in mesh cycles
    peak_pair_stiffness: float  # k_pk (N/m)
    profile: str  # "sine2" or "parabolic"
    ease_off: float  # C_b + C_a (m)
    pinion_errors: np.ndarray  # per tooth, along the line of action (m)
    gear_errors: np.ndarray

    @property
    def pairs(self) -> int:
        """Most pairs in contact at once: ceil(eps)."""
        return math.ceil(self.contact_ratio - 1e-12)

    def pair_state(self, phi: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """k_j, e_j and de_j/dphi of the candidate pairs at phi: arrays (N, ceil(eps) + 1);
        e_j is inf where a pair is not engaged."""
        phi = np.atleast_1d(np.asarray(phi, dtype=float))
        z1, z2 = len(self.pinion_errors), len(self.gear_errors)
        newest = np.floor(phi / (2.0 * math.pi)).astype(np.int64)
        j = newest[:, None] - np.arange(self.pairs + 1)[None, :]
        span = 2.0 * math.pi * self.contact_ratio
        s = (phi[:, None] - 2.0 * math.pi * j) / span
        k = self.peak_pair_stiffness * pair_profile(s, self.profile)
        u = 2.0 * s - 1.0
        e = self.ease_off * u**2 + self.pinion_errors[j % z1] + self.gear_errors[j % z2]
        return k, np.where(k > 0.0, e, np.inf), self.ease_off * 4.0 * u / span

    def load_sharing(self, phi: np.ndarray | float, force: float) -> LoadSharing:
        """Exact quasi-static load sharing at phi under the mesh force F."""
        phi = np.atleast_1d(np.asarray(phi, dtype=float))
        k, e, _ = self.pair_state(phi)
        delta = share_load(k, e, force)
        pair_force = np.where(k > 0.0, k * np.maximum(delta[:, None] - e, 0.0), 0.0)
        k_loaded = np.sum(np.where(pair_force > 0.0, k, 0.0), axis=1)
        return LoadSharing(phi, delta, k_loaded, k, e, pair_force)


@dataclass(frozen=True)
class ToothPairMesh:
    """Mesh from its tooth pairs; the interface of ``MeshExcitation`` (module docstring)."""

    pair_set: ToothPairSet
    ratios: ContactRatio
    static_mesh_force: float  # F_n_bar (N)
    cycles: int  # mesh cycles in one period (1, or the hunting-tooth cycle)
    phase: np.ndarray  # sample phases over the period (rad)
    deflection: np.ndarray  # delta at the samples (m)
    sampled_stiffness: np.ndarray  # k(phi) at the samples (N/m)
    lte_series: MeshExcitation  # on psi = phi / cycles
    stiffness_series: MeshExcitation  # variation of k about its mean, on psi
    source: str = "tooth_pairs"
    flank: str = "drive"  # the flank the pairs mesh on (module docstring)

    @property
    def contact_ratio(self) -> float:
        """Total contact ratio eps_g used by the pairs."""
        return self.pair_set.contact_ratio

    @property
    def pairs(self) -> int:
        """Most pairs in contact at once: ceil(eps)."""
        return self.pair_set.pairs

    @property
    def period(self) -> float:
        """Period of LTE and k in mesh phase (rad)."""
        return 2.0 * math.pi * self.cycles

    @property
    def coefficients(self) -> np.ndarray:
        """c_n of LTE = Re sum c_n exp(i n phi), orders :attr:`harmonics`."""
        return self.lte_series.coefficients

    @property
    def harmonics(self) -> np.ndarray:
        """Orders in mesh phase: 1..H (whole numbers) or m/cycles over a hunting cycle."""
        n = self.lte_series.harmonics
        return n if self.cycles == 1 else n / self.cycles

    @property
    def stiffness_coefficients(self) -> np.ndarray:
        """Fourier coefficients of k(phi) - k_mean, orders :attr:`harmonics`."""
        return self.stiffness_series.coefficients

    @property
    def mean_stiffness(self) -> float:
        return self.stiffness_series.mean_stiffness

    @property
    def mean_deflection(self) -> float:
        """Mean quasi-static mesh deflection (m): the constant dropped from LTE."""
        return float(np.mean(self.deflection))

    def _series_at(self, evaluate, phi: np.ndarray | float) -> np.ndarray:
        """Evaluate a series at phi/cycles in chunks: the series builds a (points x orders)
        matrix, which over a hunting-tooth cycle (~1e4 orders) must stay bounded."""
        psi = np.asarray(phi, dtype=float) / self.cycles
        flat = psi.ravel()
        step = max(1, CHUNK_ENTRIES // len(self.coefficients))
        if flat.size <= step:
            return evaluate(psi)
        out = np.concatenate([evaluate(flat[i:i + step]) for i in range(0, flat.size, step)])
        return out.reshape(psi.shape)

    def lte(self, phi: np.ndarray | float) -> np.ndarray:
        return self._series_at(self.lte_series.lte, phi)

    def dlte_dphi(self, phi: np.ndarray | float) -> np.ndarray:
        return self._series_at(self.lte_series.dlte_dphi, phi) / self.cycles

    def stiffness(self, phi: np.ndarray | float) -> np.ndarray:
        return self.mean_stiffness + self._series_at(self.stiffness_series.lte, phi)

    def load_sharing(self, phi: np.ndarray | float, force: float | None = None) -> LoadSharing:
        """Exact quasi-static load sharing at phi under F (default F_n_bar)."""
        return self.pair_set.load_sharing(phi, self.static_mesh_force if force is None
                                          else force)

    def table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The sampled period as (phase_deg, LTE about its mean in um, k in N/m)."""
        return (np.degrees(self.phase), 1e6 * (self.deflection - self.mean_deflection),
                self.sampled_stiffness)


def _series(samples: np.ndarray, harmonics: int) -> tuple[float, np.ndarray]:
    """Mean and c_1..c_H of a uniformly sampled periodic function (x = mean + Re sum c e^{i})."""
    spec = np.fft.rfft(samples) / len(samples)
    return float(spec[0].real), 2.0 * spec[1:harmonics + 1]


def tooth_pair_mesh(scenario: Scenario, model=None, flank: str = "drive") -> ToothPairMesh:
    """The scenario's mesh from its tooth pairs, load shared quasi-statically at T_L, on
    ``flank`` ("coast": T_L < 0, module docstring). ``model``: the scenario's linear model when
    already built (it does not depend on the tooth-pair settings: the draws of a tolerance
    Monte Carlo share one); its flank is then the mesh's."""
    tp, g = scenario.tooth_pairs, scenario.gear_set
    model = linear_model(scenario, flank) if model is None else model
    flank = model.flank
    geo = model.geometry
    ratios = contact_ratio(scenario, geo, flank)
    eps = ratios.total
    k_pk = scenario.stiffness.mesh_mean / (eps * PROFILE_MEAN[tp.stiffness_profile])
    if 2 * tp.harmonics >= tp.samples_per_cycle:
        raise HypoidInputError("tooth_pairs.harmonics", tp.harmonics,
                               f"< samples_per_cycle/2 = {tp.samples_per_cycle // 2} (Nyquist)")
    e_p, e_g = _tooth_position_errors(scenario, geo, ratios, flank)
    cycles = 1 if tp.pitch_errors == "none" else math.lcm(g.teeth_pinion, g.teeth_gear)
    n = cycles * tp.samples_per_cycle
    phase = 2.0 * math.pi * cycles * np.arange(n) / n
    pair_set = ToothPairSet(eps, k_pk, tp.stiffness_profile, tp.crowning + tp.profile_relief,
                            e_p, e_g)
    shared = pair_set.load_sharing(phase, model.static_mesh_force)
    _, c_lte = _series(shared.deflection, tp.harmonics * cycles)
    k_mean, c_k = _series(shared.stiffness, tp.harmonics * cycles)
    return ToothPairMesh(pair_set, ratios, model.static_mesh_force, cycles, phase,
                         shared.deflection, shared.stiffness, MeshExcitation(c_lte, k_mean),
                         MeshExcitation(c_k, k_mean), flank=flank)
