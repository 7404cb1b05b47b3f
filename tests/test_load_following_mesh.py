"""Exudyn with a mesh that follows the load (LTCA tables read at the mesh's cycle-mean torque
each step), checked against independent results:

- a torque-independent table (the scenario's LTE and k_bar at every torque) reproduces the
  fixed mesh bit for bit (the same arithmetic runs in the same order: the coefficients are
  rebound to the same floats), steady, through a ramp and through a reversal;
- a slow torque ramp with a load-dependent table follows the analytic Kv of the linear model
  rebuilt at each cycle's torque (its k_bar, c and LTE from the same tables, through
  ``mesh_at_torque``) within 1 %;
- the torque the tables were read at is the running one-cycle mean of the mesh torque
  lambda_g Fn of the recorded samples (replayed here with numpy from the run's output);
- the per-step PCHIP evaluation equals ``TorqueTables.excitation`` (scipy's PCHIP);
- through a backlash impact the energy balance of the gear side holds as with the fixed mesh.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_load_change import BACKLASH_UM, REVERSAL, _energy_residual

import hypoid_mbs as hm
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.excitation import mesh_excitation
from hypoid_mbs.mesh.load_dependence import TorqueTables, mesh_at_torque
from hypoid_mbs.solvers.multibody.drive import TorqueProfile
from hypoid_mbs.solvers.multibody.load_following_mesh import MeshLoadTable
from hypoid_mbs.solvers.multibody.simulate import simulate_load_change

SPEED = 2209.0  # near the gear-bearing resonance (2240 rpm): Kv is sensitive to k_bar there
RAMP = TorqueProfile.ramp(1000.0, 3000.0, 0.5, t_start=0.05)
LOADED_TORQUES, LOADED_LTE, LOADED_STIFFNESS = [1000.0, 2000.0, 3000.0], [1.6, 1.0, 0.6], [
    0.93, 1.0, 1.05]


def _tables(seed, torques, lte_factors, stiffness_factors) -> TorqueTables:
    ex = mesh_excitation(seed)
    phase = np.exp(0.3j * (np.asarray(lte_factors) - 1.0))  # the LTE's phase moves too
    return TorqueTables(
        torques_nm=np.asarray(torques, float),
        coefficients=np.array([ex.coefficients * f * p
                               for f, p in zip(lte_factors, phase, strict=True)]),
        mean_stiffness=ex.mean_stiffness * np.asarray(stiffness_factors, float),
        sources=tuple(f"synthetic LTCA at {t:g} N m" for t in torques))


@pytest.fixture(scope="module")
def flat(seed):
    """The scenario's own mesh at every torque, drive and coast."""
    return _tables(seed, [-1000.0, -250.0, 250.0, 1500.0, 4000.0], [1.0] * 5, [1.0] * 5)


@pytest.fixture(scope="module")
def loaded(seed):
    """k_bar -7 % / +5 % and the LTE +60 % / -40 % (and its phase) at 1000 / 3000 N m.

    A larger k_bar change (-15 % / +10 %) moves the gear-bearing mode (410 Hz) across the
    mesh frequency at SPEED during the ramp: the response then lags its steady value by an
    amount proportional to the ramp rate (1.1 % at 1400 N m with the 0.5-s ramp, 0.5 % with
    a 1-s ramp), a resonance passage the quasi-static map does not describe; this table
    keeps the 0.5-s ramp slow against it."""
    return _tables(seed, LOADED_TORQUES, LOADED_LTE, LOADED_STIFFNESS)


@pytest.fixture(scope="module")
def flat_geometry(seed, flat):
    """``flat`` with the geometry's own mesh point and normals (n on drive rows, n_c on coast
    rows) in every table: the mesh vectors are rebuilt from them each step by the same
    function from the same floats."""
    geo = hm.hypoid_geometry(seed)
    lines = [geo.coast_line_of_action if t < 0 else geo.line_of_action for t in flat.torques_nm]
    return dataclasses.replace(flat, mesh_points=np.tile(geo.mean_point, (len(lines), 1)),
                               lines_of_action=np.array(lines))


@pytest.mark.parametrize("table", ["flat", "flat_geometry"])
@pytest.mark.parametrize(("profile", "backlash_um"), [
    (TorqueProfile((0.0,), (1500.0,)), None),
    (TorqueProfile.ramp(1000.0, 2000.0, 0.04, t_start=0.01), None),
    (REVERSAL, BACKLASH_UM)],  # the two-flank connector, Newton to its tolerance
    ids=["steady", "ramp", "reversal"])
def test_torque_independent_table_is_the_fixed_mesh(seed, request, table, profile,
                                                    backlash_um):
    flat = request.getfixturevalue(table)
    fixed = simulate_load_change(seed, SPEED, profile, settle_time_s=0.02,
                                 backlash_um=backlash_um)
    follow = simulate_load_change(seed, SPEED, profile, settle_time_s=0.02, mesh="tables",
                                  tables=flat, backlash_um=backlash_um)
    # bit-identical states: the per-call code and its floats are the fixed mesh's
    assert np.array_equal(follow.dofs, fixed.dofs)
    assert np.array_equal(follow.velocities, fixed.velocities)
    # Fn re-evaluated from the recorded per-step coefficients (numpy's exp instead of the
    # Fourier series routine): round-off, 1e-9 of the peak force
    np.testing.assert_allclose(follow.mesh_force, fixed.mesh_force,
                               atol=1e-9 * np.max(np.abs(fixed.mesh_force)))
    np.testing.assert_array_equal(follow.kv, fixed.kv) if fixed.kv.size else None
    assert np.all(follow.mesh_mean_stiffness == mesh_excitation(seed).mean_stiffness)
    assert fixed.mesh_table_torque_nm is None


@pytest.fixture(scope="module")
def ramp_run(seed, loaded):
    return simulate_load_change(seed, SPEED, RAMP, settle_time_s=0.0, mesh="tables",
                                tables=loaded)


def test_slow_ramp_follows_the_map_at_each_torque(seed, loaded, ramp_run):
    r = ramp_run
    # away from the ramp's kinks by 5 time constants of the speed loop (f_c = 12 Hz), as in
    # test_load_change; every 4th cycle (the analytic model is rebuilt for each)
    keep = np.flatnonzero((r.cycle_times_s > 0.15) & (r.cycle_times_s < 0.5))[::4]
    assert keep.size > 25 and np.ptp(r.cycle_torques_nm[keep]) > 1300.0
    expected = []
    for j in keep:
        torque, speed = r.cycle_torques_nm[j], r.cycle_speeds_rpm[j]
        s, exc = mesh_at_torque(seed, torque, "tables", loaded)
        expected.append(hm.dynamic_load_factor(s, [speed], excitation=exc,
                                               bearings=False).kv[0])
    expected = np.array(expected)
    # the table moves the analytic Kv by far more than the tolerance over the ramp: a mesh
    # that did not follow the load would fail
    fixed = hm.dynamic_load_factor(seed, [SPEED], bearings=False)
    lam = hm.linear_model(seed).geometry.lambda_g
    frozen = 1.0 + (fixed.kv[0] - 1.0) * fixed.static_mesh_force * lam / r.cycle_torques_nm[keep]
    assert np.max(np.abs(frozen / expected - 1.0)) > 0.02
    # 1 %: the tolerance of the steady Exudyn-analytic cross-checks (trapezoidal warping
    # 0.08 % at 64 steps per period, the ramp's quasi-static lag and the table read half a
    # mesh cycle late, 0.3 % of the torque)
    np.testing.assert_allclose(r.kv[keep], expected, rtol=0.01)


def test_the_tables_are_read_at_the_cycle_mean_mesh_torque(seed, loaded, ramp_run):
    r = ramp_run
    lam = hm.linear_model(seed).geometry.lambda_g
    n = round(1.0 / (seed.gear_set.teeth_pinion * SPEED / 60.0 * r.time_step))
    # causal mean of the last n samples of lambda_g Fn (drive flank only here), the n
    # samples before t = 0 at the start torque; sample j ran with the mean up to j - 1
    padded = np.concatenate([np.full(n, RAMP.initial), lam * r.mesh_force])
    cumulative = np.concatenate([[0.0], np.cumsum(padded)])
    mean = (cumulative[n + 1:] - cumulative[1:-n]) / n
    # held within the tabulated 1000..3000 N m (the run starts at its lower end)
    replay = np.clip(np.concatenate([[RAMP.initial], mean[:-1]]), 1000.0, 3000.0)
    # to the round-off of a cumulative sum over 10^5 samples of 10^3 N m
    np.testing.assert_allclose(r.mesh_table_torque_nm, replay, rtol=0, atol=1e-6)
    # and the table's k_bar there (scipy's PCHIP of the tables)
    loaded_k = [loaded.excitation(float(q)).mean_stiffness
                for q in r.mesh_table_torque_nm[::2000]]
    np.testing.assert_allclose(r.mesh_mean_stiffness[::2000], loaded_k, rtol=1e-12)


def test_per_step_pchip_equals_scipy(loaded):
    table = MeshLoadTable.from_tables(loaded, 1000.0, 3000.0)
    h = table.harmonics
    for torque in np.linspace(1000.0, 3000.0, 37):
        row = np.array(table.at(torque))
        ex = loaded.excitation(torque)
        np.testing.assert_allclose(row[:h] + 1j * row[h:2 * h], ex.coefficients,
                                   rtol=1e-12, atol=1e-22)
        assert row[2 * h] == pytest.approx(ex.mean_stiffness, rel=1e-13)
    # held at the ends of the checked interval
    assert table.at(5000.0) == table.at(3000.0) and table.at(0.0) == table.at(1000.0)


def test_per_step_pchip_interpolates_each_flank_on_its_own(seed):
    """With coast rows, each flank's cubic is the tables' own for that flank (a drive row's
    slopes never see a coast row); across the float band the innermost row of the flank of
    the torque's sign is held."""
    tables = _tables(seed, [-1500.0, -800.0, -200.0, 300.0, 900.0, 2500.0],
                     [1.3, 1.2, 1.1, 1.0, 0.8, 0.7], [0.7, 0.8, 0.85, 0.95, 1.0, 1.05])
    table = MeshLoadTable.from_tables(tables, -1500.0, 2500.0)
    h = table.harmonics
    for torque in [*np.linspace(-1500.0, -200.0, 23), *np.linspace(300.0, 2500.0, 23)]:
        row = np.array(table.at(torque))
        ex = tables.excitation(torque)
        np.testing.assert_allclose(row[:h] + 1j * row[h:2 * h], ex.coefficients,
                                   rtol=1e-12, atol=1e-22)
        assert row[2 * h] == pytest.approx(ex.mean_stiffness, rel=1e-13)
    assert table.at(-50.0) == table.at(-200.0) and table.at(150.0) == table.at(300.0)


def test_energy_balance_through_the_impact_with_the_table_mesh(seed):
    # coast rows below zero: the coast flank's k_bar 20 % lower, its LTE 10 % larger
    tables = _tables(seed, [-800.0, -200.0, 200.0, 800.0], [1.1, 1.1, 1.0, 0.9],
                     [0.8, 0.8, 0.95, 1.05])
    run = simulate_load_change(seed, 1000.0, REVERSAL, backlash_um=BACKLASH_UM,
                               settle_time_s=0.05, mesh="tables", tables=tables)
    assert run.complete and run.impacts
    # the coast flank's stiffness was in use after the reversal
    assert run.mesh_mean_stiffness[-1] == pytest.approx(
        tables.excitation(run.mesh_table_torque_nm[-1]).mean_stiffness, rel=1e-12)
    assert run.mesh_table_torque_nm[-1] == pytest.approx(-500.0, rel=5e-3)
    model = hm.linear_model(seed.replace(load=dataclasses.replace(seed.load,
                                                                  load_torque=500.0)))
    residual, lost = _energy_residual(run, model)
    # as for the fixed mesh (test_load_change): far below the dissipated energy ...
    assert residual < 0.01 * lost
    # ... and the integration's own residual, second order although the coefficients are
    # set from the previous step: 4x smaller at dt/2 (a first-order lag error would give 2x)
    fine = simulate_load_change(seed, 1000.0, REVERSAL, backlash_um=BACKLASH_UM,
                                settle_time_s=0.05, mesh="tables", tables=tables,
                                time_step_s=run.time_step / 2)
    assert _energy_residual(fine, model)[0] < residual / 3.0


def test_table_mesh_refusals(seed, loaded):
    with pytest.raises(HypoidInputError, match="coast rows"):
        simulate_load_change(seed, 1000.0, TorqueProfile.ramp(1500.0, -500.0, 0.02),
                             backlash_um=BACKLASH_UM, mesh="tables", tables=loaded)
    with pytest.raises(HypoidInputError, match="tabulated"):
        simulate_load_change(seed, 1000.0, TorqueProfile.ramp(1500.0, 3500.0, 0.02),
                             mesh="tables", tables=loaded)
    with pytest.raises(HypoidInputError, match="tables"):
        simulate_load_change(seed, 1000.0, RAMP, mesh="tables")
    with pytest.raises(HypoidInputError, match="mesh"):
        simulate_load_change(seed, 1000.0, RAMP, mesh="tooth_pairs")


def _csv(path, amplitudes_um, stiffness):
    """An LTCA-style table: LTE over one mesh cycle (3 harmonics) and its mesh stiffness."""
    phase = np.linspace(0.0, 360.0, 48, endpoint=False)
    lte = sum(a * np.cos((n + 1) * np.radians(phase) + 0.3 * n)
              for n, a in enumerate(amplitudes_um))
    rows = [f"{p:.6f},{v:.9f},{stiffness:.6e}" for p, v in zip(phase, lte, strict=True)]
    path.write_text("\n".join(["phase_deg,lte_um,stiffness_n_per_m", *rows]) + "\n")
    return f"{path}"


def test_load_command_follows_tables_and_records_k_bar(seed, tmp_path):
    from click.testing import CliRunner

    from hypoid_mbs.cli.main import main
    from hypoid_mbs.mesh.load_dependence import torque_tables
    from hypoid_mbs.outputs.recording.load_change import (
        MESH_STIFFNESS_ENTITY,
        MESH_TORQUE_ENTITY,
    )
    from hypoid_mbs.outputs.review import read_entities

    low = _csv(tmp_path / "low.csv", [1.5, 0.5, 0.2], 2.2e8)
    high = _csv(tmp_path / "high.csv", [2.5, 0.7, 0.3], 2.7e8)
    table_args = ["--mesh", "tables", "--table", f"500={low}", "--table", f"3000={high}"]
    r = CliRunner().invoke(main, ["load", "seed", "--profile", "0.0:1000,0.02:2500",
                                  "--settle", "0.01", *table_args,
                                  "--record-dir", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "mesh followed the LTCA tables at 500..3000 N m" in r.output
    (path,) = tmp_path.glob("*.rrd")
    got = read_entities(path, {MESH_TORQUE_ENTITY, MESH_STIFFNESS_ENTITY})
    torque, k = got[MESH_TORQUE_ENTITY].scalars(), got[MESH_STIFFNESS_ENTITY].scalars()
    assert torque[0] == pytest.approx(1000.0) and torque[-1] == pytest.approx(2500.0, rel=0.01)
    tables = torque_tables({500.0: low, 3000.0: high}, seed.gear_set.teeth_pinion,
                           seed.stiffness.mesh_mean)
    # the recorded k_bar is the tables' (scipy PCHIP) at the recorded torque
    for j in (0, len(k) // 2, -1):
        assert k[j] == pytest.approx(tables.excitation(float(torque[j])).mean_stiffness,
                                     rel=1e-9)
    bad = CliRunner().invoke(main, ["load", "seed", "--kind", "reversal", *table_args])
    assert bad.exit_code == 2 and "coast rows" in bad.output
