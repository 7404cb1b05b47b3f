"""Time integration of the Exudyn drive model: settings, the guarded solver loop, raw output.

Integrator
----------
Generalized-alpha with spectral radius rho_inf = 1, i.e. the trapezoidal rule (Newmark
beta = 1/4, gamma = 1/2): second order and free of numerical damping, so the amplitudes of
lightly damped modes (zeta ~ 0.01-0.02 here) are not eaten by the integrator. Applied to a
linear system it is the bilinear (Tustin) map, whose only error is a frequency warping: the
response to excitation frequency Omega equals the exact response at
Omega' = (2/dt) tan(Omega dt/2), a relative error (pi/N)^2/3 at N steps per period
(0.08 % at N = 64, 0.2 % at N = 40, 0.8 % at N = 20). Near a resonance the amplitude is
sensitive to that shift (by ~1/|1 - r| at frequency ratio r), hence the defaults: N = 64
steps per period of the highest harmonic H for steady runs (the first harmonic then gets
64 H = 192), N = 32 for speed sweeps (the envelope peak speed moves by the 0.3 % warping
only). A user's step needs N >= 20. The warping depends only on the excitation's steps per period,
not on the modes' frequencies (modes far above it respond quasi-statically, correctly), so a
sweep holds N at the current set speed: the step is fixed within each chunk of CHUNK_STEPS
steps and follows the speed from chunk to chunk (a 500 -> 12 000 rpm run-up needs 2.2x fewer
steps than at the top speed's step throughout).

No error control (no adaptivity within a chunk): a known, speed-independent dispersion.
Newton relative tolerance 1e-6 (for run-ups), solution files off, sensors kept in memory.

Linear step: with the linear mesh law (Fourier LTE, constant k_bar, no contact loss) the
equations are linear in the state except for the mesh phase of e(phi), phi = z_p theta_p,
whose derivative k z_p de/dphi is at most 0.15 % of the mesh row's k lambda_p for the seed
and is left out of the (constant) Jacobian. Newton then needs two or three residual
evaluations per step to reach 1e-6, although the first update already leaves only that
0.15 % of the step's (small) predictor correction. For that law the step is therefore solved
by one Newton update (Exudyn's ``newton.active = False``, a linearly implicit trapezoidal
step): the 1-s run-up's Kv envelope is unchanged (max |Kv - Kv_ref| against solve_ivp
DOP853 at rtol 1e-9: 3.17e-4 either way, set by the trapezoidal frequency warping) at 70 %
of the residual evaluations. Every nonlinear law (contact loss, backlash, varying k, the
tooth-pair connector) iterates to the tolerance as before.

Failure handling
----------------
The run is integrated in chunks of CHUNK_STEPS steps (one Exudyn call each, continuing from
the previous state: results equal a single call to the Newton tolerance). After each chunk
every new sample is checked: finite, mesh deflection below ``ABSURD_DEFLECTION_FACTOR`` x the
static one + 1 mm, pinion speed within half its set point; then progress is reported through
the callback. No Python hook runs per step (a post-step hook cost ~30 % of the run time, and a
preStep load update lags a step, may diverge). Newton failures raised by Exudyn end the run
the same way; so does a locked coordinate (tilt) that leaves 0, which would mean that
something forces it against the builder's stiff lock. In every case the samples up to the
first bad one are returned with
``complete = False`` and a message naming the time, the speed and a hint.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.model.linear_model import TP
from hypoid_mbs.solvers.multibody.builder import MEMBERS, MultibodySystem

DEFAULT_STEPS_STEADY = 64
DEFAULT_STEPS_SWEEP = 32
MIN_STEPS_PER_PERIOD = 20
NEWTON_RELATIVE_TOLERANCE = 1e-6
SPECTRAL_RADIUS = 1.0
CHUNK_STEPS = 2000  # steps per solver call: checks and progress between calls
ABSURD_DEFLECTION_FACTOR = 100.0
ABSURD_DEFLECTION_FLOOR = 1e-3  # m
LOCK_TOLERANCE = 1e-9  # m or rad: a locked coordinate beyond it means the lock was forced
SPEED_TOLERANCE = 0.5  # fraction of the set point (plus 100 rpm) before a run counts as lost

# "trapezoidal": the default (see above); "rk4": explicit Runge-Kutta 4, conditionally stable
# (dt < 2.8/omega_max; a derived step is capped, :func:`stable_time_step`), 4th order and
# without Newton iterations through contact switches, for comparisons and contact loss.
INTEGRATORS = {"trapezoidal": exu.DynamicSolverType.GeneralizedAlpha,
               "rk4": exu.DynamicSolverType.RK44}

# progress(simulated_time, end_time, wall_time)
Progress = Callable[[float, float, float], None]


def time_step(mesh_frequency_hz: float, highest_harmonic: int, steps_per_period: int) -> float:
    """dt giving ``steps_per_period`` steps per period of harmonic H at mesh frequency f_m."""
    if isinstance(steps_per_period, bool) or not isinstance(steps_per_period, int) or (
            steps_per_period < MIN_STEPS_PER_PERIOD):
        raise HypoidInputError("steps_per_period", steps_per_period,
                               f"a whole number >= {MIN_STEPS_PER_PERIOD} (steps per period of "
                               "the highest harmonic)")
    return 1.0 / (steps_per_period * highest_harmonic * mesh_frequency_hz)


# RK4 is stable for |lambda dt| <= 2 sqrt(2) on the imaginary axis, where the lightly damped
# modes lie; a derived step keeps half of that, which also covers a mesh up to 4x stiffer than
# k_bar (omega ~ sqrt(k): overlapping tooth pairs).
RK4_STABILITY_LIMIT = 2.0 * math.sqrt(2.0)
RK4_STABLE_FRACTION = 0.5


def stable_time_step(dt: float, integrator: str, omega_max: float) -> float:
    """A derived step ``dt``, capped for the explicit RK4 at RK4_STABLE_FRACTION of its
    stability limit for the fastest mode omega_max (rad/s): steps per period of the
    excitation alone would exceed it at low speed (500 rpm, 20 steps per period of the 3rd
    harmonic: 182 us, against 150 us for the seed's 3003 Hz mesh mode). The trapezoidal rule
    is A-stable: ``dt`` unchanged. A step the user gives (``time_step_s``) is never capped."""
    if integrator == "rk4" and omega_max > 0:
        return min(dt, RK4_STABLE_FRACTION * RK4_STABILITY_LIMIT / omega_max)
    return dt


def check_user_time_step(dt: float, mesh_frequency_hz: float, highest_harmonic: int,
                         integrator: str, omega_max: float) -> float:
    """A step the user gives (``time_step_s``) under the rule a derived step meets: at least
    MIN_STEPS_PER_PERIOD steps per period of the highest excited harmonic at the highest mesh
    frequency of the run (the trapezoidal rule's frequency warping, module doc, is then
    <= 0.8 %), and for the explicit RK4 also the derived step's stability cap for the fastest
    mode. A coarser step is refused with the limit: the trapezoidal rule does not diverge, it
    silently gives a wrong answer (a step of 1e-3 s at the seed's 12 000 rpm: Kv 1.02 instead
    of 1.002)."""
    dt = check_time_step(dt)
    limit = time_step(mesh_frequency_hz, highest_harmonic, MIN_STEPS_PER_PERIOD)
    rule = (f"<= {limit:.4g} s: at least {MIN_STEPS_PER_PERIOD} steps per period of mesh "
            f"harmonic {highest_harmonic} at {mesh_frequency_hz:.6g} Hz")
    stable = stable_time_step(limit, integrator, omega_max)
    if stable < limit:
        limit = stable
        rule = (f"<= {limit:.4g} s: the explicit RK4's stability cap "
                f"({RK4_STABLE_FRACTION:g} x {RK4_STABILITY_LIMIT:.4g}/omega_max, fastest mode "
                f"{omega_max / (2 * math.pi):.6g} Hz), finer than {MIN_STEPS_PER_PERIOD} steps "
                f"per period of mesh harmonic {highest_harmonic}")
    if dt > limit * (1 + 1e-9):
        raise HypoidInputError("time_step_s", dt, rule + " (omit it for the derived step)")
    return dt


def check_time_step(dt: float) -> float:
    try:
        dt = float(dt)
    except (TypeError, ValueError):
        raise HypoidInputError("time_step_s", dt, "a number of seconds > 0") from None
    if not (math.isfinite(dt) and 0 < dt < 1.0):
        raise HypoidInputError("time_step_s", dt, "0 < dt < 1 s")
    return dt


# The work a run may take unless the caller allows more (``max_steps``): 2 million steps are
# ~50 s of wall time at the ~40 000 steps/s measured for the seed (README benchmark) and
# ~1.2 GB of sensor and result arrays at STEP_BYTES each.
MAX_STEPS = 2_000_000
STEP_BYTES = 600  # measured 450-620 B per step (ru_maxrss over 5e4-1e5-step run-ups)
STEPS_PER_SECOND = 40_000.0


def planned_steps(end_time: float, dt: float,
                  step_for: Callable[[float], float] | None = None) -> int:
    """The number of steps :func:`integrate` will take, counted chunk by chunk as it does
    (no solving): fixed ``dt``, or ``step_for(t0)`` per chunk of CHUNK_STEPS."""
    if step_for is None:
        return max(1, int(round(end_time / dt)))
    t, n = 0.0, 0
    while t < end_time * (1 - 1e-12):
        h = step_for(t)
        k = max(1, min(CHUNK_STEPS, math.ceil((end_time - t) / h * (1 - 1e-12))))
        t, n = min(end_time, t + k * h), n + k
    return n


def check_work(steps: int, max_steps: int | None, field: str, value: object) -> None:
    """Refuse a run of more than ``max_steps`` steps (default MAX_STEPS) before it starts,
    saying how long and how much memory it would take and how to allow it."""
    limit = MAX_STEPS if max_steps is None else max_steps
    if isinstance(limit, bool) or not isinstance(limit, int) or limit < 1:
        raise HypoidInputError("max_steps", max_steps, "a whole number of steps >= 1")
    if steps > limit:
        minutes = steps / STEPS_PER_SECOND / 60.0
        raise HypoidInputError(
            field, value,
            f"a run of at most {limit:.3g} time steps; this one needs {steps:.3g} "
            f"(about {minutes:.3g} min and {steps * STEP_BYTES / 1e9:.3g} GB): shorten it or "
            f"allow it with max_steps (CLI --max-steps) >= {steps}")


@dataclass(frozen=True)
class RawRun:
    """Sensor histories in the DOF order of X and how the run ended."""

    t: np.ndarray
    dofs: np.ndarray  # (n, 10)
    velocities: np.ndarray  # (n, 10)
    complete: bool
    message: str
    wall_time_s: float
    steps: int
    time_step: float


def add_sensors(system: MultibodySystem) -> None:
    """In-memory coordinate and velocity sensors on every node (before assembly)."""
    mbs = system.mbs
    for member in MEMBERS:
        node = system.nodes[member]
        system.sensors[member] = tuple(
            mbs.AddSensor(ei.SensorNode(nodeNumber=node, outputVariableType=v,
                                        storeInternal=True, writeToFile=False))
            for v in (exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t))
    mbs.Assemble()


def linear_step(system: MultibodySystem) -> bool:
    """True if one Newton step per time step suffices (see the module doc): the linear mesh
    law (Fourier LTE, constant k_bar, no separation). Any other law (contact loss, backlash,
    k(phi), a replaced connector) iterates to the tolerance."""
    return bool(getattr(system.law, "linear", False))  # MeshForceLaw or a load-following one


def _settings(end_time: float, dt: float, integrator: str,
              linear: bool = False) -> exu.SimulationSettings:
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = end_time
    ti.numberOfSteps = max(1, int(round(end_time / dt)))
    ti.adaptiveStep = False
    ti.verboseMode = 0
    ti.solverType = INTEGRATORS[integrator]
    ti.generalizedAlpha.spectralRadius = SPECTRAL_RADIUS
    ti.newton.relativeTolerance = NEWTON_RELATIVE_TOLERANCE
    ti.newton.active = not linear
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 0.0  # every step
    return ss


def _read(system: MultibodySystem) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    mbs = system.mbs
    T = system.coordinate_map()
    data = {m: [np.asarray(mbs.GetSensorStoredData(s)) for s in system.sensors[m]]
            for m in MEMBERS}
    n = min(len(d) for pair in data.values() for d in pair)
    t = data[MEMBERS[0]][0][:n, 0]
    q = np.zeros((n, T.shape[1]))
    v = np.zeros_like(q)
    for m in MEMBERS:
        i0, width = system.ode2_index[m], data[m][0].shape[1] - 1  # 6, or 1 (a spin node)
        q[:, i0:i0 + width] = data[m][0][:n, 1:]
        v[:, i0:i0 + width] = data[m][1][:n, 1:]
    return t, q @ T.T, v @ T.T


def _locked_motion(system: MultibodySystem, n: int) -> np.ndarray:
    """Per sample, max |q_i| over the locked coordinates ``system.locked`` (the builder's
    stiff locks hold them at exactly 0 while nothing forces them; see builder)."""
    mbs = system.mbs
    moved = np.zeros(n)
    for member in MEMBERS:
        i0 = system.ode2_index[member]
        locked = [1 + i - i0 for i in system.locked if 0 <= i - i0 < 6]  # column 0 is t
        if locked:
            q = np.asarray(mbs.GetSensorStoredData(system.sensors[member][0]))[:n, locked]
            moved = np.maximum(moved, np.max(np.abs(q), axis=1))
    return moved


def _constant(dt: float) -> Callable[[float], float]:
    return lambda t: dt


def _solver_failure(mbs, exc: Exception) -> str:
    """What Exudyn's solver says about its failure, in one line."""
    text = f"{type(exc).__name__}: {exc}".strip().splitlines()[0]
    solver = mbs.sys.get("dynamicSolver") if hasattr(mbs, "sys") else None
    it = getattr(solver, "it", None)
    if it is not None and getattr(it, "newtonSteps", 0) >= 2:
        text = (f"Newton did not converge in {it.newtonSteps} iterations at t = "
                f"{it.currentTime:.6g} s; {text}")
    return text


def _first_bad(system: MultibodySystem, t: np.ndarray, X: np.ndarray, V: np.ndarray,
               limit: float, moved: np.ndarray | None = None) -> tuple[int, str]:
    """Index of the first non-finite or absurd sample and why (len(t), "" if none);
    ``moved``: :func:`_locked_motion` of the samples."""
    with np.errstate(invalid="ignore", over="ignore"):
        finite = np.all(np.isfinite(X), axis=1) & np.all(np.isfinite(V), axis=1)
        # a mesh following LTCA tables' geometry gives its own (load_following_mesh)
        moving = getattr(system.law, "deflection", lambda t, X: None)(t, X)
        delta = X @ system.model.mesh_vector if moving is None else moving
        w, w_ref = V[:, TP], system.profile.omega_array(t)
        tol = SPEED_TOLERANCE * np.abs(w_ref) + 100 * 2 * math.pi / 60
        checks = ((~finite, "non-finite state (NaN/inf)"),
                  (finite & (np.abs(delta) > limit), "mesh deflection beyond the plausible "
                   f"{1e6 * limit:.4g} µm (blow-up)"),
                  (finite & (np.abs(w - w_ref) > tol),
                   "the pinion speed left its set point by more than half (blow-up)"),
                  (np.zeros(len(t), bool) if moved is None else ~(moved[:len(t)] <= LOCK_TOLERANCE),
                   "a locked coordinate (tilt) left 0"))
    first, why = len(t), ""
    for bad, text in checks:
        if bad.any() and int(np.argmax(bad)) < first:
            first, why = int(np.argmax(bad)), text
    return first, why


def integrate(system: MultibodySystem, end_time: float, dt: float,
              progress: Progress | None = None, integrator: str = "trapezoidal",
              step_for: Callable[[float], float] | None = None,
              initial_accelerations: bool = True) -> RawRun:
    """Run the system from t = 0 to ``end_time`` (see module doc).

    Fixed step ~``dt`` (end_time / round(end_time / dt)), or, with ``step_for``, the step
    ``step_for(t0)`` in the chunk starting at t0 (a speed sweep keeps its steps per period
    constant that way); ``RawRun.time_step`` is the smallest step used.

    The run is cut into chunks of ~CHUNK_STEPS steps, each continuing from the last state and
    acceleration of the previous one (seamless for the one-step integrators used); between
    chunks every new sample is checked and progress is reported. No Python runs per step
    beyond the user functions of the model. ``initial_accelerations=False``: the start is
    at rest in the accelerations (an equilibrium, turning steadily), so Exudyn's initial
    solve M a = f is skipped (a system with a massless coordinate cannot do it).
    """
    dt = check_time_step(dt)
    if integrator not in INTEGRATORS:
        raise HypoidInputError("integrator", integrator, " or ".join(INTEGRATORS))
    mbs = system.mbs
    if step_for is None:
        n_steps = max(1, int(round(end_time / dt)))
        dt = end_time / n_steps
        step_for = _constant(dt)
    ss = _settings(end_time, dt, integrator, linear_step(system))
    ti = ss.timeIntegration
    static_deflection = float(system.model.mesh_vector @ system.model.static_state)
    limit = ABSURD_DEFLECTION_FACTOR * abs(static_deflection) + ABSURD_DEFLECTION_FLOOR
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    t_now, smallest, reason = 0.0, math.inf, ""
    start = time.perf_counter()
    console = exu.config.printToConsole
    exu.config.printToConsole = False  # Exudyn prints its own failure report; we raise ours
    try:
        while t_now < end_time * (1 - 1e-12):
            h = check_time_step(step_for(t_now))
            k = max(1, min(CHUNK_STEPS, math.ceil((end_time - t_now) / h * (1 - 1e-12))))
            t_next = min(end_time, t_now + k * h)
            if end_time - t_next < 0.5 * h:  # no sliver of a step at the end
                t_next = end_time
            smallest = min(smallest, (t_next - t_now) / k)
            ti.startTime, ti.endTime, ti.numberOfSteps = t_now, t_next, k
            first_chunk = not parts
            ti.generalizedAlpha.computeInitialAccelerations = initial_accelerations and first_chunk
            error = ""
            try:
                mbs.SolveDynamic(ss, updateInitialValues=True)
            except Exception as exc:  # noqa: BLE001 - any solver failure ends the run alike
                error = _solver_failure(mbs, exc)
            t, X, V = _read(system)
            moved = _locked_motion(system, len(t))
            first = not parts
            if not first:  # the chunk's first sample repeats the previous chunk's last
                t, X, V, moved = t[1:], X[1:], V[1:], moved[1:]
            bad, why = _first_bad(system, t, X, V, limit, moved)
            parts.append((t[:bad], X[:bad], V[:bad]))
            t_now = t_next
            if why or error:
                reason = why or f"the solver stopped ({error})"
                break
            if len(t) < k + (1 if first else 0):
                reason = "the solver stopped before the end of the step (no error given)"
                break
            if progress is not None:
                progress(t_now, end_time, time.perf_counter() - start)
    finally:
        exu.config.printToConsole = console
    dt = smallest if math.isfinite(smallest) else dt
    wall = time.perf_counter() - start
    t, X, V = (np.concatenate([p[i] for p in parts]) for i in range(3))
    steps = max(len(t) - 1, 0)
    if not reason:
        return RawRun(t, X, V, True, "", wall, steps, dt)
    t_fail = float(t[-1]) if len(t) else 0.0
    rpm = float(V[-1, TP] * 60 / (2 * math.pi)) if len(t) else float("nan")
    set_rpm = system.profile.omega(t_fail) * 60 / (2 * math.pi)
    message = (f"run stopped after t = {t_fail:.6g} s, set speed {set_rpm:.6g} rpm (pinion at "
               f"{rpm:.6g} rpm): {reason}; time step {dt:.3g} s: try a smaller time step "
               "(more steps per period)")
    return RawRun(t, X, V, False, message, wall, steps, dt)
