"""Run-up and coast-down of the 14-DOF model in Exudyn: the members with free tilts on one
RigidBodySpringDamper per bearing (:mod:`six_dof_system`), gyroscopic moments from the
spinning rigid bodies themselves, the LTE on the linearized mesh.

Drive: the 10-DOF runs' mean-speed controller (:mod:`drive`: an exact modal filter on the
rigid-body coordinate theta_bar = phi_0^T M X / phi_0^T M phi_0, gains from the chain inertia
J = phi_0^T M phi_0 and the lowest elastic mode, f_c = f_1/20) on the input inertia, plus the
feed-forward of the ramp's own inertia torque J alpha(t), as a dynamometer with a known
inertia applies it: the rigid-body coordinate's error then obeys J e'' + c_c e' + k_c e = 0
from e = 0, so theta_bar follows the set angle theta_ref(t) exactly (the elastic modes and
the tilts are M-orthogonal to phi_0). The LTE's phase is therefore taken as
phi = z_p theta_ref(t), the rigid mesh phase of the analytic solver (a function of time
only: Exudyn evaluates it in C++ as a symbolic function), and the load T_L acts on the
output from the static state X_bar the run starts in, turning rigidly at the start speed.

Time integration, step rule, lead-in, chunks, checks and progress are the 10-DOF sweep's
(:mod:`simulate`, :mod:`integration`): the trapezoidal rule, DEFAULT_STEPS_SWEEP steps per
period of the highest LTE harmonic at the chunk's set speed, a lead-in at the start speed to
1 % of the start transient (the slowest complex mode's decay), then the linear ramp. The
rigid bodies make the equations nonlinear (their rotation parametrization, the gyroscopic
terms growing with the speed), so Newton iterates to its tolerance at every step.

Output, per sample: Fn = k_bar (h^T X - e) + c (h^T X' - e') (h the 14-DOF mesh vector), each
bearing's force K_b d + C_b d' in its frame, the misalignment (Delta E, P, G, Sigma); per
complete mesh cycle of the ramp the Kv envelope max Fn / F_n_bar (:func:`simulate.kv_envelope`).
The ramp's inertia load (J_g + J_L) alpha_g / lambda_g rides on every Fn of the ramp
(``inertia_load_fraction``), as in the 10-DOF sweep.
"""

from __future__ import annotations

import math

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np
from exudyn.advancedUtilities import CreateSymbolicUserFunction

from hypoid_mbs.errors import SolverError
from hypoid_mbs.model.six_dof_model import TG, TL, TM, TP, SixDofModel, excited_model
from hypoid_mbs.parameters.layout import Layout
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.multibody import DRIVE_FLANK, ContactLoss
from hypoid_mbs.results.six_dof_runup import SixDofSweep
from hypoid_mbs.solvers.multibody.builder import _reference_torque
from hypoid_mbs.solvers.multibody.drive import (
    RPM,
    SpeedProfile,
    design_mean_weights,
    design_speed_controller,
)
from hypoid_mbs.solvers.multibody.integration import (
    DEFAULT_STEPS_SWEEP,
    Progress,
    check_user_time_step,
    check_work,
    integrate,
    planned_steps,
    time_step,
)
from hypoid_mbs.solvers.multibody.simulate import (
    LEAD_IN_RESIDUAL,
    check_sweep,
    kv_envelope,
    sweep_step_rule,
)
from hypoid_mbs.solvers.multibody.six_dof_steady import decay_rate
from hypoid_mbs.solvers.multibody.six_dof_system import (
    MEMBERS,
    SixDofMultibody,
    build_six_dof_multibody,
    marker,
)

esym = exu.symbolic
SPINS = (TM, TP, TG, TL)
INTEGRATOR = "trapezoidal"


def rigid_inertia(model: SixDofModel) -> float:
    """J = phi_0^T M phi_0 with phi_0 scaled to 1 on theta_p: the chain referred to the
    pinion (J_m + J_p + r^2 (J_g + J_L) with the layout's polar inertias)."""
    phi0 = model.rigid_body_mode / model.rigid_body_mode[TP]
    return float(phi0 @ model.M @ phi0)


def _drive(profile: SpeedProfile, bandwidth_hz: float | None):
    """The drive's part of :func:`build_six_dof_multibody`: controller rows in the linear
    couplings' K and D (q-space: theta_bar = w^T X = (T^T w) . q), the reference torque with
    the ramp's inertia feed-forward on the input, T_L on the output (module docstring)."""
    def add(system: SixDofMultibody, K: np.ndarray, D: np.ndarray) -> None:
        model, mbs = system.model, system.mbs
        lowest = math.sqrt(model.elastic_omega2[0]) / (2 * math.pi)
        inertia = rigid_inertia(model)
        ctrl = design_speed_controller(model, lowest, bandwidth_hz, spin_dofs=SPINS,
                                       inertia=inertia,
                                       feed_forward=float(model.static_load[TM]))
        w_q = system.T.T @ design_mean_weights(model)
        row = system.ode2_index["input"]
        K[row] += ctrl.stiffness * w_q
        D[row] += ctrl.damping * w_q
        theta_bar0 = float(design_mean_weights(model) @ model.static_state)
        base = _reference_torque(profile, ctrl.feed_forward + ctrl.stiffness * theta_bar0,
                                 ctrl.stiffness, ctrl.damping, esym.min, esym.max)
        t0, span, a = profile.t_start, profile.duration, profile.rate

        def drive_torque(mbs, t, load):
            # + J alpha(t): alpha = a while t_start < t < t_start + duration (sign steps)
            return base(mbs, t, load) + 0.5 * inertia * a * (esym.sign(t - t0)
                                                             - esym.sign(t - t0 - span))
        symbolic = CreateSymbolicUserFunction(mbs, drive_torque, "loadUserFunction",
                                              itemTypeName="LoadCoordinate")
        system.user_functions.append(symbolic)
        mbs.AddLoad(ei.LoadCoordinate(name="drive torque", markerNumber=marker(system, "input"),
                                      loadUserFunction=symbolic))
        mbs.AddLoad(ei.LoadCoordinate(name="load torque", markerNumber=marker(system, "output"),
                                      load=float(model.static_load[TL])))
        system.profile, system.controller = profile, ctrl
    return add


def _add_sensors_and_start(system: SixDofMultibody, omega_0: float) -> None:
    """In-memory coordinate and velocity sensors on every node; the start state X_bar turning
    rigidly at omega_0 (rad/s)."""
    mbs, model = system.mbs, system.model
    for member in MEMBERS:
        system.sensors[member] = tuple(
            mbs.AddSensor(ei.SensorNode(nodeNumber=system.nodes[member], outputVariableType=v,
                                        storeInternal=True, writeToFile=False))
            for v in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t))
    mbs.Assemble()
    phi0 = model.rigid_body_mode / model.rigid_body_mode[TP]
    initial = exu.ConfigurationType.Initial
    mbs.systemData.SetODE2Coordinates(system.coordinates(model.static_state).tolist(),
                                      configuration=initial)
    mbs.systemData.SetODE2Coordinates_t(system.coordinates(omega_0 * phi0).tolist(),
                                        configuration=initial)


def _excitation_at(model: SixDofModel, exc, profile: SpeedProfile, t: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """e(t), e'(t) at the rigid mesh phase phi = z_p theta_ref(t) (what the system applies)."""
    z_p = model.scenario.gear_set.teeth_pinion
    theta = _reference_torque(profile, 0.0, 1.0, 0.0, np.minimum, np.maximum)(None, t, 0.0)
    omega = profile.omega_array(t)
    h = np.asarray(exc.harmonics, float)
    rot = np.exp(1j * z_p * np.multiply.outer(theta, h))
    c = np.asarray(exc.coefficients, complex)
    return np.real(rot @ c), np.real((rot * (1j * z_p * np.multiply.outer(omega, h))) @ c)


def _sweep(kind: str, scenario: Scenario, rpm_from: float, rpm_to: float, duration_s: float,
           lead_in_s: float | None, steps_per_period: int, time_step_s: float | None,
           controller_bandwidth_hz: float | None, layout: Layout | None, excitation,
           progress: Progress | None, raise_on_failure: bool,
           max_steps: int | None) -> SixDofSweep:
    a, b, duration, lead_in = check_sweep(kind, rpm_from, rpm_to, duration_s, lead_in_s)
    model, exc = excited_model(scenario, layout, excitation=excitation)
    if lead_in is None:
        lead_in = math.log(1.0 / LEAD_IN_RESIDUAL) / decay_rate(model)
    profile = SpeedProfile.ramp(a, b, duration, t_start=lead_in)
    z_p = scenario.gear_set.teeth_pinion
    harmonic = int(np.max(exc.harmonics))
    f_top = z_p * max(a, b) / 60.0
    # trapezoidal (A-stable): no stability cap, the fastest mode does not enter (0)
    dt = (check_user_time_step(time_step_s, f_top, harmonic, INTEGRATOR, 0.0)
          if time_step_s is not None else time_step(f_top, harmonic, steps_per_period))
    step_for = None if time_step_s is not None else sweep_step_rule(
        profile, z_p, harmonic, steps_per_period, INTEGRATOR, 0.0)
    end = lead_in + duration
    check_work(planned_steps(end, dt, step_for), max_steps, "duration_s", duration_s)
    system = build_six_dof_multibody(model, exc, profile,
                                     drive=_drive(profile, controller_bandwidth_hz))
    _add_sensors_and_start(system, profile.omega_0)
    # the start is an equilibrium turning steadily: its accelerations are 0 (the LTE node is
    # massless, so Exudyn could not solve for them)
    raw = integrate(system, end, dt, progress, INTEGRATOR, step_for,
                    initial_accelerations=False)
    return _result(kind, system, exc, raw, profile, a, b, duration, raise_on_failure)


def _result(kind: str, system: SixDofMultibody, exc, raw, profile: SpeedProfile, a: float,
            b: float, duration: float, raise_on_failure: bool) -> SixDofSweep:
    model = system.model
    X, V, t = raw.dofs, raw.velocities, raw.t
    h = model.mesh_vector
    e, e_t = _excitation_at(model, exc, profile, t)
    fn = model.mesh_stiffness * (X @ h - e) + model.mesh_damping * (V @ h - e_t)
    f_bar = model.static_mesh_force
    speed = V[:, TP] / RPM
    ramp = t >= profile.t_start
    z_p = model.scenario.gear_set.teeth_pinion
    phi = z_p * (X[ramp] @ design_mean_weights(model))
    speeds, kv, kv_min = kv_envelope(phi, fn[ramp], speed[ramp], f_bar)
    forces = {name: X @ d.T @ model.bearing_stiffness[name].T
              + V @ d.T @ model.bearing_damping[name].T
              for name, d in model.bearing_outputs.items()}
    low = ramp & (fn < 0)
    loss = ContactLoss(modelled=False, fraction=float(low.sum() / max(ramp.sum(), 1)),
                       first_time=float(t[low][0]) if low.any() else None,
                       min_mesh_force=float(fn[ramp].min()) if ramp.any() else float("nan"),
                       speeds_rpm=speed[low])
    geo = model.geometry
    alpha_g = profile.rate * geo.lambda_p / geo.lambda_g
    gear_side = model.M[TG, TG] + model.M[TL, TL]  # J_g + J_L
    result = SixDofSweep(
        kind=kind, scenario_name=model.scenario.name, t=t, speed_rpm=speed,
        reference_speed_rpm=profile.omega_array(t) / RPM, mesh_force=fn,
        mesh_deflection=X @ h, contact_state=np.full(t.size, DRIVE_FLANK), dofs=X,
        velocities=V, bearing_forces=forces, static_mesh_force=f_bar,
        time_step=raw.time_step, complete=raw.complete, message=raw.message,
        contact_loss=loss, wall_time_s=raw.wall_time_s, steps=raw.steps, rpm_from=a,
        rpm_to=b, duration_s=duration, kv_speeds_rpm=speeds, kv=kv, kv_min=kv_min,
        inertia_load_fraction=gear_side * alpha_g / geo.lambda_g / f_bar,
        misalignment=X @ model.misalignment_outputs.T,
        static_bearing_forces=model.static_bearing_forces(),
        static_misalignment=model.static_misalignment())
    if raw.complete or not raise_on_failure:
        return result
    err = SolverError(result.message)
    err.partial = result
    raise err


def simulate_six_dof_runup(scenario: Scenario, from_rpm: float = 500.0,
                           to_rpm: float = 12000.0, duration_s: float = 1.0, *,
                           lead_in_s: float | None = None,
                           steps_per_period: int = DEFAULT_STEPS_SWEEP,
                           time_step_s: float | None = None,
                           controller_bandwidth_hz: float | None = None,
                           layout: Layout | None = None, excitation=None,
                           progress: Progress | None = None, raise_on_failure: bool = True,
                           max_steps: int | None = None) -> SixDofSweep:
    """Linear speed ramp from_rpm -> to_rpm (pinion) over ``duration_s`` after a lead-in at
    from_rpm, on the 14-DOF model of ``scenario`` (its ``[layout]``, or ``layout``): Kv
    envelope per mesh cycle, bearing forces per bearing, misalignment (module docstring).
    A failed run raises :class:`SolverError` (``.partial``: what was computed) or, with
    ``raise_on_failure=False``, returns it with ``complete = False``."""
    return _sweep("runup", scenario, from_rpm, to_rpm, duration_s, lead_in_s, steps_per_period,
                  time_step_s, controller_bandwidth_hz, layout, excitation, progress,
                  raise_on_failure, max_steps)


def simulate_six_dof_coastdown(scenario: Scenario, from_rpm: float = 12000.0,
                               to_rpm: float = 500.0, duration_s: float = 1.0, *,
                               lead_in_s: float | None = None,
                               steps_per_period: int = DEFAULT_STEPS_SWEEP,
                               time_step_s: float | None = None,
                               controller_bandwidth_hz: float | None = None,
                               layout: Layout | None = None, excitation=None,
                               progress: Progress | None = None,
                               raise_on_failure: bool = True,
                               max_steps: int | None = None) -> SixDofSweep:
    """Controlled deceleration from_rpm -> to_rpm (T_L stays on); otherwise as
    :func:`simulate_six_dof_runup`."""
    return _sweep("coastdown", scenario, from_rpm, to_rpm, duration_s, lead_in_s,
                  steps_per_period, time_step_s, controller_bandwidth_hz, layout, excitation,
                  progress, raise_on_failure, max_steps)
