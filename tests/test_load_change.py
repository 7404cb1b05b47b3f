"""Exudyn under a load torque that changes in time, checked against independent results.

- A slow torque ramp follows the operating map: at each mesh cycle's speed and torque, the
  analytic Kv of a fixed LTE is 1 + D(n) / F_n_bar(T) exactly (the dynamic force D does not
  depend on the load in the linear model; the map's own scaling law, tested there), and the
  Exudyn per-cycle Kv must match it within 1 % (the tolerance of the steady cross-checks).
- Statics: after a tip-in and after a drive -> coast reversal, the mean force of the flank in
  contact is |T_L| / |lambda| of that flank (closed form).
- Conservation: through the backlash impact of a reversal, the work of the mesh force and the
  load torque on the gear side equals the change of its kinetic and strain energy plus the
  energy its dampers dissipate (all from the recorded states and the model's M, Ks, Cs,
  independent of the connector's code). Trapezoidal integration of a second-order scheme:
  the residual falls as dt^2.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import hypoid_mbs as hm
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.model.linear_model import TG, TL, XG, YG, ZG
from hypoid_mbs.results.multibody import COAST_FLANK, DRIVE_FLANK, SEPARATED
from hypoid_mbs.solvers.multibody.drive import TorqueProfile
from hypoid_mbs.solvers.multibody.simulate import simulate_load_change

GEAR_SIDE = [TG, XG, YG, ZG, TL]
REVERSAL = TorqueProfile.ramp(500.0, -500.0, 0.02, t_start=0.03)
BACKLASH_UM = 100.0


@pytest.fixture(scope="module")
def reversal(seed):
    return simulate_load_change(seed, 1000.0, REVERSAL, backlash_um=BACKLASH_UM,
                                settle_time_s=0.05)


def test_slow_ramp_follows_the_map(seed):
    ramp = TorqueProfile.ramp(1000.0, 3000.0, 0.5, t_start=0.05)
    r = simulate_load_change(seed, 2209.0, ramp, settle_time_s=0.0)
    # away from the ramp's two kinks by 5 time constants of the speed loop (f_c = 12 Hz)
    keep = (r.cycle_times_s > 0.15) & (r.cycle_times_s < 0.5)
    n, torque, kv = r.cycle_speeds_rpm[keep], r.cycle_torques_nm[keep], r.kv[keep]
    assert keep.sum() > 100 and np.ptp(torque) > 1300.0
    curve = hm.dynamic_load_factor(seed, np.unique(n))
    dynamic = np.interp(n, curve.speeds_rpm, (curve.kv - 1.0) * curve.static_mesh_force)
    expected = 1.0 + dynamic * hm.linear_model(seed).geometry.lambda_g / torque
    np.testing.assert_allclose(kv, expected, rtol=0.01)
    # the set speed is held (the feed-forward follows the load): within 0.1 %
    np.testing.assert_allclose(n, 2209.0, rtol=1e-3)


def test_tip_in_settles_to_the_static_force(seed):
    tip = TorqueProfile((0.03, 0.035, 0.12, 0.125), (500.0, 2500.0, 2500.0, 500.0))
    r = simulate_load_change(seed, 1500.0, tip, settle_time_s=0.1)
    lam = hm.linear_model(seed).geometry.lambda_g
    for t0, t1, torque in ((0.09, 0.12, 2500.0), (r.t[-1] - 0.03, r.t[-1], 500.0)):
        window = (r.t >= t0) & (r.t <= t1)
        # mean over ~whole mesh cycles of a 3-harmonic LTE with the residual transient:
        # 0.5 % of F_n_bar
        assert np.mean(r.mesh_force[window]) == pytest.approx(torque / lam, rel=5e-3)
    assert set(np.unique(r.contact_state)) == {DRIVE_FLANK}


def test_reversal_crosses_the_backlash(seed, reversal):
    r = reversal
    assert r.complete
    states = r.contact_state
    first_coast = int(np.argmax(states == COAST_FLANK))
    assert states[0] == DRIVE_FLANK and first_coast > 0
    assert np.any(states[:first_coast] == SEPARATED)  # the teeth cross the backlash
    assert len(r.separations) >= 1 and r.separation_time_s > 0.0
    t_imp, f_imp, flank = r.impacts[0]
    assert flank == COAST_FLANK
    geo = hm.linear_model(seed).geometry
    lam_c = abs(geo.coast_mesh_vector[TG])
    coast_force = 500.0 / lam_c
    # the impact overshoots the coast flank's quasi-static force at that instant's torque
    assert f_imp > abs(REVERSAL.torque(t_imp)) / lam_c
    tail = r.t > r.t[-1] - 0.03
    # closed-form statics of the coast flank, 0.5 % as above
    assert -np.mean(r.mesh_force[tail]) == pytest.approx(coast_force, rel=5e-3)


def _energy_residual(run, model) -> tuple[float, float]:
    """max |work in - (dE + dissipated)| on the gear side, and the energy dissipated."""
    X, V, t = run.dofs[:, GEAR_SIDE], run.velocities[:, GEAR_SIDE], run.t
    fd, fc = np.maximum(run.mesh_force, 0.0), np.maximum(-run.mesh_force, 0.0)
    h, hc = model.mesh_vector[GEAR_SIDE], model.geometry.coast_mesh_vector[GEAR_SIDE]
    # generalized mesh force on the DOFs: -F_drive h - F_coast h_c
    power = np.sum(-(fd[:, None] * h + fc[:, None] * hc) * V, axis=1)
    power -= run.torque_nm * run.velocities[:, TL]
    ix = np.ix_(GEAR_SIDE, GEAR_SIDE)
    energy = (0.5 * np.einsum("ni,ij,nj->n", V, model.M[ix], V)
              + 0.5 * np.einsum("ni,ij,nj->n", X, model.Ks[ix], X))
    lost = cumulative_trapezoid(np.einsum("ni,ij,nj->n", V, model.Cs[ix], V), t, initial=0.0)
    work = cumulative_trapezoid(power, t, initial=0.0)
    return float(np.max(np.abs(work - (energy - energy[0]) - lost))), float(lost[-1])


def test_energy_balance_through_the_impact(seed, reversal):
    model = hm.linear_model(seed.replace(load=dataclasses.replace(seed.load,
                                                                  load_torque=500.0)))
    coarse, lost = _energy_residual(reversal, model)
    fine_run = simulate_load_change(seed, 1000.0, REVERSAL, backlash_um=BACKLASH_UM,
                                    settle_time_s=0.05, time_step_s=reversal.time_step / 4)
    fine, _ = _energy_residual(fine_run, model)
    # the balance closes to far below the dissipated energy (a factor 2 in any damper or a
    # lost impulse would show as tens of % of it) ...
    assert coarse < 0.01 * lost
    # ... and the residual is the integration's: second order, 16x smaller at dt/4 (> 8x)
    assert fine < coarse / 8.0


def test_profiles_are_checked(seed):
    with pytest.raises(HypoidInputError, match="backlash_um"):
        simulate_load_change(seed, 1000.0, REVERSAL)
    with pytest.raises(HypoidInputError, match="T_L > 0"):
        simulate_load_change(seed, 1000.0, TorqueProfile((0.0,), (-100.0,)), backlash_um=50.0)
    with pytest.raises(HypoidInputError, match="increasing"):
        TorqueProfile((0.1, 0.05), (1.0, 2.0))
    ramp = TorqueProfile.ramp(100.0, 300.0, 0.2, t_start=0.1)
    t = np.array([0.0, 0.1, 0.15, 0.3, 0.5])
    np.testing.assert_allclose([ramp.torque(x) for x in t], ramp.torque_array(t))
    np.testing.assert_allclose(ramp.torque_array(t), [100.0, 100.0, 150.0, 300.0, 300.0])


def test_load_command_reports_the_clunk_and_records_it(tmp_path):
    from click.testing import CliRunner

    from hypoid_mbs.cli.main import main
    from hypoid_mbs.outputs.recording.load_change import LOAD_ENTITY
    from hypoid_mbs.outputs.review import read_entities

    r = CliRunner().invoke(main, ["load", "seed", "--kind", "reversal", "--settle", "0.03",
                                  "--record-dir", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "backlash 100 µm assumed" in r.output and "impact on the coast flank" in r.output
    (path,) = tmp_path.glob("*.rrd")
    torque = read_entities(path, {LOAD_ENTITY})[LOAD_ENTITY].scalars()
    # the recorded load is the preset's: T/4 -> -T/4 of the seed's 2000 N m
    assert torque[0] == pytest.approx(500.0) and torque[-1] == pytest.approx(-500.0)
    bad = CliRunner().invoke(main, ["load", "seed", "--profile", "0.1:5,0.05:3"])
    assert bad.exit_code == 2 and "increasing" in bad.output
