"""The 10-DOF lumped-parameter model of the document: M, Ks, mean mesh stiffness, C, statics.

DOF order: X = [theta_m, theta_p, x_p, y_p, z_p, theta_g, x_g, y_g, z_g, theta_L],
SI (rad, m). x, y, z are each member's tangential, radial and axial directions at the mean
point. The document's equation of motion

    M X'' + C X' + [Ks + Km(t)] X = F0 + Fe(t)

is linearized about the mean mesh stiffness, K = Ks + k_bar h h^T.

**Flank.** ``linear_model(scenario, flank="drive")`` is the model of every result so far: the
mesh vector h of the drive flank's line of action n (T_L > 0). ``flank="coast"`` builds the
same model on the coast flank (the load drives the gear backwards, T_L < 0): the mesh vector
is h_c of the coast line of action n_c (:mod:`hypoid_mbs.geometry.hypoid`), so the mesh
deflection delta_c = h_c^T X > 0 compresses the coast flank, the static mesh force is
F_c = k_bar h_c^T X_bar = |T_L| / |lambda_c,g|, |lambda_c| = r cos(alpha_nC) cos(beta). The
mesh's stiffness k_bar and damper c = 2 zeta sqrt(k_bar m_e) (m_e of the drive flank's radii)
are the drive flank's, as in the multibody models' coast contact: contact properties the coast
flank is assumed to share (its own are seldom known apart). The flank is an explicit
choice, not read from the sign of T_L: the multibody models build the drive-flank model at a
reversed torque too (their coast flank is a second, unilateral contact beside it).

**Mesh point and line of action of a loaded contact.** LTCA tables may give the mesh point
r_M and the line of action n_M at their load (:mod:`hypoid_mbs.mesh.lte_table`: mm and unit
cosines in the file, in the frame of :mod:`hypoid_mbs.geometry.hypoid`, n_M the direction of
the force on the gear, as n and n_c are). ``linear_model(..., mesh_point=r_M,
line_of_action=n_M)`` builds h from them exactly as the geometry builds it at P
(``HypoidGeometry.mesh_vector_at``): translational rows the projections of n_M on the member
frames at P (the DOFs' directions), rotational rows lambda = ((r_M - c) x n_M) . axis about
each member's axis. Either may be given alone (the other stays P, or the flank's n). The
rigid-body mode, the input torque and hence F_n_bar = T_L / lambda_g follow those lever arms
(the kernel of K: a rotation theta_g / theta_p = lambda_p / lambda_g leaves that mesh
undeformed); k_bar, c and m_e stay as without them. Given P and the flank's n, the model is
the one without them: bit for bit on the drive flank, to round-off on the coast flank (whose
chain ratio is then its own lambda_c,p / lambda_c,g, equal to the drive's to 1e-12).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.geometry.hypoid import HypoidGeometry, hypoid_geometry
from hypoid_mbs.model.damping import modal_damping_matrix
from hypoid_mbs.model.elastic_modes import checked_elastic_modes
from hypoid_mbs.parameters.scenario import Scenario

DOF_NAMES: tuple[str, ...] = (
    "theta_m", "theta_p", "x_p", "y_p", "z_p", "theta_g", "x_g", "y_g", "z_g", "theta_L",
)
TM, TP, XP, YP, ZP, TG, XG, YG, ZG, TL = range(10)
FLANKS = ("drive", "coast")
PINION_TRANSLATIONS = (XP, YP, ZP)
GEAR_TRANSLATIONS = (XG, YG, ZG)


@dataclass(frozen=True)
class LinearModel:
    """Matrices (10x10, SI, DOF order theta_m, theta_p, x_p, y_p, z_p, theta_g, x_g, y_g, z_g,
    theta_L) and the static state under T_L."""

    scenario: Scenario
    geometry: HypoidGeometry
    M: np.ndarray
    Ks: np.ndarray  # supports and shafts
    K: np.ndarray  # Ks + k_bar h h^T
    Cs: np.ndarray  # support and shaft dampers (zero with modal damping)
    C: np.ndarray  # Cs + c_mesh h h^T, or the modal damping matrix (model.damping)
    mesh_vector: np.ndarray  # h
    mesh_stiffness: float  # k_bar (N/m)
    mesh_damping: float  # c = 2 zeta sqrt(k_bar m_e) (N s/m)
    equivalent_mesh_mass: float  # m_e = 1/(lambda_p^2/I_p + lambda_g^2/I_g)
    rigid_body_mode: np.ndarray  # phi_0, mass-normalized
    static_load: np.ndarray  # F0
    static_state: np.ndarray  # X_bar, M-orthogonal to phi_0
    input_torque: float  # T_m = T_L lambda_p / lambda_g
    dof_names: tuple[str, ...] = DOF_NAMES
    # Elastic modes on the complement of phi_0 (model.elastic_modes), checked at assembly.
    elastic_omega2: np.ndarray | None = None  # (9,) ascending
    elastic_shapes: np.ndarray | None = None  # (10, 9) mass-normalized
    flank: str = "drive"  # the flank the mesh vector belongs to (module docstring)
    mesh_point: np.ndarray | None = None  # r_M (m) h is built at; None: the mean point P
    line_of_action: np.ndarray | None = None  # n_M h is built from; None: the flank's n

    @property
    def static_mesh_force(self) -> float:
        """F_n_bar = k_bar h^T X_bar (equals |T_L| / |lambda_g| of the model's flank)."""
        return float(self.mesh_stiffness * (self.mesh_vector @ self.static_state))

    @property
    def static_mesh_deflection(self) -> float:
        """delta_bar = h^T X_bar (m)."""
        return float(self.mesh_vector @ self.static_state)


def _spring(K: np.ndarray, i: int, j: int | None, k: float) -> None:
    """Add a spring between DOFs i and j (j None: to ground)."""
    K[i, i] += k
    if j is not None:
        K[j, j] += k
        K[i, j] -= k
        K[j, i] -= k


def mass_matrix(s: Scenario) -> np.ndarray:
    m = s.mass
    return np.diag([m.input_inertia, m.pinion_inertia, m.pinion_mass, m.pinion_mass,
                    m.pinion_mass, m.gear_inertia, m.gear_mass, m.gear_mass, m.gear_mass,
                    m.output_inertia])


def structural_matrices(s: Scenario) -> tuple[np.ndarray, np.ndarray]:
    """Ks and Cs: shafts between theta_m-theta_p and theta_g-theta_L, supports to ground.

    Dampers from ratios: support c = 2 zeta sqrt(k m) with the member's mass, shaft
    c = 2 zeta sqrt(k J) with J = J1 J2 / (J1 + J2) of the two inertias it joins.
    """
    st, m, d = s.stiffness, s.mass, s.damping
    Ks, Cs = np.zeros((10, 10)), np.zeros((10, 10))
    for (i, j), k, j1, j2 in (((TM, TP), st.input_shaft, m.input_inertia, m.pinion_inertia),
                              ((TG, TL), st.output_shaft, m.gear_inertia, m.output_inertia)):
        _spring(Ks, i, j, k)
        _spring(Cs, i, j, 2 * d.shaft_ratio * math.sqrt(k * j1 * j2 / (j1 + j2)))
    for dofs, ks, mass in ((PINION_TRANSLATIONS, st.support_pinion, m.pinion_mass),
                           (GEAR_TRANSLATIONS, st.support_gear, m.gear_mass)):
        for i, k in zip(dofs, ks, strict=True):
            _spring(Ks, i, None, k)
            _spring(Cs, i, None, 2 * d.support_ratio * math.sqrt(k * mass))
    return Ks, Cs


def stiffness_parts(s: Scenario, h: np.ndarray, k_bar: float) -> dict[str, np.ndarray]:
    """K split by the scenario key that sets each spring (they sum to K = Ks + k_bar h h^T):
    phi^T part phi is the strain energy (x2) a mode stores in that key's springs, which names
    the keys behind a mode (model.elastic_modes)."""
    st = s.stiffness
    parts = {key: np.zeros((10, 10)) for key in (
        "stiffness.input_shaft_stiffness_nm_per_rad", "stiffness.output_shaft_stiffness_nm_per_rad",
        "stiffness.support_stiffness_pinion_n_per_m", "stiffness.support_stiffness_gear_n_per_m")}
    _spring(parts["stiffness.input_shaft_stiffness_nm_per_rad"], TM, TP, st.input_shaft)
    _spring(parts["stiffness.output_shaft_stiffness_nm_per_rad"], TG, TL, st.output_shaft)
    for key, dofs, ks in (("stiffness.support_stiffness_pinion_n_per_m", PINION_TRANSLATIONS,
                           st.support_pinion),
                          ("stiffness.support_stiffness_gear_n_per_m", GEAR_TRANSLATIONS,
                           st.support_gear)):
        for i, k in zip(dofs, ks, strict=True):
            _spring(parts[key], i, None, k)
    parts["stiffness.mean_mesh_stiffness_n_per_m"] = k_bar * np.outer(h, h)
    return parts


def equivalent_mesh_mass(geometry: HypoidGeometry, s: Scenario) -> float:
    """m_e = 1/(lambda_p^2/I_p + lambda_g^2/I_g): torsional mass seen along the line of action."""
    return 1.0 / (geometry.lambda_p**2 / s.mass.pinion_inertia
                  + geometry.lambda_g**2 / s.mass.gear_inertia)


def rigid_body_mode(geometry: HypoidGeometry, M: np.ndarray) -> np.ndarray:
    """The chain turning as one: theta_m = theta_p = 1, theta_g = theta_L = lambda_p/lambda_g."""
    return chain_rotation(geometry.lambda_p, geometry.lambda_g, M)


def chain_rotation(lambda_p, lambda_g, M: np.ndarray) -> np.ndarray:
    """:func:`rigid_body_mode` from the lever arms, mass-normalized; stacks (lambda_p,
    lambda_g (B,) and M (B, 10, 10) give (B, 10)) for the studies' stacked solver."""
    ratio = np.asarray(lambda_p / lambda_g, dtype=float)
    phi = np.zeros(ratio.shape + (10,))
    phi[..., [TM, TP]] = 1.0
    phi[..., [TG, TL]] = ratio[..., None]
    return phi / np.sqrt(np.einsum("...i,...ij,...j->...", phi, M, phi))[..., None]


def solve_on_elastic_subspace(K: np.ndarray, M: np.ndarray, phi0: np.ndarray,
                              F: np.ndarray) -> np.ndarray:
    """X with K X = F and phi0^T M X = 0 (F must be orthogonal to phi0: self-equilibrated)."""
    Mphi = M @ phi0
    A = np.block([[K, Mphi[:, None]], [Mphi[None, :], np.zeros((1, 1))]])
    return np.linalg.solve(A, np.append(F, 0.0))[:-1]


def check_flank(flank: str, load_torque: float) -> str:
    """``flank`` one of FLANKS; the coast flank carries a reversed load only (T_L < 0)."""
    if flank not in FLANKS:
        raise HypoidInputError("flank", flank, "one of " + ", ".join(FLANKS))
    if flank == "coast" and not load_torque < 0.0:
        raise HypoidInputError("load.load_torque_nm", load_torque,
                               "a load torque < 0 on the coast flank (the load drives the gear "
                               "backwards)")
    return flank


UNIT_TOLERANCE = 1e-9  # |n_M| = 1: a given line of action is used as given, not rescaled


def _vector(field: str, value, unit: bool) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)) or (
            unit and not abs(float(np.linalg.norm(v)) - 1.0) <= UNIT_TOLERANCE):
        raise HypoidInputError(field, np.asarray(value).tolist(),
                               "three finite components (x, y, z) in the geometry's frame"
                               + (f", a unit vector (length 1 +- {UNIT_TOLERANCE:g})"
                                  if unit else ", m"))
    return v


def loaded_mesh_vector(geometry: HypoidGeometry, flank: str, mesh_point=None,
                       line_of_action=None) -> np.ndarray:
    """h of ``flank`` at the mesh point and line of action of a loaded contact (module
    docstring); both None: the geometry's h (drive) or h_c (coast) itself. The lever arms
    must have the flank's sign (lambda_p, lambda_g > 0 on drive, < 0 on coast): a line of
    action pointing the other way would turn the gear against the load it carries."""
    coast = flank == "coast"
    if mesh_point is None and line_of_action is None:
        return geometry.coast_mesh_vector if coast else geometry.mesh_vector
    n = (_vector("line_of_action", line_of_action, True) if line_of_action is not None
         else geometry.coast_line_of_action if coast else geometry.line_of_action)
    point = None if mesh_point is None else _vector("mesh_point", mesh_point, False)
    h = geometry.mesh_vector_at(n, point)
    lam_p, lam_g = h[TP], -h[TG]
    sign = -1.0 if coast else 1.0
    if not (sign * lam_p > 0.0 and sign * lam_g > 0.0):
        raise HypoidInputError(
            "mesh_point, line_of_action",
            ", ".join("the flank's own" if v is None else str(np.ravel(v).tolist())
                      for v in (mesh_point, line_of_action)),
            f"a mesh point and line of action (force on the gear) whose lever arms have the "
            f"{flank} flank's sign, lambda_p, lambda_g {'< 0' if coast else '> 0'} (they "
            f"give lambda_p = {1e3 * lam_p:.6g} mm, lambda_g = {1e3 * lam_g:.6g} mm)")
    return h


def linear_model(scenario: Scenario, flank: str = "drive", *, mesh_point=None,
                 line_of_action=None) -> LinearModel:
    """Assemble the model linearized about the mean mesh stiffness (K = Ks + k_bar h h^T) and
    its static state under T_L, on the drive flank or the coast flank, with h at the
    ``mesh_point`` (m) and ``line_of_action`` (unit) of a loaded contact where given (module
    docstring)."""
    check_flank(flank, scenario.load.load_torque)
    geo = hypoid_geometry(scenario)
    h = loaded_mesh_vector(geo, flank, mesh_point, line_of_action)
    loaded = mesh_point is not None or line_of_action is not None
    # the chain's lever arms: the geometry's (both flanks conjugate at P), or h's own
    lam_p, lam_g = (float(h[TP]), float(-h[TG])) if loaded else (geo.lambda_p, geo.lambda_g)
    M = mass_matrix(scenario)
    Ks, Cs = structural_matrices(scenario)
    k_bar = scenario.stiffness.mesh_mean
    m_e = equivalent_mesh_mass(geo, scenario)
    c_mesh = 2 * scenario.damping.mesh_ratio * math.sqrt(k_bar * m_e)
    K = Ks + k_bar * np.outer(h, h)
    C = Cs + c_mesh * np.outer(h, h)
    phi0 = chain_rotation(lam_p, lam_g, M)  # rigid_body_mode(geo, M) without a loaded point
    # Before any solve: a model whose frequencies span beyond what double precision resolves
    # (e.g. a mesh stiffness of 5e-324 N/m) is an input error naming the keys, not a
    # LinAlgError in the static solve.
    w2, phi_e = checked_elastic_modes(scenario, M, K, phi0, DOF_NAMES,
                                      stiffness_parts(scenario, h, k_bar))
    if scenario.damping.model == "modal":  # hypoid_mbs.model.damping: no element dampers
        Cs, c_mesh = np.zeros_like(Cs), 0.0
        C = modal_damping_matrix(M, w2, phi_e, scenario.damping.modal_ratios)
    t_load = scenario.load.load_torque
    # The chain's kinematic ratio (phi_0): F0 must not work on the rigid-body mode. Both
    # flanks are conjugate at P (lambda_c,p / lambda_c,g = lambda_p / lambda_g = z1/z2).
    t_in = t_load * lam_p / lam_g
    F0 = np.zeros(10)
    F0[TM], F0[TL] = t_in, -t_load  # drive torque on the input, load torque against the output
    X_bar = solve_on_elastic_subspace(K, M, phi0, F0)
    return LinearModel(scenario, geo, M, Ks, K, Cs, C, h, k_bar, c_mesh, m_e, phi0, F0, X_bar,
                       t_in, DOF_NAMES, w2, phi_e, flank,
                       None if mesh_point is None else np.array(mesh_point, dtype=float),
                       None if line_of_action is None else np.array(line_of_action,
                                                                     dtype=float))
