"""Scenario -> Exudyn multibody system of the drive.

(One idea, kept whole although over 400 lines: the assembly of one Exudyn system, whose node
numbering, coordinate maps and connectors depend on each other; the mesh's user functions,
which run at every step, live apart in :mod:`mesh_element`.)

Bodies and coordinates
----------------------
Four rigid bodies, each on a NodeRigidBodyRxyz (coordinates u_x, u_y, u_z, psi_x, psi_y,
psi_z; rotation R = R_x(psi_x) R_y(psi_y) R_z(psi_z)), placed in the global frame of
:mod:`hypoid_mbs.geometry.hypoid` (gear axis +Z through the origin, pinion axis +X at
Y = offset):

- input and pinion turn about global X (their psi_y, psi_z locked): with psi_y = psi_z = 0,
  R = R_x(psi_x) exactly, so psi_x *is* theta_m / theta_p for any spin angle (no wrapping);
- gear and output turn about global Z (psi_x, psi_y locked): R = R_z(psi_z), psi_z = theta_g,
  theta_L.

The tilts are locked, and so are the translations of the input and output inertias
(the 10-DOF model has only their rotations). Nothing in the model forces these coordinates:
bearings, shafts, mesh, controller and loads act on the spins and the pinion's and gear's
translations only, and a rigid body spinning about a principal axis (J diagonal) with zero
tilt and tilt rate has no gyroscopic torque on its tilts; started at 0 they stay at 0. They
are held there by stiff springs to ground, k_i = m_i (2 pi f_lock)^2 with f_lock = 100 x the
top elastic mode (298 kHz for the seed; an unexcited mode, no numerical trouble for the
implicit integrator), in one sparse GenericODE2, not by 16 CoordinateConstraints: those add
16 algebraic equations, which cost ~25 % of a run-up's time. The runs check that the locked
coordinates stay at 0 (:mod:`integration`); linearizations and eigenvalues are taken on the
free coordinates (``MultibodySystem.locked`` lists the others), so they do not see the
springs.
The pinion's and gear's free translations u are global vectors; their member-frame DOFs are
x = t.u, y = r.u, z = a.u, t, r, a the fixed tangential, radial, axial mean-point directions.

Elements
--------
- bearings: one ObjectConnectorRigidBodySpringDamper per member between a ground marker whose
  frame is the member frame [t r a] and the body; stiffness diag(k_x, k_y, k_z, 0, 0, 0) in
  that frame, so the global stiffness is R diag(k) R^T (a test checks it against Ks);
- shafts: CoordinateSpringDampers between the rotation coordinates (k, c of linear_model);
- mesh: one ObjectGenericODE2 over the pinion and gear nodes (12 coordinates) whose force
  user function forms delta = lambda_p theta_p + n.u_p - lambda_g theta_g - n.u_g and applies
  -Fn h (:mod:`mesh_force`), with an analytic Jacobian k h h^T, c h h^T (the user functions
  are in :mod:`mesh_element`);
- drive: the mean-speed controller of :mod:`drive` as a constant-matrix ObjectGenericODE2 plus
  a LoadCoordinate for its reference terms (a symbolic user function of t, evaluated in C++),
  and the load torque -T_L on theta_L.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.geometry.hypoid import MemberFrame
from hypoid_mbs.mesh.excitation import MeshExcitation, mesh_excitation
from hypoid_mbs.model.linear_model import (
    GEAR_TRANSLATIONS,
    PINION_TRANSLATIONS,
    TG,
    TL,
    TM,
    TP,
    LinearModel,
)
from hypoid_mbs.model.modal import modal_analysis
from hypoid_mbs.solvers.multibody.drive import (
    DEFAULT_CONTROLLER_DAMPING,
    SpeedController,
    SpeedProfile,
    TorqueProfile,
    design_mean_weights,
    design_speed_controller,
)
from hypoid_mbs.solvers.multibody.load_following_mesh import LoadFollowing, LoadFollowingMesh
from hypoid_mbs.solvers.multibody.mesh_element import mesh_user_functions
from hypoid_mbs.solvers.multibody.mesh_force import MeshForceLaw

esym = exu.symbolic
MEMBERS = ("input", "pinion", "gear", "output")
MESH_PHASES = ("pinion", "rigid")
SPIN_COORDINATE = {"input": 3, "pinion": 3, "gear": 5, "output": 5}  # psi_x or psi_z
DOF_OF_SPIN = {"input": TM, "pinion": TP, "gear": TG, "output": TL}
# Axial distance of the input/output inertias from their gear member: drawing only (their
# translations are locked, so the position has no effect on the dynamics).
SHAFT_LENGTH = 0.15
# Transverse inertia of a body about its locked tilt axes: any positive value; the tilts are
# locked (and unforced), so it only sets the lock springs (k = J omega_lock^2).
LOCKED_INERTIA_FACTOR = 1.0
LOCKED_MASS = 1.0  # kg, input/output bodies (translations locked)
# Locks: f_lock = LOCK_FREQUENCY_FACTOR x the top elastic mode (see the module docstring).
LOCK_FREQUENCY_FACTOR = 100.0


@dataclass(frozen=True)
class MultibodyOptions:
    """What to include in the Exudyn model."""

    contact_loss: bool = False
    backlash: float | None = None  # m along the line of action; coast-flank contact
    drive: bool = True  # speed controller + T_L; False: free-floating chain, no loads
    controller_bandwidth_hz: float | None = None
    controller_damping_ratio: float = DEFAULT_CONTROLLER_DAMPING
    # Mesh phase of e(phi): "pinion": phi = z_p theta_p (includes the modulation of
    # the phase by the pinion's vibration); "rigid": phi = z_p theta_bar, theta_bar the
    # chain's rigid-body angle (drive.py), the phase the linearized analytic model uses
    # (phi = omega_m t); the two differ by the static wind-up z_p X_bar_p (a constant phase)
    # and by terms of second order in the vibration.
    mesh_phase: str = "pinion"
    # Load torque over time (drive.TorqueProfile); None: the scenario's constant T_L. It
    # starts at the scenario's T_L (the static state the run starts from).
    load_torque: TorqueProfile | None = None
    # LTE harmonics, k_bar and c read from LTCA tables at the mesh's cycle-mean torque each
    # step (load_following_mesh); None: the one mesh of ``excitation`` throughout.
    load_following: LoadFollowing | None = None

    def __post_init__(self) -> None:
        if self.mesh_phase not in MESH_PHASES:
            raise HypoidInputError("mesh_phase", self.mesh_phase, " or ".join(MESH_PHASES))


@dataclass
class MultibodySystem:
    """The assembled Exudyn system and the maps between its coordinates and the model's X."""

    system_container: exu.SystemContainer
    mbs: exu.MainSystem
    model: LinearModel
    law: MeshForceLaw
    profile: SpeedProfile
    controller: SpeedController | None
    nodes: dict[str, int]
    ode2_index: dict[str, int]  # first global ODE2 index of each member's node
    locked: list[int]  # global ODE2 indices of the locked coordinates
    sensors: dict[str, tuple[int, int]] = field(default_factory=dict)  # member -> (q, q_t)
    phase_row: np.ndarray | None = None  # (10,): mesh phase phi = z_p (phase_row . X)
    mesh_local: np.ndarray | None = None  # h over the mesh object's node coordinates
    user_functions: list = field(default_factory=list)  # symbolic ones, kept alive here

    @property
    def frames(self) -> dict[str, MemberFrame]:
        g = self.model.geometry
        return {"pinion": g.pinion, "gear": g.gear}

    def coordinate_map(self) -> np.ndarray:
        """T (10 x n_ode2) with X = T q: the 10 DOFs from Exudyn's ODE2 coordinates."""
        n = self.mbs.systemData.ODE2Size()
        T = np.zeros((10, n))
        for member in MEMBERS:
            T[DOF_OF_SPIN[member], self.ode2_index[member] + SPIN_COORDINATE[member]] = 1.0
        for member, dofs in (("pinion", PINION_TRANSLATIONS), ("gear", GEAR_TRANSLATIONS)):
            f = self.frames[member]
            i0 = self.ode2_index[member]
            for dof, v in zip(dofs, (f.tangential, f.radial, f.axis), strict=True):
                T[dof, i0:i0 + 3] = v
        return T

    def initial_coordinates(self, X: np.ndarray, V: np.ndarray) -> dict[str, tuple]:
        """Node initial coordinates and velocities (6 each) for 10-DOF states X, V."""
        out = {}
        for member in MEMBERS:
            q, v = np.zeros(6), np.zeros(6)
            c = SPIN_COORDINATE[member]
            q[c], v[c] = X[DOF_OF_SPIN[member]], V[DOF_OF_SPIN[member]]
            if member in self.frames:
                f = self.frames[member]
                dofs = PINION_TRANSLATIONS if member == "pinion" else GEAR_TRANSLATIONS
                basis = np.column_stack([f.tangential, f.radial, f.axis])
                q[:3], v[:3] = basis @ X[list(dofs)], basis @ V[list(dofs)]
            out[member] = (q, v)
        return out


def _sparse(matrix: np.ndarray) -> exu.MatrixContainer:
    """A constant matrix of a GenericODE2 as sparse triplets: the controller's 24 x 24
    matrices have 4 non-zero entries each, and Exudyn multiplies a dense one in full at every
    residual evaluation (~12 % of the run-up's time)."""
    rows, cols = np.nonzero(matrix)
    container = exu.MatrixContainer()
    container.SetWithSparseMatrix([[int(i), int(j), float(matrix[i, j])]
                                   for i, j in zip(rows, cols, strict=True)],
                                  matrix.shape[0], matrix.shape[1])
    return container


def _member_placement(model: LinearModel) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Reference position and spin axis of each body."""
    g = model.geometry
    p_axis, g_axis = g.pinion.axis, g.gear.axis
    # Put the input beyond the pinion's back (away from the gear axis), the output below the
    # gear, so a viewer sees four separate bodies.
    away = 1.0 if g.pinion.center @ p_axis >= 0 else -1.0
    return {
        "input": (g.pinion.center + away * SHAFT_LENGTH * p_axis, p_axis),
        "pinion": (g.pinion.center.copy(), p_axis),
        "gear": (g.gear.center.copy(), g_axis),
        "output": (g.gear.center - SHAFT_LENGTH * g_axis, g_axis),
    }


def _inertia_and_mass(model: LinearModel, member: str) -> tuple[float, float]:
    m = model.scenario.mass
    return {"input": (m.input_inertia, LOCKED_MASS), "pinion": (m.pinion_inertia, m.pinion_mass),
            "gear": (m.gear_inertia, m.gear_mass),
            "output": (m.output_inertia, LOCKED_MASS)}[member]


def locked_coordinates(member: str) -> list[int]:
    """Node coordinates (0..5) of a member that the 10-DOF model has not: the two tilts, and
    for the input and output inertias also the translations."""
    free = {SPIN_COORDINATE[member]} | ({0, 1, 2} if member in ("pinion", "gear") else set())
    return sorted(set(range(6)) - free)


def _lock_coordinates(mbs: exu.MainSystem, nodes: dict[str, int], model: LinearModel,
                      top_frequency_hz: float) -> None:
    """Hold every locked coordinate at 0 by a stiff spring to ground, k_i = m_i omega_lock^2
    (m_i the coordinate's mass or inertia, omega_lock = 2 pi LOCK_FREQUENCY_FACTOR f_max, f_max
    the top elastic mode), all in one GenericODE2 with a sparse diagonal stiffness (see the
    module docstring)."""
    f_lock = LOCK_FREQUENCY_FACTOR * top_frequency_hz
    omega2 = (2 * math.pi * f_lock) ** 2
    n = 6 * len(MEMBERS)
    K = np.zeros((n, n))
    for j, member in enumerate(MEMBERS):
        inertia, mass = _inertia_and_mass(model, member)
        for i in locked_coordinates(member):
            K[6 * j + i, 6 * j + i] = (mass if i < 3 else LOCKED_INERTIA_FACTOR * inertia) * omega2
    mbs.AddObject(ei.ObjectGenericODE2(
        name="locks", nodeNumbers=[nodes[member] for member in MEMBERS],
        massMatrix=_sparse(np.zeros((n, n))), stiffnessMatrix=_sparse(K)))


def build_multibody(model: LinearModel, profile: SpeedProfile,
                    options: MultibodyOptions = MultibodyOptions(),
                    excitation: MeshExcitation | None = None,
                    initial_state: tuple[np.ndarray, np.ndarray] | None = None,
                    force_law=None) -> MultibodySystem:
    """Assemble the Exudyn system for the model, starting at ``initial_state`` (X, V of
    the 10-DOF model; default: the static state X_bar turning rigidly at the profile's initial
    speed).

    ``force_law`` replaces the mesh law built from ``excitation`` and ``options``
    (contact loss, backlash): any object with ``scalar_force()``, ``force(...)`` and
    ``separates`` as :class:`MeshForceLaw` has, e.g. the tooth-pair sum of
    :mod:`tooth_pair_connector`. It is evaluated with the mesh phase of ``options``.
    """
    s = model.scenario
    geo = model.geometry
    excitation = mesh_excitation(s) if excitation is None else excitation
    h_c = geo.coast_mesh_vector
    law = force_law if force_law is not None else MeshForceLaw(
        excitation, model.mesh_damping, model.static_mesh_force,
        contact_loss=options.contact_loss, backlash=options.backlash,
        coast_error_ratio=float(-h_c[TG] / model.mesh_vector[TG]))
    controller = None
    modal = modal_analysis(model)
    if options.drive:
        lowest = modal.elastic[0].frequency_hz
        controller = design_speed_controller(model, lowest, options.controller_bandwidth_hz,
                                             options.controller_damping_ratio)
    if initial_state is None:
        phi0 = model.rigid_body_mode / model.rigid_body_mode[TP]
        initial_state = (model.static_state.copy(), profile.omega_0 * phi0)

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(ei.ObjectGround())
    system = MultibodySystem(SC, mbs, model, law, profile, controller, {}, {}, [])

    placement = _member_placement(model)
    start = system.initial_coordinates(*initial_state)
    bodies, coord_markers = {}, {}
    for member in MEMBERS:
        pos, _ = placement[member]
        inertia, mass = _inertia_and_mass(model, member)
        q0, v0 = start[member]
        node = mbs.AddNode(ei.NodeRigidBodyRxyz(
            name=member, referenceCoordinates=[*pos, 0.0, 0.0, 0.0],
            initialCoordinates=q0.tolist(), initialVelocities=v0.tolist()))
        j_locked = LOCKED_INERTIA_FACTOR * inertia
        axis = SPIN_COORDINATE[member] - 3
        diag = [j_locked] * 3
        diag[axis] = inertia
        bodies[member] = mbs.AddObject(ei.ObjectRigidBody(
            name=member, mass=mass, inertia=[*diag, 0.0, 0.0, 0.0],
            nodeNumber=node))
        system.nodes[member] = node
        coord_markers[member] = [mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=node,
                                                                       coordinate=i))
                                 for i in range(6)]
    _lock_coordinates(mbs, system.nodes, model, float(modal.frequencies_hz[-1]))

    # Bearings: spring-dampers to ground in the member frame (t, r, a).
    st = s.stiffness
    for member, ks in (("pinion", st.support_pinion), ("gear", st.support_gear)):
        f = system.frames[member]
        basis = np.column_stack([f.tangential, f.radial, f.axis])
        m0 = mbs.AddMarker(ei.MarkerBodyRigid(
            bodyNumber=ground, localHT=exu.HT(rotation=basis, translation=placement[member][0])))
        m1 = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=bodies[member],
                                              localPosition=[0.0, 0.0, 0.0]))
        k6 = np.zeros((6, 6))
        c6 = np.zeros((6, 6))
        dofs = PINION_TRANSLATIONS if member == "pinion" else GEAR_TRANSLATIONS
        for i, k in enumerate(ks):
            k6[i, i] = k
            c6[i, i] = model.Cs[dofs[i], dofs[i]]  # linear_model's support damper
        mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
            name=f"{member} bearing", markerNumbers=[m0, m1], stiffness=k6, damping=c6,
            useIntrinsicFormulation=False))

    # Shafts: torsional spring-dampers with linear_model's k and c (read from Ks, Cs).
    for a, b, i, j in (("input", "pinion", TM, TP), ("gear", "output", TG, TL)):
        mbs.AddObject(ei.CoordinateSpringDamper(
            name=f"{a}-{b} shaft",
            markerNumbers=[coord_markers[a][SPIN_COORDINATE[a]],
                           coord_markers[b][SPIN_COORDINATE[b]]],
            stiffness=float(-model.Ks[i, j]), damping=float(-model.Cs[i, j])))

    # Mesh: one user-defined connector over the pinion and gear coordinates (and, for the
    # rigid-body mesh phase, the input and output rotations).
    mesh_members = (("pinion", "gear") if options.mesh_phase == "pinion" else MEMBERS)
    h = model.mesh_vector
    # the line of action h was built from (an LTCA table's, linear_model), else the flank's
    n_vec = geo.line_of_action if model.line_of_action is None else model.line_of_action
    weights = np.zeros(6 * len(mesh_members))
    ip, ig = 6 * mesh_members.index("pinion"), 6 * mesh_members.index("gear")

    def local(h_row: np.ndarray, n: np.ndarray) -> np.ndarray:
        """A mesh vector over the mesh object's node coordinates: n on the pinion's global
        translations, -n on the gear's, the lever arms on their spins."""
        out = np.zeros_like(weights)
        out[ip:ip + 3], out[ip + 3] = n, h_row[TP]
        out[ig:ig + 3], out[ig + 5] = -n, h_row[TG]
        return out
    h_local = local(h, n_vec)
    hc_local = local(h_c, geo.coast_line_of_action)  # the coast flank's, likewise
    row = np.eye(10)[TP] if options.mesh_phase == "pinion" else design_mean_weights(model)
    system.phase_row = row
    system.mesh_local = h_local
    for j, member in enumerate(mesh_members):
        weights[6 * j + SPIN_COORDINATE[member]] = row[DOF_OF_SPIN[member]]
    force, jacobian = mesh_user_functions(law, h_local, weights, s.gear_set.teeth_pinion,
                                          hc_local)
    mbs.AddObject(ei.ObjectGenericODE2(
        name="mesh", nodeNumbers=[system.nodes[mb] for mb in mesh_members],
        massMatrix=_sparse(np.zeros((len(h_local), len(h_local)))), forceUserFunction=force,
        jacobianUserFunction=jacobian))

    _add_distributed_damping(system, model)
    if controller is not None:
        _add_drive(system, coord_markers, controller, profile, model, options.load_torque)

    mbs.Assemble()
    for member in MEMBERS:
        system.ode2_index[member] = mbs.GetNodeODE2Index(system.nodes[member])
    system.locked = [system.ode2_index[mb] + i for mb in MEMBERS for i in locked_coordinates(mb)]
    if options.load_following is not None:
        if force_law is not None or getattr(force, "retune", None) is None:
            raise HypoidInputError("mesh", "tables", "the Fourier/table mesh law (a replaced "
                                   "force law cannot follow LTCA tables)")
        def retarget(h_new, n_new, hc_new, nc_new, q):
            system.mesh_local = h_local_new = local(h_new, n_new)
            return force.retarget(h_local_new, local(hc_new, nc_new), q)
        follower = LoadFollowingMesh(
            law, options.load_following, force.retune, force,
            [system.ode2_index[mb] + i for mb in mesh_members for i in range(6)], ig + 5,
            retarget, geo, (h, n_vec, h_c, geo.coast_line_of_action))
        system.law = follower
        mbs.SetPreStepUserFunction(follower.pre_step)
    return system


def _add_distributed_damping(system: MultibodySystem, model: LinearModel) -> None:
    """The part of the model's C that no element damper carries, C - Cs - c h h^T (zero for
    element damping; the whole matrix for modal damping, :mod:`hypoid_mbs.model.damping`), as
    a constant damping matrix T^T C T over the four nodes' coordinates (X = T q)."""
    h = model.mesh_vector
    extra = model.C - model.Cs - model.mesh_damping * np.outer(h, h)
    if not np.any(np.abs(extra) > 1e-12 * np.max(np.abs(model.C))):
        return
    T = np.zeros((10, 6 * len(MEMBERS)))
    for j, member in enumerate(MEMBERS):
        T[DOF_OF_SPIN[member], 6 * j + SPIN_COORDINATE[member]] = 1.0
    for member, dofs in (("pinion", PINION_TRANSLATIONS), ("gear", GEAR_TRANSLATIONS)):
        f, j = system.frames[member], MEMBERS.index(member)
        for dof, v in zip(dofs, (f.tangential, f.radial, f.axis), strict=True):
            T[dof, 6 * j:6 * j + 3] = v
    n = T.shape[1]
    system.mbs.AddObject(ei.ObjectGenericODE2(
        name="modal damping", nodeNumbers=[system.nodes[mb] for mb in MEMBERS],
        massMatrix=_sparse(np.zeros((n, n))), dampingMatrix=_sparse(T.T @ extra @ T)))


def _add_drive(system: MultibodySystem, coord_markers: dict, controller: SpeedController,
               profile: SpeedProfile, model: LinearModel,
               load_torque: TorqueProfile | None = None) -> None:
    """Mean-speed controller (constant-matrix connector + reference load) and T_L (constant,
    or ``load_torque`` over time)."""
    mbs = system.mbs
    w = controller.weights
    # Rows/columns: 6 coordinates of each of the four nodes in MEMBERS order.
    K = np.zeros((24, 24))
    D = np.zeros((24, 24))
    row = 6 * MEMBERS.index("input") + SPIN_COORDINATE["input"]
    for member, wi in zip(MEMBERS, w, strict=True):
        col = 6 * MEMBERS.index(member) + SPIN_COORDINATE[member]
        K[row, col] = controller.stiffness * wi
        D[row, col] = controller.damping * wi
    mbs.AddObject(ei.ObjectGenericODE2(
        name="speed controller", nodeNumbers=[system.nodes[mb] for mb in MEMBERS],
        massMatrix=_sparse(np.zeros((24, 24))), stiffnessMatrix=_sparse(K),
        dampingMatrix=_sparse(D)))
    k_c, c_c, t_ff = controller.stiffness, controller.damping, controller.feed_forward
    # theta_bar(0) of the start state, so that a start off the static state does not kick.
    theta_bar0 = float(controller.weight_row() @ _start_state(system, model))

    reference_torque = _reference_torque(profile, t_ff + k_c * theta_bar0, k_c, c_c, esym.min,
                                         esym.max)
    if load_torque is not None:
        # The feed-forward follows the load (T_ff(t) = T_L(t) lambda_p / lambda_g, as a
        # dynamometer's torque control would): the speed loop then only corrects the
        # dynamics, where a fixed T_ff left a constant speed offset dT_L/dt / k_c during a
        # ramp (71 rpm for 4000 N m/s on the seed), off the speed the map is read at.
        ratio, base, t_0 = t_ff / model.scenario.load.load_torque, reference_torque, \
            load_torque.initial

        def reference_torque(mbs, t, load):
            return base(mbs, t, load) + ratio * (load_torque.torque(t, esym.min, esym.max)
                                                 - t_0)
    # Recorded once into an expression tree that Exudyn evaluates in C++ (a scalar function
    # of t: Exudyn 1.13's symbolic functions crash on vectors of 8+ coordinates only); it must
    # outlive the system, hence kept there.
    symbolic = CreateSymbolicUserFunction(mbs, reference_torque, "loadUserFunction",
                                          itemTypeName="LoadCoordinate")
    system.user_functions.append(symbolic)
    mbs.AddLoad(ei.LoadCoordinate(
        name="drive torque", markerNumber=coord_markers["input"][SPIN_COORDINATE["input"]],
        loadUserFunction=symbolic))
    marker = coord_markers["output"][SPIN_COORDINATE["output"]]
    if load_torque is None:
        mbs.AddLoad(ei.LoadCoordinate(name="load torque", markerNumber=marker,
                                      load=-model.scenario.load.load_torque))
        return

    def load_of_time(mbs, t, load):
        return -load_torque.torque(t, esym.min, esym.max)
    # recorded like the drive torque: a scalar of t evaluated in C++ inside the residual
    symbolic_load = CreateSymbolicUserFunction(mbs, load_of_time, "loadUserFunction",
                                               itemTypeName="LoadCoordinate")
    system.user_functions.append(symbolic_load)
    mbs.AddLoad(ei.LoadCoordinate(name="load torque", markerNumber=marker,
                                  loadUserFunction=symbolic_load))


def _reference_torque(profile: SpeedProfile, constant: float, k_c: float, c_c: float,
                      lower=min, upper=max):
    """Load user function T(t) = constant + k_c theta_ref(t) + c_c omega_ref(t) of the speed
    profile, in the closed form of :meth:`SpeedProfile.angle` and :meth:`SpeedProfile.omega`
    with tau = clip(t - t_start, 0, duration):  omega_ref = omega_0 + a tau,
    theta_ref = omega_0 t + a (tau^2 / 2 + duration max(t - t_start - duration, 0)).
    ``lower``/``upper`` are min/max: Python's, or exudyn.symbolic's to record it."""
    w0, a, t0, span = profile.omega_0, profile.rate, profile.t_start, profile.duration

    def reference_torque(mbs, t, load):
        tau = lower(upper(t - t0, 0.0), span)
        late = upper(t - t0 - span, 0.0)
        return constant + k_c * (w0 * t + a * (0.5 * tau * tau + span * late)) + c_c * (
            w0 + a * tau)
    return reference_torque


def _start_state(system: MultibodySystem, model: LinearModel) -> np.ndarray:
    """X at t = 0 from the nodes' initial coordinates."""
    X = np.zeros(10)
    for member in MEMBERS:
        q0 = np.asarray(system.mbs.GetNodeParameter(system.nodes[member], "initialCoordinates"))
        X[DOF_OF_SPIN[member]] = q0[SPIN_COORDINATE[member]]
    return X
