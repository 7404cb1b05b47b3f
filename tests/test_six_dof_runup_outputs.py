"""The 14-DOF run-up's recording, read back with rerun's own reader, and ``hypoid-mbs run``:
the 14-DOF chain for a scenario with a layout, the seed's 10-DOF output unchanged."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

import hypoid_mbs as hm
from hypoid_mbs.model.six_dof_model import six_dof_model
from hypoid_mbs.outputs.recording.six_dof_runup import write_six_dof_runup
from hypoid_mbs.outputs.recording.target import RecordingTarget
from hypoid_mbs.outputs.review import read_entities, review
from hypoid_mbs.results.comparison import runup_comparison
from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve
from hypoid_mbs.solvers.multibody.six_dof_runup import simulate_six_dof_runup


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    s = hm.load_scenario("final_drive")
    model = six_dof_model(s)
    run = simulate_six_dof_runup(s, 1700.0, 1800.0, 0.05, lead_in_s=0.01)
    grid = np.union1d(np.linspace(1700.0, 1800.0, 50), run.kv_speeds_rpm)
    comparison = runup_comparison(model, run, six_dof_curve(s, grid, bearings=False))
    folder = tmp_path_factory.mktemp("sixrun")
    summary = write_six_dof_runup(s, model, run, comparison=comparison, report="text",
                                  target=RecordingTarget(directory=folder))
    (path,) = folder.rglob("*.rrd")
    return path, run, comparison, summary


def test_series_read_back_are_the_result_arrays(recorded):
    """Scalars are stored as float64: the arrays handed in come back exactly."""
    path, run, comparison, _ = recorded
    data = read_entities(path, {"kv/exudyn", "kv/analytic_plus_ramp_load", "bearing_force",
                                "misalignment/translation_um", "mesh_force"})
    assert np.array_equal(data["kv/exudyn"].scalars(), run.kv)
    assert np.array_equal(data["kv/analytic_plus_ramp_load"].scalars(), comparison.reference)
    assert np.array_equal(data["mesh_force"].scalars(), run.mesh_force)
    forces = np.column_stack([np.linalg.norm(f[:, :3], axis=1)
                              for f in run.bearing_forces.values()])
    assert np.array_equal(data["bearing_force"].matrix(), forces)
    assert np.array_equal(data["misalignment/translation_um"].matrix(),
                          1e6 * run.misalignment[:, :3])


def test_review_accepts_it(recorded):
    path, run, comparison, summary = recorded
    back = review(path)
    assert back == summary
    assert back.kv_exudyn == pytest.approx(float(np.max(run.kv)), rel=0, abs=0)
    assert back.ramp_load == comparison.ramp_load


def test_seed_run_prints_the_10dof_numbers(monkeypatch):
    """``run seed`` (no [layout]) stays the 10-DOF job: its Kv summary line is the 10-DOF
    analytic API's (computed here directly), and no 14-DOF text appears. The run-up is
    replaced by a stub failure so the test stays short: the analytic part is printed before."""
    from hypoid_mbs.cli import run as run_cli
    from hypoid_mbs.cli.kv import kv_results
    from hypoid_mbs.errors import SolverError

    def stop(*args, **kwargs):
        raise SolverError("stub: run-up skipped in this test")
    monkeypatch.setattr(run_cli, "main_job_runup", stop)
    out = CliRunner().invoke(run_cli.run, ["seed", "--no-record"])
    expected = kv_results(hm.load_scenario("seed")).summary
    assert expected in out.output
    assert "14-DOF" not in out.output


def test_run_final_drive_runs_the_14dof_chain(monkeypatch, tmp_path):
    """``run final_drive`` (a scenario with a layout): the 14-DOF report, Exudyn's 14-DOF
    run-up (shortened here) whose envelope peak is that of the API called directly with the
    same arguments (deterministic), the bearing and misalignment tables, and a recording
    review accepts."""
    from hypoid_mbs.cli import run as run_cli
    from hypoid_mbs.outputs.reports.multibody import sweep_report

    short = {"rpm_from": 1700.0, "rpm_to": 1800.0, "duration_s": 0.05}
    monkeypatch.setattr(run_cli, "MAIN_JOB_RUNUP", short)
    monkeypatch.chdir(tmp_path)
    out = CliRunner().invoke(run_cli.run, ["final_drive", "--record-dir", str(tmp_path)])
    assert out.exit_code == 0, out.output
    text = out.output
    for part in ("Bearings: static load", "whirl", "Misalignment at the mesh",
                 "bearing forces over the ramp", "largest deviation of the envelope"):
        assert part in text
    run = simulate_six_dof_runup(hm.load_scenario("final_drive"), *short.values())
    peak_line = sweep_report(run).splitlines()[1]
    assert peak_line in text
    for name in run.bearing_forces:
        assert name in text
    (path,) = tmp_path.rglob("*.rrd")
    assert review(path).kv_exudyn == pytest.approx(run.peak_kv, rel=1e-12)


def test_the_members_move_as_the_run_says(recorded):
    """The 3D poses are Exudyn's own displacements at the sampled instants times the stated
    scale (the translation part, built from the member frames here, not from the recording
    code's scatter matrix), and each bearing's arrow is its recorded force on the housing
    turned into global components; rerun stores 3D data as float32: 1e-6 of the largest."""
    from test_member_poses import DOFS, _rows, translations

    from hypoid_mbs.outputs.recording.member_poses import ROOT, force_entity, pose_scale
    from hypoid_mbs.outputs.recording.six_dof import arrow_scale_n_per_mm, static_force_vectors

    path, run, _, summary = recorded
    model = six_dof_model(hm.load_scenario("final_drive"))
    # the run's samples at the instants the poses were recorded at (read back, not re-chosen)
    body = f"{ROOT}/pinion/body"
    at = read_entities(path, {body}, "Transform3D:translation")[body].seconds()
    rows = np.abs(run.t[None, :] - at[:, None]).argmin(axis=1)  # sim_time is stored in ns
    assert 100 < rows.size < run.t.size and np.allclose(run.t[rows], at, rtol=0, atol=1e-9)
    moved = np.asarray(run.dofs)[rows]
    k = pose_scale(model, moved)
    assert any(f"displaced x{k:g}" in note for note in summary.notes)
    geo = model.geometry
    for member, (x, _, _) in DOFS.items():
        u = translations(moved, getattr(geo, member), x)
        t = _rows(path, f"{ROOT}/{member}/body", "Transform3D:translation")
        np.testing.assert_allclose(t, k * u, rtol=0, atol=1e-6 * np.abs(k * u).max())
    largest = max(float(np.linalg.norm(f)) for f in static_force_vectors(model).values())
    m_per_n = 1e-3 / arrow_scale_n_per_mm(model, largest)
    for member in ("pinion", "gear"):
        frame = getattr(geo, member)
        r = np.column_stack([frame.tangential, frame.radial, frame.axis])
        for b in model.bearings[member]:
            arrow = _rows(path, force_entity(b.name), "Arrows3D:vectors")
            want = m_per_n * run.bearing_forces[b.name][rows, :3] @ r.T
            np.testing.assert_allclose(arrow, want, rtol=0, atol=1e-6 * np.abs(want).max())
