"""Exudyn's run-up and coast-down of the 14-DOF model (members with free tilts on one
RigidBodySpringDamper per bearing, gyroscopics from the rigid bodies) against the analytic
14-DOF solution (complex modes with G(Omega), solvers/analytic/six_dof.py): two solvers of
one physics.

The sweeps cross the final drive's resonance near 1760 rpm (a Kv peak of the analytic curve,
found here by maximizing it) at 357 rpm/s, slow against its build-up: the envelope then
follows the steady Kv at the instantaneous speed, raised by the ramp's own inertia load
((J_g + J_L) alpha_g / lambda_g of F_n_bar, the quasi-static torque that accelerates the
gear side). Tolerances:
- every Kv of the envelope within 2 % of the analytic Kv + ramp load (issue 20's run-up
  tolerance; the sweep lag at this rate leaves ~1 %, the trapezoidal warping at 32 steps per
  period 0.3 %);
- the peak is shifted in the sweep direction by the lag (up in a run-up, down in a
  coast-down), which is odd in the sweep direction: the mean of the two peak speeds lands
  on the steady peak within 0.5 % (as the 10-DOF sweeps: twice the warping plus the
  envelope's one-cycle resolution);
- the mean mesh force of the ramp exceeds F_n_bar by the ramp load within 10 % of it (the
  vibration averages out over ~200 cycles to a few tenths of a newton).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import hypoid_mbs as hm
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.model.six_dof_model import six_dof_model
from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve
from hypoid_mbs.solvers.multibody.six_dof_runup import (
    simulate_six_dof_coastdown,
    simulate_six_dof_runup,
)

LOW, HIGH, DURATION = 1650.0, 1900.0, 0.7  # rpm, rpm, s: through the peak near 1760 rpm


@pytest.fixture(scope="module")
def final_drive():
    return hm.load_scenario("final_drive")


@pytest.fixture(scope="module")
def analytic_peak(final_drive):
    res = minimize_scalar(lambda n: -six_dof_curve(final_drive, [n], bearings=False).kv[0],
                          bounds=(LOW + 50, HIGH - 50), method="bounded",
                          options={"xatol": 0.01})
    return float(res.x), float(-res.fun)


@pytest.fixture(scope="module")
def sweeps(final_drive):
    return (simulate_six_dof_runup(final_drive, LOW, HIGH, DURATION),
            simulate_six_dof_coastdown(final_drive, HIGH, LOW, DURATION))


def analytic_kv(scenario, speeds: np.ndarray) -> np.ndarray:
    order = np.argsort(speeds)
    kv = np.empty(speeds.size)
    kv[order] = six_dof_curve(scenario, speeds[order], bearings=False).kv
    return kv


def test_peak_is_inside_the_sweep(analytic_peak):
    assert LOW + 50 < analytic_peak[0] < HIGH - 50  # a maximum, not the bound


def test_envelope_follows_the_analytic_kv_plus_the_ramp_load(final_drive, sweeps):
    for run in sweeps:
        assert run.complete
        reference = analytic_kv(final_drive, run.kv_speeds_rpm) + run.inertia_load_fraction
        assert np.max(np.abs(run.kv / reference - 1)) <= 0.02
        assert run.kv_speeds_rpm[0] == pytest.approx(run.rpm_from, rel=0.01)
        assert run.kv_speeds_rpm[-1] == pytest.approx(run.rpm_to, rel=0.01)


def test_peak_speeds_straddle_the_steady_peak(sweeps, analytic_peak):
    up, down = sweeps
    n_peak = analytic_peak[0]
    assert up.peak_speed_rpm > n_peak > down.peak_speed_rpm
    assert 0.5 * (up.peak_speed_rpm + down.peak_speed_rpm) == pytest.approx(n_peak, rel=5e-3)


def test_ramp_inertia_load(final_drive, sweeps):
    model = six_dof_model(final_drive)
    geo = model.geometry
    for run in sweeps:
        # Newton's law on the gear side, from the model's inertias (not the solver's field)
        alpha_g = (run.rpm_to - run.rpm_from) / run.duration_s * np.pi / 30 * (
            geo.lambda_p / geo.lambda_g)
        expected = ((model.bodies["gear"].polar_inertia + final_drive.mass.output_inertia)
                    * alpha_g / geo.lambda_g / model.static_mesh_force)
        assert run.inertia_load_fraction == pytest.approx(expected, rel=1e-9)
        ramp = run.t >= run.t[-1] - run.duration_s
        extra = np.mean(run.mesh_force[ramp]) / run.static_mesh_force - 1
        assert extra == pytest.approx(expected, rel=0.1)


def test_bearing_forces_at_constant_speed_average_to_the_static_reactions(final_drive,
                                                                          sweeps):
    """Over whole mesh cycles of the lead-in (constant speed, after the start transient has
    decayed to 1 %), each bearing's mean force and moment equal the static solution
    K_b d(X_bar) of the analytic model (a static solve, not a time run), within 1 % of the
    largest static component: the LTE's harmonics average out over whole cycles."""
    run = sweeps[0]
    z_p = final_drive.gear_set.teeth_pinion
    lead = run.t < run.t[-1] - run.duration_s
    t = run.t[lead]
    period = 60.0 / (z_p * run.rpm_from)
    whole = t >= t[-1] - period * np.floor(0.5 * t[-1] / period)  # the later half, whole cycles
    static = six_dof_model(final_drive).static_bearing_forces()
    for name, force in run.bearing_forces.items():
        mean = np.mean(force[lead][whole][:-1], axis=0)
        scale = np.max(np.abs(static[name][:3]))
        np.testing.assert_allclose(mean[:3], static[name][:3], atol=0.01 * scale)
    assert run.misalignment.shape == (run.t.size, 4)
    assert run.dofs.shape == (run.t.size, 14)


def test_bad_sweep_is_refused_naming_the_key(final_drive):
    with pytest.raises(HypoidInputError, match="rpm_to"):
        simulate_six_dof_runup(final_drive, 2000.0, 1000.0, 0.1)
    with pytest.raises(HypoidInputError, match="duration_s"):
        simulate_six_dof_coastdown(final_drive, 2000.0, 1000.0, -1.0)
