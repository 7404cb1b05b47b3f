"""The 14-DOF model as an Exudyn system: members with free tilts on one
ObjectConnectorRigidBodySpringDamper per bearing, for the cross-check of the analytic
matrices, modes and gyroscopic matrix (:mod:`hypoid_mbs.model.six_dof_model`) and for the
time runs (steady, run-up, coast-down).

Bodies: the pinion and the gear, each a rigid body on a NodeRigidBodyRxyz at its reference
point (O, the foot of the perpendicular from the mean point onto the axis), body z along its
spin axis, so that the spin is the *last* Tait-Bryan angle psi_z: the two tilt angles before
it are then about non-spinning axes, and Exudyn's gyroscopic terms are those of the analytic
model's fixed-frame tilts (with the spin first, as in the 10-DOF builder, the tilts would be
measured in the spinning frame). Tait-Bryan xyz angles are singular where the last axis is
+-x, and the pinion turns about global X, so the whole system is built turned by TURN about
global Z (every position, axis and frame rotated by Q; nothing physical depends on it).
About the reference the node's velocities map to the global angular velocity by
omega = [e_x, R_x(alpha) e_y, R_x(alpha) R_y(beta) e_z] psi', which does not depend on the
spin angle psi_z: the map X = T q from the node coordinates to the 14 DOFs is one constant
matrix at any spin. Inertia (Exudyn's is about the reference point, in body axes):
diag(I_d + m s_c^2, same, I_p) with ``centerOfMass`` (0, 0, s_c).

The input and output inertias have only their spin in the model: each is a one-coordinate
NodeGenericODE2 with its inertia (six rigid-body coordinates held at zero by ten coordinate
constraints cost ~30 % of a step: the constraints' reaction forces and algebraic equations).

- each bearing: a RigidBodySpringDamper between a ground marker at the bearing and the body
  at the same point, with the bearing's 6x6 stiffness and damping (the model's K_b, C_b in
  the member frame) in global components, diag(QR, QR) K_b diag(QR, QR)^T: the member frame
  [t r a] is left-handed (t x r = -a), and a marker frame must be a rotation (det +1) for
  the connector's rotation measure (with R itself the tilt stiffness came out wrong);
- the linear couplings, one ObjectGenericODE2 over all coordinates with constant matrices
  T^T A T: the mesh, linearized (constant k_bar, c) along the 14-DOF mesh vector h
  (delta = h^T X = n.(u_p(P) - u_g(P)) with the moment arms of P about each O: the mesh
  force and moment at the mean point), and the two shafts (the model's k and c between
  theta_m and theta_p, theta_g and theta_L); with a drive, also the speed controller's rows
  (:mod:`six_dof_runup`);
- the LTE, if given, phi = z_p Omega_p t at a constant speed or z_p theta_ref(t) of a speed
  profile (the rigid mesh phase the analytic solver uses): the mesh spring then runs through
  a massless one-coordinate LTE node s, k1 (h^T q - s) and k2 s to ground (k1 = k2 =
  2 k_bar: in series k_bar), with the load L(t) = 2 (k_bar e + c e') on s. s is in
  equilibrium at every step, s = (k1 h^T q + L) / (k1 + k2), so the force on the members is
  -(k_bar h^T q - k_bar e - c e') h exactly, the analytic model's; but the LTE, an
  expression of t with its harmonics, is evaluated once per residual instead of once per
  non-zero entry of h (12 loads: that was 3/4 of the time of a step). A massless coordinate
  has no initial acceleration to solve for: the runs start at rest in the accelerations.

Without a drive and load the chain floats free, as the analytic model's K.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from hypoid_mbs.model.six_dof_model import (
    MEMBER_LOCAL,
    TG,
    TL,
    TM,
    TP,
    SixDofModel,
    frame_matrix,
)
from hypoid_mbs.solvers.multibody.builder import _reference_torque
from hypoid_mbs.solvers.multibody.drive import SpeedController, SpeedProfile

esym = exu.symbolic
MEMBERS = ("input", "pinion", "gear", "output")  # node order
SPIN_ONLY = ("input", "output")  # one-coordinate nodes
DOF_OF_SPIN = {"input": TM, "output": TL}
# The mesh spring in a time run: k1 between h^T q and the LTE node, k2 from it to ground, both
# LTE_SPRING x k_bar (in series: k_bar; module docstring)
LTE_SPRING = 2.0
# The system is built turned by TURN about the global Z axis (see the module docstring).
TURN = math.pi / 4


def _turn() -> np.ndarray:
    c, s = math.cos(TURN), math.sin(TURN)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _reference_angles(axis: np.ndarray) -> tuple[float, float]:
    """(alpha, beta) with R_x(alpha) R_y(beta) e_z = axis (Tait-Bryan xyz, gamma = 0)."""
    beta = math.asin(max(-1.0, min(1.0, float(axis[0]))))
    alpha = math.atan2(-float(axis[1]), float(axis[2]))
    return alpha, beta


def _rx(a: float) -> np.ndarray:
    return np.array([[1.0, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])


def _ry(b: float) -> np.ndarray:
    return np.array([[math.cos(b), 0, math.sin(b)], [0, 1.0, 0], [-math.sin(b), 0, math.cos(b)]])



@dataclass
class SixDofMultibody:
    """The Exudyn system and the map X = T q from its ODE2 coordinates to the 14 DOFs.

    ``ode2_index``, ``sensors``, ``coordinate_map`` and ``locked`` are what the time
    integration of :mod:`integration` reads (as of the 10-DOF system); ``profile`` is the set
    speed of a drive (None: free-floating)."""

    system_container: exu.SystemContainer
    mbs: exu.MainSystem
    model: SixDofModel
    T: np.ndarray  # (14, n_ode2), square: every coordinate is a DOF
    nodes: dict[str, int]
    ode2_index: dict[str, int]  # first ODE2 index of each member's node
    mesh_vector: np.ndarray  # h_q = T^T h over all node coordinates
    user_functions: list = field(default_factory=list)  # symbolic ones, kept alive here
    locked: list[int] = field(default_factory=list)  # none: kept for the shared readers
    sensors: dict[str, tuple[int, int]] = field(default_factory=dict)  # member -> (q, q_t)
    profile: SpeedProfile | None = None
    controller: SpeedController | None = None
    law: object = None  # no nonlinear mesh law: the mesh is the linear coupling

    @property
    def free(self) -> list[int]:
        return [i for i in range(self.T.shape[1]) if i not in self.locked]

    def coordinate_map(self) -> np.ndarray:
        return self.T

    def to_dofs(self, A: np.ndarray) -> np.ndarray:
        """An Exudyn matrix (n_ode2 square, q-space) in the 14 DOFs: q = T^-1 X, so
        T^-T A T^-1."""
        tinv = np.linalg.inv(self.T)
        return tinv.T @ A @ tinv

    def coordinates(self, X: np.ndarray) -> np.ndarray:
        """Node coordinates q for DOFs X (velocities alike); the LTE node, if there is one,
        where the mesh spring alone puts it, k1 h^T X / (k1 + k2) (the LTE's own load enters
        from the first step on)."""
        q = np.linalg.solve(self.T, X)
        if "lte" in self.nodes:
            q = np.append(q, 0.5 * (self.model.mesh_vector @ X))  # k1 / (k1 + k2), k1 = k2
        return q

    velocities = coordinates


def _spring6(mbs, name: str, m0: int, m1: int, k: np.ndarray, c: np.ndarray) -> None:
    mbs.AddObject(ei.ObjectConnectorRigidBodySpringDamper(
        name=name, markerNumbers=[m0, m1], stiffness=k.tolist(), damping=c.tolist(),
        useIntrinsicFormulation=False))


def shaft_matrices(model: SixDofModel) -> tuple[np.ndarray, np.ndarray]:
    """(14, 14) stiffness and damping of the two shafts alone (the model's k and c between
    theta_m and theta_p, theta_g and theta_L; read from Ks, Cs)."""
    k, c = np.zeros((14, 14)), np.zeros((14, 14))
    for i, j in ((TM, TP), (TG, TL)):
        pair = np.ix_([i, j], [i, j])
        k[pair] = -model.Ks[i, j] * np.array([[1.0, -1.0], [-1.0, 1.0]])
        c[pair] = -model.Cs[i, j] * np.array([[1.0, -1.0], [-1.0, 1.0]])
    return k, c


def build_six_dof_multibody(model: SixDofModel, excitation=None,
                            pinion_speed: float | SpeedProfile = 0.0,
                            drive: Callable[[SixDofMultibody, np.ndarray, np.ndarray], None]
                            | None = None) -> SixDofMultibody:
    """Assemble the Exudyn system of ``model`` (module docstring); with ``excitation`` (an
    object with ``harmonics`` and complex ``coefficients``, m) the mesh carries its LTE at
    the rigid mesh phase of ``pinion_speed`` (rad/s, or a :class:`SpeedProfile`).
    ``drive(system, K, D)``, if given, adds the drive's rows to the linear couplings' K and
    D (q-space) and its loads, before the system is assembled."""
    geo = model.geometry
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(ei.ObjectGround())
    q_turn = _turn()
    frames = {"pinion": geo.pinion, "gear": geo.gear}
    m = model.scenario.mass
    nodes, bodies, body_frame, rate_map, ode2 = {}, {}, {}, {}, {}
    size = 0
    for member in MEMBERS:
        ode2[member] = size
        if member in SPIN_ONLY:
            nodes[member] = mbs.AddNode(ei.NodeGenericODE2(
                referenceCoordinates=[0.0], initialCoordinates=[0.0],
                initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
            inertia = m.input_inertia if member == "input" else m.output_inertia
            mbs.AddObject(ei.ObjectGenericODE2(name=member, nodeNumbers=[nodes[member]],
                                               massMatrix=[[inertia]]))
            size += 1
            continue
        frame = frames[member]
        alpha, beta = _reference_angles(q_turn @ frame.axis)
        body_frame[member] = _rx(alpha) @ _ry(beta)  # body z = the spin axis
        # omega = [e_x, R_x(alpha) e_y, R_x(alpha) R_y(beta) e_z] psi' about the reference
        rate_map[member] = np.column_stack([[1.0, 0, 0], _rx(alpha)[:, 1],
                                            body_frame[member][:, 2]])
        node = mbs.AddNode(ei.NodeRigidBodyRxyz(
            referenceCoordinates=[*(q_turn @ frame.center), alpha, beta, 0.0]))
        b = model.bodies[member]
        j_d = b.diametral_inertia + b.mass * b.centre_of_mass**2  # about O
        bodies[member] = mbs.AddObject(ei.ObjectRigidBody(
            name=member, mass=b.mass, inertia=[j_d, j_d, b.polar_inertia, 0.0, 0.0, 0.0],
            centerOfMass=[0.0, 0.0, b.centre_of_mass], nodeNumber=node))
        nodes[member] = node
        size += 6
    for member, frame in frames.items():
        r0 = body_frame[member]
        rot = np.kron(np.eye(2), r0.T @ q_turn @ frame_matrix(frame))  # member -> marker frame
        for b in model.bearings[member]:
            local = b.position * frame.axis
            m0 = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=ground, localHT=exu.HT(
                rotation=r0, translation=q_turn @ (frame.center + local))))
            m1 = mbs.AddMarker(ei.MarkerBodyRigid(bodyNumber=bodies[member],
                                                  localPosition=(r0.T @ q_turn @ local).tolist()))
            _spring6(mbs, b.name, m0, m1, rot @ model.bearing_stiffness[b.name] @ rot.T,
                     rot @ model.bearing_damping[b.name] @ rot.T)
    T = np.zeros((14, size))
    for member in SPIN_ONLY:
        T[DOF_OF_SPIN[member], ode2[member]] = 1.0
    for member, frame in frames.items():
        r = q_turn @ frame_matrix(frame)  # t, r, a in the turned frame
        i0 = ode2[member]
        dofs = MEMBER_LOCAL[member]  # (x, y, z, phi_t, phi_r, theta)
        T[np.ix_(dofs[:3], range(i0, i0 + 3))] = r.T
        T[np.ix_(dofs[3:], range(i0 + 3, i0 + 6))] = r.T @ rate_map[member]
    h_q = T.T @ model.mesh_vector
    system = SixDofMultibody(SC, mbs, model, T, nodes, ode2, h_q)
    # Mesh and shafts in one constant element: delta = h^T X = h_q . q (the mesh fixed in
    # space at P, as the linear model's), shafts on the spins.
    k_shaft, c_shaft = shaft_matrices(model)
    h = model.mesh_vector
    k_bar = model.mesh_stiffness
    K = T.T @ (k_shaft + (0.0 if excitation is not None else k_bar) * np.outer(h, h)) @ T
    D = T.T @ (c_shaft + model.mesh_damping * np.outer(h, h)) @ T
    if drive is not None:
        drive(system, K, D)
    items = [nodes[x] for x in MEMBERS]
    if excitation is not None:
        # The mesh spring through the LTE node s (module docstring): k1 = k2 = 2 k_bar.
        nodes["lte"] = mbs.AddNode(ei.NodeGenericODE2(
            referenceCoordinates=[0.0], initialCoordinates=[0.0],
            initialCoordinates_t=[0.0], numberOfODE2Coordinates=1))
        items.append(nodes["lte"])
        ode2["lte"] = size
        g = np.append(h_q, -1.0)
        K = np.pad(K, (0, 1)) + LTE_SPRING * k_bar * np.outer(g, g)
        K[size, size] += LTE_SPRING * k_bar
        D = np.pad(D, (0, 1))
        size += 1
    mbs.AddObject(ei.ObjectGenericODE2(
        name="mesh and shafts", nodeNumbers=items,
        massMatrix=np.zeros((size, size)), stiffnessMatrix=K, dampingMatrix=D))
    if excitation is not None:
        system.user_functions.append(_lte_load(system, excitation, pinion_speed))
    mbs.Assemble()
    for member in MEMBERS:  # the numbering assumed above
        assert mbs.GetNodeODE2Index(nodes[member]) == ode2[member]
    return system


def marker(system: SixDofMultibody, member: str, coordinate: int = 0) -> int:
    """A coordinate marker on a node's coordinate."""
    return system.mbs.AddMarker(ei.MarkerNodeCoordinate(nodeNumber=system.nodes[member],
                                                        coordinate=coordinate))


def _mesh_angle(pinion_speed: float | SpeedProfile):
    """(angle(t), rate(t)) of the pinion's rigid turning as symbolic functions of t: Omega t
    and Omega, or theta_ref(t) and omega_ref(t) of a speed profile (its closed form,
    :func:`builder._reference_torque` with k_c = 1, c_c = 0 and k_c = 0, c_c = 1)."""
    if isinstance(pinion_speed, SpeedProfile):
        angle = _reference_torque(pinion_speed, 0.0, 1.0, 0.0, esym.min, esym.max)
        rate = _reference_torque(pinion_speed, 0.0, 0.0, 1.0, esym.min, esym.max)
        return (lambda t: angle(None, t, 0.0)), (lambda t: rate(None, t, 0.0))
    spin = float(pinion_speed)
    return (lambda t: spin * t), (lambda t: spin)


def _lte_load(system: SixDofMultibody, excitation, pinion_speed):
    """The LTE's load L(t) = (k1 + k2) / k1 (k_bar e + c e') = 2 (k_bar e + c e') on the
    LTE node, phi = z_p theta(t), e = Re sum_h c_h e^{i h phi} (the analytic solver's
    excitation): a symbolic function of t (recorded into an expression tree Exudyn evaluates
    in C++: ~10x the steps per second of a Python user function), which must outlive the
    system (returned)."""
    model, mbs = system.model, system.mbs
    z_p = model.scenario.gear_set.teeth_pinion
    terms = [(float(h) * z_p, complex(c)) for h, c in zip(excitation.harmonics,
                                                         excitation.coefficients, strict=True)]
    k, c_mesh = model.mesh_stiffness, model.mesh_damping
    angle, rate = _mesh_angle(pinion_speed)
    gain = (LTE_SPRING + LTE_SPRING) / LTE_SPRING

    def lte_force(mbs, t, load):
        theta, omega = angle(t), rate(t)
        f = 0.0
        for hz, ch in terms:
            ce, se = esym.cos(hz * theta), esym.sin(hz * theta)
            f = f + k * (ch.real * ce - ch.imag * se) - c_mesh * hz * omega * (
                ch.real * se + ch.imag * ce)
        return gain * f

    symbolic = CreateSymbolicUserFunction(mbs, lte_force, "loadUserFunction",
                                          itemTypeName="LoadCoordinate")
    mbs.AddLoad(ei.LoadCoordinate(markerNumber=marker(system, "lte"),
                                  loadUserFunction=symbolic))
    return symbolic
