"""Steady state of the 14-DOF model in Exudyn: the members spinning at a constant speed, the
LTE driving the mesh, gyroscopic moments from the rigid bodies themselves.

The free-floating chain (no controller, no load: the linear mesh of
:mod:`six_dof_system` has no static preload to carry, and the response to the LTE is that of
the loaded drive about its static state) starts turning rigidly at Omega_p and is integrated
(trapezoidal rule: generalized-alpha with spectral radius 1, no numerical damping) until
the slowest mode has decayed by SETTLE_DECAYS e-folds (1 / min(-Re lambda) of the complex
modes, without gyroscopics: the spin moves the decay rates by far less than the margin),
then over ``record_cycles`` mesh cycles. The dynamic mesh force
Fn(t) = k (delta - e) + c (delta' - e') of the recorded cycles gives the harmonics
P_h = (2/N) sum_j Fn(t_j) e^{-i h omega_m t_j}, the phasors of the analytic solver's
Fn = F_n_bar + Re sum P_h e^{i h omega_m t}. The run's X(t), X'(t) (all 14 DOFs, from
the node coordinates by the system's map T) are returned with it.
"""

from __future__ import annotations

import math
import time

import exudyn as exu
import exudyn.itemInterface as ei
import numpy as np

from hypoid_mbs.model.complex_modes import complex_modes
from hypoid_mbs.model.six_dof_model import SixDofModel, excited_model
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.six_dof import SixDofSteadyRun
from hypoid_mbs.solvers.multibody.six_dof_system import build_six_dof_multibody

RPM = 2.0 * math.pi / 60.0
SETTLE_DECAYS = 9.0  # e^-9 ~ 1e-4 of the starting transient left
STEPS_PER_PERIOD = 64  # per period of the highest harmonic (trapezoidal error ~ 1e-3)
# Newton's relative tolerance: the residual's round-off grows with the spin angles (1e-8 is
# not reached after ~1e3 steps), so the multibody runs' 1e-6.
NEWTON_RELATIVE_TOLERANCE = 1e-6


def decay_rate(model: SixDofModel) -> float:
    """sigma_min = min(-Re lambda) over the complex modes without gyroscopics (1/s)."""
    free = model.free
    sub = np.ix_(free, free)
    modes = complex_modes(model.M[sub], model.K[sub], model.C[sub],
                          (model.elastic_omega2, model.elastic_shapes[free]))
    return float(np.min(-modes.eigenvalues.real))


def settle_time(model: SixDofModel) -> float:
    """SETTLE_DECAYS / min(-Re lambda) over the complex modes (s)."""
    return SETTLE_DECAYS / decay_rate(model)


def six_dof_steady(scenario: Scenario, speed_rpm: float, *, record_cycles: int = 8,
                   steps_per_period: int = STEPS_PER_PERIOD) -> SixDofSteadyRun:
    """Exudyn's steady state at ``speed_rpm``: the recorded whole mesh cycles and the mesh
    force harmonics P_h (module docstring)."""
    model, exc = excited_model(scenario)
    harmonics = np.asarray(exc.harmonics)
    spin = RPM * float(speed_rpm)
    system = build_six_dof_multibody(model, exc, spin)
    mbs = system.mbs
    members = ("input", "pinion", "gear", "output")
    sensors = [[mbs.AddSensor(ei.SensorNode(nodeNumber=system.nodes[m], outputVariableType=v,
                                            storeInternal=True, writeToFile=False))
                for v in (exu.OutputVariableType.Coordinates,
                          exu.OutputVariableType.Coordinates_t)] for m in members]
    mbs.Assemble()
    v0 = system.velocities(model.rigid_body_mode / model.rigid_body_mode[1] * spin)
    mbs.systemData.SetODE2Coordinates_t(v0.tolist(), configuration=exu.ConfigurationType.Initial)
    w_m = scenario.gear_set.teeth_pinion * spin
    period = 2 * math.pi / w_m
    per_cycle = steps_per_period * int(np.max(harmonics))
    cycles = math.ceil(settle_time(model) / period) + record_cycles
    ss = exu.SimulationSettings()
    ti = ss.timeIntegration
    ti.endTime = cycles * period
    ti.numberOfSteps = cycles * per_cycle
    ti.adaptiveStep = False
    ti.verboseMode = 0
    ti.generalizedAlpha.spectralRadius = 1.0
    # rigid turning at rest in the accelerations (no load, no tilt rates: no gyroscopic
    # moment); the LTE node is massless, so Exudyn could not solve for them
    ti.generalizedAlpha.computeInitialAccelerations = False
    ti.newton.relativeTolerance = NEWTON_RELATIVE_TOLERANCE
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 0.0
    t0 = time.perf_counter()
    mbs.SolveDynamic(ss)
    wall = time.perf_counter() - t0
    data = [[np.asarray(mbs.GetSensorStoredData(s)) for s in pair] for pair in sensors]
    n = min(len(d) for pair in data for d in pair)
    # the last record_cycles whole cycles, without the end point (a period's repeat)
    last = slice(n - 1 - record_cycles * per_cycle, n - 1)
    t = data[0][0][last, 0]
    q = np.zeros((t.size, system.T.shape[1]))
    q_t = np.zeros_like(q)
    for member, (coords, rates) in zip(members, data, strict=True):
        i0, width = system.ode2_index[member], coords.shape[1] - 1
        q[:, i0:i0 + width], q_t[:, i0:i0 + width] = coords[last, 1:], rates[last, 1:]
    X, X_t = q @ system.T.T, q_t @ system.T.T
    h = model.mesh_vector
    rot = np.exp(1j * np.multiply.outer(w_m * t, harmonics))  # (N, H)
    coeffs = np.asarray(exc.coefficients, dtype=complex)
    e = np.real(rot @ coeffs)
    e_t = np.real((rot * (1j * w_m * harmonics)) @ coeffs)
    fn = model.mesh_stiffness * (X @ h - e) + model.mesh_damping * (X_t @ h - e_t)
    P = 2.0 / t.size * (fn @ np.conj(rot))
    return SixDofSteadyRun(
        speed_rpm=float(speed_rpm), harmonics=harmonics, mesh_force_phasors=P, t=t, dofs=X,
        velocities=X_t, mesh_force=fn,
        excitation_force=model.mesh_stiffness * e + model.mesh_damping * e_t, wall_time_s=wall,
        steps=int(ti.numberOfSteps))
