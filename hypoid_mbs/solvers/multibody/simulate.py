"""Time-domain runs of the Exudyn drive model: steady speed, run-up and coast-down.

Every run starts from the static state X_bar turning rigidly at the initial set speed, so the
only start transient is the sudden onset of the LTE excitation. It decays with the slowest
elastic mode's rate sigma_min = min(-Re lambda_k) of the complex modes; the default settle
time ln(1/SETTLE_RESIDUAL) / sigma_min leaves 0.1 % of it (0.25 s for the seed).

Steady runs evaluate the last ``cycles`` mesh cycles; speed sweeps hold the start speed for a
lead-in (to 1 % residual) and then ramp the controller's set point linearly, and their Kv
envelope has one point per mesh cycle of the ramp.

Sweep-rate lag: a resonance needs about its time constant tau = 1/(zeta omega_n) to build up,
during which a sweep moves the excitation frequency by tau df/dt. The envelope's peak is
therefore shifted in the sweep direction (up in a run-up, down in a coast-down) by about
lag_fraction = tau (df/dt) / f_n of the resonance speed (:func:`sweep_lag_fraction`); a run-up
that is slow against tau (lag << the 5 % run-up peak-speed tolerance) follows the steady Kv curve.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from hypoid_mbs.errors import HypoidInputError, SolverError
from hypoid_mbs.mesh.load_dependence import TorqueTables, scenario_at_torque
from hypoid_mbs.model.linear_model import GEAR_TRANSLATIONS, PINION_TRANSLATIONS, TG, TP
from hypoid_mbs.model.mesh_dynamics import MeshDynamics, check_speed, mesh_dynamics
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.multibody import (
    DRIVE_FLANK,
    SEPARATED,
    ContactLoss,
    MultibodyLoadChange,
    MultibodySteady,
    MultibodySweep,
)
from hypoid_mbs.solvers.multibody.builder import MultibodyOptions, MultibodySystem, build_multibody
from hypoid_mbs.solvers.multibody.drive import (
    RPM,
    SpeedProfile,
    TorqueProfile,
    design_mean_weights,
)
from hypoid_mbs.solvers.multibody.integration import (
    CHUNK_STEPS,
    DEFAULT_STEPS_STEADY,
    DEFAULT_STEPS_SWEEP,
    Progress,
    RawRun,
    add_sensors,
    check_user_time_step,
    check_work,
    integrate,
    planned_steps,
    stable_time_step,
    time_step,
)
from hypoid_mbs.solvers.multibody.load_following_mesh import (
    LoadFollowing,
    LoadFollowingMesh,
    MeshLoadTable,
    mesh_paths,
)

SETTLE_RESIDUAL = 1e-3  # steady runs: start transient left at the window
LEAD_IN_RESIDUAL = 1e-2  # sweeps: start transient left when the ramp begins
MEMBER_DOFS = {"pinion": PINION_TRANSLATIONS, "gear": GEAR_TRANSLATIONS}


def _check_positive(value: float | None, field: str, unit: str, allow_zero: bool = False):
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise HypoidInputError(field, value, f"a number of {unit}") from None
    if not math.isfinite(v) or v < 0 or (v == 0 and not allow_zero):
        raise HypoidInputError(field, value, f"a finite number {'>=' if allow_zero else '>'} 0 "
                                             f"{unit}")
    return v


def _check_cycles(cycles: int) -> int:
    if isinstance(cycles, bool) or not isinstance(cycles, int | np.integer) or cycles < 2:
        raise HypoidInputError("cycles", cycles, "a whole number of mesh cycles >= 2")
    return int(cycles)


def fastest_mode(md: MeshDynamics) -> float:
    """max_k |lambda_k| of the elastic complex modes (rad/s): the explicit step's limit."""
    return float(np.max(np.abs(md.modes.eigenvalues)))


def decay_rate(md: MeshDynamics) -> float:
    """sigma_min = min_k(-Re lambda_k) over the elastic complex modes (1/s)."""
    return float(np.min(-md.modes.eigenvalues.real))


def sweep_lag_fraction(md: MeshDynamics, resonance_rpm: float, rpm_per_s: float,
                       harmonic: int = 1) -> float:
    """Estimated envelope-peak shift tau (df/dt) / f_n of a sweep through the resonance of
    the complex mode nearest to harmonic ``harmonic`` at ``resonance_rpm`` (see module doc)."""
    f_exc = md.teeth_pinion * harmonic * resonance_rpm / 60.0
    ev = md.modes.eigenvalues
    k = int(np.argmin(np.abs(np.abs(ev.imag) / (2 * math.pi) - f_exc)))
    tau = 1.0 / (-ev[k].real)
    df_dt = md.teeth_pinion * harmonic * abs(rpm_per_s) / 60.0
    return tau * df_dt / f_exc


def _options(contact_loss: bool, backlash_um: float | None,
             controller_bandwidth_hz: float | None, mesh_phase: str) -> MultibodyOptions:
    b = _check_positive(backlash_um, "backlash_um", "µm")
    return MultibodyOptions(contact_loss=bool(contact_loss),
                            backlash=None if b is None else 1e-6 * b,
                            controller_bandwidth_hz=controller_bandwidth_hz,
                            mesh_phase=mesh_phase)


def _build(md: MeshDynamics, profile: SpeedProfile, options: MultibodyOptions,
           excitation) -> MultibodySystem:
    system = build_multibody(md.model, profile, options, excitation)
    add_sensors(system)
    return system


def _common(system: MultibodySystem, raw: RawRun, kind: str, evaluated: np.ndarray) -> dict:
    """Fields of MultibodyRun from the raw histories; contact loss over ``evaluated``."""
    model, law = system.model, system.law
    h = model.mesh_vector
    z_p = model.scenario.gear_set.teeth_pinion
    X, V = raw.dofs, raw.velocities
    w = system.phase_row
    h_c = model.geometry.coast_mesh_vector
    phi = z_p * (X @ w)
    moving = law.vectors(raw.t) if isinstance(law, LoadFollowingMesh) else None
    if moving is not None and np.all(moving[0] == h) and np.all(moving[1] == h_c) and not (
            moving[2].any() or moving[3].any()):
        moving = None  # the vectors never moved from the model's: its arithmetic exactly
    if moving is None:
        delta = X @ h
        args = (delta, V @ h, phi, z_p * (V @ w), X @ h_c, V @ h_c)
    else:  # each sample with the mesh vectors its step ran with (load_following_mesh)
        H, H_c, d0, dc0 = moving
        delta = np.einsum("ij,ij->i", X, H) + d0
        args = (delta, np.einsum("ij,ij->i", V, H), phi, z_p * (V @ w),
                np.einsum("ij,ij->i", X, H_c) + dc0, np.einsum("ij,ij->i", V, H_c))
    if isinstance(law, LoadFollowingMesh):  # each sample with the coefficients it ran with
        fn, contact = law.law.force(*args, mesh=law.mesh_arrays(raw.t, phi))
    else:
        fn, contact = law.force(*args)
    speed = V[:, TP] / RPM
    forces = {}
    for member, dofs in MEMBER_DOFS.items():
        d = list(dofs)
        forces[member] = np.diag(model.Ks)[d] * X[:, d] + np.diag(model.Cs)[d] * V[:, d]
    out_of_contact = evaluated & ((contact != DRIVE_FLANK) | (fn < 0))
    n_eval = int(evaluated.sum())
    loss = ContactLoss(
        modelled=law.separates,
        fraction=float(out_of_contact.sum() / n_eval) if n_eval else 0.0,
        first_time=float(raw.t[out_of_contact][0]) if out_of_contact.any() else None,
        min_mesh_force=float(fn[evaluated].min()) if n_eval else float("nan"),
        speeds_rpm=speed[out_of_contact],
    )
    return dict(
        kind=kind, scenario_name=model.scenario.name, t=raw.t, speed_rpm=speed,
        reference_speed_rpm=system.profile.omega_array(raw.t) / RPM, mesh_force=fn,
        mesh_deflection=delta, contact_state=contact, dofs=X, velocities=V,
        bearing_forces=forces, static_mesh_force=model.static_mesh_force,
        time_step=raw.time_step, complete=raw.complete, message=raw.message,
        contact_loss=loss, wall_time_s=raw.wall_time_s, steps=raw.steps,
    )


def fit_harmonics(phi: np.ndarray, fn: np.ndarray, harmonics: np.ndarray
                  ) -> tuple[float, np.ndarray]:
    """Least-squares mean and phasors P_h of Fn = mean + Re sum P_h e^{i h phi}."""
    cols = [np.ones_like(phi)]
    for n in harmonics:
        cols += [np.cos(n * phi), np.sin(n * phi)]
    coef = np.linalg.lstsq(np.column_stack(cols), fn, rcond=None)[0]
    # a cos + b sin = Re((a - i b) e^{i phi})
    return float(coef[0]), coef[1::2] - 1j * coef[2::2]


def _fixed_speed_step(md: MeshDynamics, f_m: float, time_step_s: float | None,
                      steps_per_period: int, integrator: str) -> float:
    """The time step at a fixed mesh frequency f_m: the user's, checked, or
    ``steps_per_period`` per period of the highest LTE harmonic, within the integrator's
    stability limit for the fastest mode."""
    harmonic = int(np.max(md.harmonics))
    if time_step_s is not None:
        return check_user_time_step(time_step_s, f_m, harmonic, integrator, fastest_mode(md))
    return stable_time_step(time_step(f_m, harmonic, steps_per_period), integrator,
                            fastest_mode(md))


def _fail(result, raise_on_failure: bool):
    if raise_on_failure:
        err = SolverError(result.message)
        err.partial = result  # the samples computed before the failure, complete = False
        raise err
    return result


def simulate_steady(scenario: Scenario, speed_rpm: float, *, cycles: int = 20,
                    settle_time_s: float | None = None,
                    steps_per_period: int = DEFAULT_STEPS_STEADY,
                    time_step_s: float | None = None, contact_loss: bool = False,
                    backlash_um: float | None = None, excitation=None,
                    controller_bandwidth_hz: float | None = None, mesh_phase: str = "pinion",
                    integrator: str = "trapezoidal", progress: Progress | None = None,
                    raise_on_failure: bool = True,
                    max_steps: int | None = None) -> MultibodySteady:
    """Steady running at ``speed_rpm`` (pinion): settle, then evaluate ``cycles`` mesh cycles.

    Returns Kv = max Fn / F_n_bar over the window and the mesh-force phasors of the
    excitation's harmonics. A failed run raises :class:`SolverError` (its ``.partial`` is the
    incomplete result) or, with ``raise_on_failure=False``, returns it with Kv = NaN.
    A run needing more than ``max_steps`` time steps (default
    :data:`~hypoid_mbs.solvers.multibody.integration.MAX_STEPS`) is refused before it starts.
    """
    n = check_speed(speed_rpm)
    cycles = _check_cycles(cycles)
    settle = _check_positive(settle_time_s, "settle_time_s", "s", allow_zero=True)
    options = _options(contact_loss, backlash_um, controller_bandwidth_hz, mesh_phase)
    md = mesh_dynamics(scenario, excitation)
    f_m = md.teeth_pinion * n / 60.0
    dt = _fixed_speed_step(md, f_m, time_step_s, steps_per_period, integrator)
    if settle is None:
        settle = math.log(1.0 / SETTLE_RESIDUAL) / decay_rate(md)
    # Whole steps per mesh cycle keep the window on whole cycles: rounded up, so the step used
    # is never coarser than the given or derived one (which meets the accuracy rule), only
    # finer by less than one step per cycle (< 1/20 H of it).
    steps_per_cycle = max(1, math.ceil(1.0 / (f_m * dt) * (1 - 1e-12)))
    dt = 1.0 / (f_m * steps_per_cycle)
    settle = math.ceil(settle / dt) * dt
    end = settle + cycles * steps_per_cycle * dt
    check_work(planned_steps(end, dt), max_steps, "speed_rpm", speed_rpm)
    profile = SpeedProfile.constant(n)
    system = _build(md, profile, options, excitation)
    raw = integrate(system, end, dt, progress, integrator)
    window = raw.t >= settle - 0.5 * raw.time_step
    fields = _common(system, raw, "steady", window)
    extra = dict(speed=n, settle_time=settle, cycles=cycles, window=window,
                 harmonics=md.harmonics)
    if not raw.complete or window.sum() < 2 * steps_per_cycle:
        nan_p = np.full(len(md.harmonics), np.nan + 0j)
        result = MultibodySteady(**fields, **extra, mesh_force_phasors=nan_p)
        if raw.complete:  # finished, but too short to evaluate: never a finished Kv
            result = dataclasses.replace(result, complete=False,
                                         message="the evaluation window holds < 2 mesh cycles")
        return _fail(result, raise_on_failure)
    fn = fields["mesh_force"][window][:-1]  # drop the sample closing the last cycle
    # Harmonics of the mesh frequency in time, as the analytic phasors: regress on the phase
    # of the rigid-body angle (omega_m t + const at steady speed). The pinion's own angle
    # would be phase-modulated by its vibration and smear the large 1st harmonic into the
    # others (by ~P_1 z_p |Theta_p| / 2, 4 N near the main peak).
    phi = md.teeth_pinion * (raw.dofs[window] @ design_mean_weights(md.model))[:-1]
    mean, phasors = fit_harmonics(phi, fn, md.harmonics)
    f_bar = fields["static_mesh_force"]
    return MultibodySteady(**fields, **extra, mesh_force_phasors=phasors, mean_mesh_force=mean,
                           kv=float(fn.max() / f_bar), fn_max=float(fn.max()),
                           fn_min=float(fn.min()))


def kv_envelope(phi: np.ndarray, fn: np.ndarray, speed_rpm: np.ndarray, f_bar: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per complete mesh cycle: mean speed, max Fn / F_n_bar, min Fn / F_n_bar (up to the
    first non-finite or absurd sample, |Fn| > 1000 F_n_bar, of an incomplete run)."""
    with np.errstate(invalid="ignore"):
        bad = ~(np.isfinite(phi) & np.isfinite(speed_rpm) & (np.abs(fn) < 1e3 * f_bar))
    if bad.any():
        end = int(np.argmax(bad))
        phi, fn, speed_rpm = phi[:end], fn[:end], speed_rpm[:end]
    if len(phi) < 2:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    direction = 1.0 if phi[-1] >= phi[0] else -1.0
    cycle = np.floor(direction * (phi - phi[0]) / (2 * math.pi)).astype(int)
    starts = np.flatnonzero(np.diff(cycle, prepend=cycle[0] - 1))
    if len(starts) < 2:
        return np.zeros(0), np.zeros(0), np.zeros(0)
    counts = np.diff(np.append(starts, len(cycle)))
    full = slice(0, len(starts) - 1)  # the last cycle is cut by the end of the run
    kv = np.maximum.reduceat(fn, starts)[full] / f_bar
    kv_min = np.minimum.reduceat(fn, starts)[full] / f_bar
    speeds = (np.add.reduceat(speed_rpm, starts) / counts)[full]
    return speeds, kv, kv_min


def check_sweep(kind: str, rpm_from: float, rpm_to: float, duration_s: float,
                lead_in_s: float | None) -> tuple[float, float, float, float | None]:
    """The sweep's speeds (rpm), ramp time and lead-in (s, None: derived), checked."""
    a = check_speed(rpm_from, "rpm_from")
    b = check_speed(rpm_to, "rpm_to")
    if kind == "runup" and not b > a:
        raise HypoidInputError("rpm_to", rpm_to, f"> rpm_from = {rpm_from} for a run-up")
    if kind == "coastdown" and not b < a:
        raise HypoidInputError("rpm_to", rpm_to, f"< rpm_from = {rpm_from} for a coast-down")
    duration = _check_positive(duration_s, "duration_s", "s")
    return a, b, duration, _check_positive(lead_in_s, "lead_in_s", "s", allow_zero=True)


def sweep_step_rule(profile: SpeedProfile, teeth_pinion: int, harmonic: int,
                    steps_per_period: int, integrator: str, omega_max: float):
    """step_for(t0) of :func:`integrate` for a sweep: ``steps_per_period`` per period of
    harmonic ``harmonic`` held at the chunk's highest set speed (its start or end), within
    the integrator's stability limit for the fastest mode omega_max (rad/s)."""
    def at(t: float) -> float:
        return stable_time_step(time_step(teeth_pinion * profile.omega(t) / RPM / 60.0,
                                          harmonic, steps_per_period), integrator, omega_max)

    def step_for(t0: float) -> float:
        h = at(t0)
        return min(h, at(t0 + CHUNK_STEPS * h))
    return step_for


def _sweep(kind: str, scenario: Scenario, rpm_from: float, rpm_to: float, duration_s: float,
           lead_in_s: float | None, steps_per_period: int, time_step_s: float | None,
           contact_loss: bool, backlash_um: float | None, excitation,
           controller_bandwidth_hz: float | None, mesh_phase: str, integrator: str,
           progress: Progress | None, raise_on_failure: bool,
           max_steps: int | None = None) -> MultibodySweep:
    a, b, duration, lead_in = check_sweep(kind, rpm_from, rpm_to, duration_s, lead_in_s)
    options = _options(contact_loss, backlash_um, controller_bandwidth_hz, mesh_phase)
    md = mesh_dynamics(scenario, excitation)
    if lead_in is None:
        lead_in = math.log(1.0 / LEAD_IN_RESIDUAL) / decay_rate(md)
    profile = SpeedProfile.ramp(a, b, duration, t_start=lead_in)
    harmonic = int(np.max(md.harmonics))
    omega_max = fastest_mode(md)
    f_top = md.teeth_pinion * max(a, b) / 60.0
    dt = (check_user_time_step(time_step_s, f_top, harmonic, integrator, omega_max)
          if time_step_s is not None
          else stable_time_step(time_step(md.teeth_pinion * max(a, b) / 60.0, harmonic,
                                          steps_per_period), integrator, omega_max))
    step_for = None if time_step_s is not None else sweep_step_rule(
        profile, md.teeth_pinion, harmonic, steps_per_period, integrator, omega_max)
    check_work(planned_steps(lead_in + duration, dt, step_for), max_steps, "duration_s",
               duration_s)
    system = _build(md, profile, options, excitation)
    raw = integrate(system, lead_in + duration, dt, progress, integrator, step_for)
    ramp = raw.t >= lead_in
    fields = _common(system, raw, kind, ramp)
    phi = md.teeth_pinion * (raw.dofs[ramp] @ design_mean_weights(md.model))  # see steady
    speeds, kv, kv_min = kv_envelope(phi, fields["mesh_force"][ramp], fields["speed_rpm"][ramp],
                                     fields["static_mesh_force"])
    geo, mass = md.model.geometry, scenario.mass
    alpha_g = profile.rate * geo.lambda_p / geo.lambda_g
    inertia_load = (mass.gear_inertia + mass.output_inertia) * alpha_g / geo.lambda_g
    result = MultibodySweep(**fields, rpm_from=a, rpm_to=b, duration_s=duration,
                            kv_speeds_rpm=speeds, kv=kv, kv_min=kv_min,
                            inertia_load_fraction=inertia_load / fields["static_mesh_force"])
    return result if raw.complete else _fail(result, raise_on_failure)


def simulate_runup(scenario: Scenario, rpm_from: float = 500.0, rpm_to: float = 12000.0,
                   duration_s: float = 1.0, *, lead_in_s: float | None = None,
                   steps_per_period: int = DEFAULT_STEPS_SWEEP, time_step_s: float | None = None,
                   contact_loss: bool = False, backlash_um: float | None = None,
                   excitation=None, controller_bandwidth_hz: float | None = None,
                   mesh_phase: str = "pinion", integrator: str = "trapezoidal",
                   progress: Progress | None = None,
                   raise_on_failure: bool = True, max_steps: int | None = None) -> MultibodySweep:
    """Linear speed ramp rpm_from -> rpm_to over ``duration_s`` after a lead-in at rpm_from;
    Kv envelope per mesh cycle (``kv_speeds_rpm``, ``kv``). Failure as :func:`simulate_steady`.
    """
    return _sweep("runup", scenario, rpm_from, rpm_to, duration_s, lead_in_s, steps_per_period,
                  time_step_s, contact_loss, backlash_um, excitation, controller_bandwidth_hz,
                  mesh_phase, integrator, progress, raise_on_failure, max_steps)


def simulate_coastdown(scenario: Scenario, rpm_from: float = 12000.0, rpm_to: float = 500.0,
                       duration_s: float = 1.0, *, lead_in_s: float | None = None,
                       steps_per_period: int = DEFAULT_STEPS_SWEEP,
                       time_step_s: float | None = None, contact_loss: bool = False,
                       backlash_um: float | None = None, excitation=None,
                       controller_bandwidth_hz: float | None = None, mesh_phase: str = "pinion",
                       integrator: str = "trapezoidal", progress: Progress | None = None,
                       raise_on_failure: bool = True,
                       max_steps: int | None = None) -> MultibodySweep:
    """Controlled deceleration rpm_from -> rpm_to (the speed controller follows a falling
    ramp, T_L stays on); otherwise as :func:`simulate_runup`."""
    return _sweep("coastdown", scenario, rpm_from, rpm_to, duration_s, lead_in_s,
                  steps_per_period, time_step_s, contact_loss, backlash_um, excitation,
                  controller_bandwidth_hz, mesh_phase, integrator, progress, raise_on_failure,
                  max_steps)


# After a separation, the impact's peak lies within about one period of the lowest
# torsional mode (242 Hz for the seed: 4.1 ms); 5 ms covers it without reaching far into the
# following steady contact.
IMPACT_WINDOW_S = 5e-3
# Kv per cycle only where |T_L| is at least this share of the profile's largest |T_L|
KV_MIN_LOAD_FRACTION = 0.1


def _separations(t: np.ndarray, state: np.ndarray) -> tuple[tuple[float, float], ...]:
    """[start, end] of each run of SEPARATED samples (the last may end at the run's end)."""
    open_ = np.asarray(state) == SEPARATED
    edges = np.flatnonzero(np.diff(np.concatenate([[0], open_.astype(int), [0]])))
    return tuple((float(t[a]), float(t[min(b, len(t) - 1)])) for a, b in zip(
        edges[::2], edges[1::2], strict=True))


def _impacts(t, fn, state, separations, window):
    out = []
    for _, end in separations:
        inside = (t >= end) & (t <= end + window)
        if end >= t[-1] or not inside.any():
            continue
        i = np.flatnonzero(inside)[int(np.argmax(np.abs(fn[inside])))]
        out.append((float(t[i]), float(abs(fn[i])), int(state[i])))
    return tuple(out)


def _check_tables(tables: TorqueTables | None, load: TorqueProfile):
    """The mesh at the profile's first torque; refuses a profile outside the tables (their
    own range check, unless they extrapolate) or reaching T_L <= 0 without coast rows."""
    if tables is None:
        raise HypoidInputError("tables", None, "LTCA tables at several torques "
                               "(torque_tables) for mesh = 'tables'")
    torques = np.asarray(tables.torques_nm, dtype=float)
    if min(load.torques_nm) <= 0.0 and not np.any(torques < 0.0):
        raise HypoidInputError(
            "tables", f"drive rows only ({torques[0]:g}..{torques[-1]:g} N m)",
            f"coast rows (torque_nm < 0) for a profile reaching T_L = "
            f"{min(load.torques_nm):g} N m: the coast flank's LTE and stiffness are missing")
    for torque in (min(load.torques_nm), max(load.torques_nm)):
        tables.excitation(torque)  # raises outside the tabulated range
    return tables.excitation(load.initial)


def simulate_load_change(scenario: Scenario, speed_rpm: float, load: TorqueProfile, *,
                         settle_time_s: float | None = None,
                         steps_per_period: int = DEFAULT_STEPS_STEADY,
                         time_step_s: float | None = None, contact_loss: bool = False,
                         backlash_um: float | None = None, excitation=None,
                         controller_bandwidth_hz: float | None = None,
                         mesh_phase: str = "pinion", integrator: str = "trapezoidal",
                         progress: Progress | None = None, raise_on_failure: bool = True,
                         max_steps: int | None = None, mesh: str = "scenario",
                         tables: TorqueTables | None = None) -> MultibodyLoadChange:
    """Steady set speed with the load torque following ``load`` (:class:`TorqueProfile`,
    which starts at T_L > 0 on the drive flank: the run starts from that static state), then
    ``settle_time_s`` (default: the start transient's decay to 1 %) after its last point.

    A profile that reaches T_L <= 0 needs ``backlash_um``: the coast flank then takes the
    load after the teeth cross the backlash (separation, impact). Kv per mesh cycle is taken
    against the carrying flank's quasi-static force at the cycle's torque
    (:class:`MultibodyLoadChange`). Failure as :func:`simulate_steady`.

    ``mesh``: "scenario" (default: one mesh, the scenario's LTE or ``excitation``,
    throughout) or "tables": the LTE harmonics, k_bar and c follow the LTCA ``tables``
    (:class:`~hypoid_mbs.mesh.load_dependence.TorqueTables`) at the mesh's cycle-mean torque,
    updated every step (:mod:`~hypoid_mbs.solvers.multibody.load_following_mesh`). The
    profile must lie within the tabulated torques (unless the tables extrapolate), and a
    profile reaching T_L <= 0 needs coast rows (torque_nm < 0) in them.
    """
    n = check_speed(speed_rpm)
    if not load.initial > 0.0:
        raise HypoidInputError("load torque profile", load.initial,
                               "a profile starting at T_L > 0 N m (the drive flank's static "
                               "state the run starts from)")
    if min(load.torques_nm) <= 0.0 and backlash_um is None:
        raise HypoidInputError("backlash_um", None, "a normal backlash (um) for a torque "
                               "profile that reaches T_L <= 0 (the coast flank takes it)")
    settle = _check_positive(settle_time_s, "settle_time_s", "s", allow_zero=True)
    options = dataclasses.replace(
        _options(contact_loss, backlash_um, controller_bandwidth_hz, mesh_phase),
        load_torque=load)
    if mesh == "tables":
        if excitation is not None:
            raise HypoidInputError("excitation", excitation.source if hasattr(
                excitation, "source") else excitation, "none with mesh = 'tables' (the "
                "tables give the mesh at every torque)")
        excitation = _check_tables(tables, load)
    elif mesh != "scenario":
        raise HypoidInputError("mesh", mesh, "'scenario' (one mesh throughout) or 'tables' "
                               "(LTCA tables followed at the mesh load)")
    elif tables is not None:
        raise HypoidInputError("tables", tables.sources, "only with mesh = 'tables'")
    scenario = scenario_at_torque(scenario, load.initial)
    md = mesh_dynamics(scenario, excitation)
    if settle is None:
        settle = math.log(1.0 / LEAD_IN_RESIDUAL) / decay_rate(md)
    f_m = md.teeth_pinion * n / 60.0
    dt = _fixed_speed_step(md, f_m, time_step_s, steps_per_period, integrator)
    end = load.end_time + settle
    check_work(planned_steps(end, dt), max_steps, "load torque profile", load.times_s)
    if mesh == "tables":
        t_lo, t_hi = float(tables.torques_nm[0]), float(tables.torques_nm[-1])
        if tables.extrapolate:
            t_lo, t_hi = min(t_lo, *load.torques_nm), max(t_hi, *load.torques_nm)
        options = dataclasses.replace(options, load_following=LoadFollowing(
            MeshLoadTable.from_tables(tables, t_lo, t_hi),
            max(1, round(1.0 / (f_m * dt))), load.initial,
            *mesh_paths(tables, md.model.geometry, t_lo, t_hi)))
    system = _build(md, SpeedProfile.constant(n), options, excitation)
    raw = integrate(system, end, dt, progress, integrator)
    fields = _common(system, raw, "load_change", np.ones(raw.t.size, bool))
    t, fn, state = raw.t, fields["mesh_force"], fields["contact_state"]
    torque = load.torque_array(t)
    geo = md.model.geometry
    lever = {True: abs(geo.lambda_g), False: abs(geo.coast_mesh_vector[TG])}
    moving = (system.law.vectors(t) if isinstance(system.law, LoadFollowingMesh) else None)
    phi = md.teeth_pinion * (raw.dofs @ design_mean_weights(md.model))
    cycle = np.floor((phi - phi[0]) / (2 * math.pi)).astype(int)
    starts = np.flatnonzero(np.diff(cycle, prepend=cycle[0] - 1))[:-1]  # complete cycles
    times, torques, speeds, kv = [], [], [], []
    for a, b in zip(starts, np.append(starts[1:], len(t))[: len(starts)], strict=True):
        mid = (a + b) // 2
        q = float(torque[mid])
        if abs(q) < KV_MIN_LOAD_FRACTION * max(abs(x) for x in load.torques_nm):
            continue  # near T_L = 0 the ratio to a vanishing static force means nothing
        carried = fn[a:b] if q > 0 else -fn[a:b]  # the flank that carries T_L
        times.append(float(t[mid]))
        torques.append(q)
        speeds.append(float(np.mean(fields["speed_rpm"][a:b])))
        arm = (lever[q > 0] if moving is None  # the carrying flank's arm in that cycle
               else abs(float(moving[0 if q > 0 else 1][mid, TG])))
        kv.append(float(np.max(carried)) / (abs(q) / arm))
    gaps = _separations(t, state)
    following = {}
    if isinstance(system.law, LoadFollowingMesh):
        mesh_torque, rows = system.law.history(t)
        following = dict(mesh_table_torque_nm=mesh_torque,
                         mesh_mean_stiffness=rows[:, 2 * system.law.spec.table.harmonics],
                         mesh_source=system.law.spec.table.source)
    result = MultibodyLoadChange(**following,
        **fields, speed=n, torque_profile_times=load.times_s,
        torque_profile_torques=load.torques_nm, torque_nm=torque, cycle_times_s=np.array(times),
        cycle_torques_nm=np.array(torques), cycle_speeds_rpm=np.array(speeds),
        kv=np.array(kv), separations=gaps,
        impacts=_impacts(t, fn, state, gaps, IMPACT_WINDOW_S), impact_window_s=IMPACT_WINDOW_S)
    return result if raw.complete else _fail(result, raise_on_failure)
