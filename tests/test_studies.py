"""Study files, the batch runner on a real Dask LocalCluster, resumption, Parquet rows."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hypoid_mbs.errors import ScenarioError
from hypoid_mbs.studies.dataset import read_results
from hypoid_mbs.studies.runner import run_study
from hypoid_mbs.studies.study_file import load_study, study_from_dict

REPO = Path(__file__).resolve().parents[1]

SMALL = {
    "name": "small",
    "base_scenario": "seed",
    "design": {"method": "monte_carlo", "samples": 24, "seed": 7},
    "solver": {"name": "analytic", "from_rpm": 500.0, "to_rpm": 9000.0, "points": 60},
    "outputs": {"names": ["max_kv", "mode_frequency_hz[0]"], "peaks": 1},
    "parameters": [
        {"key": "stiffness.mean_mesh_stiffness_n_per_m", "distribution": "uniform",
         "low": 2.0e8, "high": 3.0e8},
        # ratios >= 1 are refused by the scenario schema: those variants are rows too
        {"key": "damping.mesh_damping_ratio", "distribution": "uniform", "low": 0.02,
         "high": 1.6},
    ],
}


def test_example_study_file_loads():
    s = load_study(REPO / "scenarios" / "seed_study.toml")
    assert s.method == "lhs" and s.samples > 0 and s.base.name == "seed"
    assert len(s.parameters[1].targets) == 3  # a whole vector key sets x, y and z


@pytest.mark.parametrize("path, value, field", [
    (("design", "method"), "grid", "design.method"),
    (("design", "samples"), 0, "design.samples"),
    (("solver", "name"), "exudyn", "solver.name"),
    (("outputs", "names"), ["max_kv", "kv_max"], "outputs.names"),
])
def test_bad_study_keys_are_named(path, value, field):
    raw = _copy(SMALL)
    raw[path[0]][path[1]] = value
    with pytest.raises(ScenarioError) as exc:
        study_from_dict(raw)
    assert exc.value.field == field


def _copy(d):
    import copy
    return copy.deepcopy(d)


def test_unknown_parameter_key_is_named():
    raw = _copy(SMALL)
    raw["parameters"][0]["key"] = "stiffness.mesh_stiffness"
    with pytest.raises(ScenarioError, match="mesh_stiffness"):
        study_from_dict(raw)


def test_serial_rows_inputs_refusals_and_physics(tmp_path):
    s = study_from_dict(_copy(SMALL))
    run = run_study(s, tmp_path, scheduler="serial", batch_size=5)
    t = read_results(run.path).to_pandas()
    assert list(t["variant"]) == list(range(24))
    refused = t["damping.mesh_damping_ratio"] >= 1.0
    assert refused.any() and (~refused).any()
    # counted where each batch ran, before its part was encoded: the file's rows agree
    assert run.computed == 24 and run.failed == refused.sum()
    assert (t.loc[refused, "status"] == "input refused").all()
    assert t.loc[refused, "message"].str.contains("mesh_damping_ratio").all()
    assert t.loc[refused, "max_kv"].isna().all()
    assert (t.loc[~refused, "status"] == "ok").all()
    # an independent check of one row: the first mode of that variant's scenario
    from hypoid_mbs.model.linear_model import linear_model
    from hypoid_mbs.model.modal import modal_analysis
    from hypoid_mbs.studies.inputs import set_inputs
    row = t[~refused].iloc[0]
    scen = set_inputs(s.base, {s.parameters[0].targets[0]: row[s.parameters[0].key],
                               s.parameters[1].targets[0]: row[s.parameters[1].key]})
    f0 = modal_analysis(linear_model(scen)).elastic[0].frequency_hz
    assert row["mode_frequency_hz[0]"] == pytest.approx(f0, rel=1e-12)  # eigh round-off
    assert set(t["version"]) == {t["version"][0]} and t["version"][0] != ""
    assert t["seed"].nunique() == 24


class _Interrupt(Exception):
    pass


def test_dask_interrupted_rerun_equals_serial(tmp_path):
    """A LocalCluster of 2 worker processes (loopback), interrupted half way (3 of 6 batches),
    rerun against the same scheduler address: exactly the rows of a serial run."""
    from dask.distributed import LocalCluster

    s = study_from_dict(_copy(SMALL))
    serial = run_study(s, tmp_path / "serial", scheduler="serial", batch_size=4)
    seen = []

    def interrupt(progress):
        seen.append(progress.done)
        if len(seen) == 3:
            raise _Interrupt

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        with pytest.raises(_Interrupt):
            run_study(s, tmp_path / "dask", scheduler=cluster.scheduler_address,
                      batch_size=4, on_batch=interrupt)
        partial = read_results(tmp_path / "dask" / "small" / "results.parquet")
        assert partial.num_rows == 12
        rerun = run_study(s, tmp_path / "dask", scheduler=cluster.scheduler_address,
                          batch_size=4)
    assert rerun.skipped == 12 and rerun.computed == 12
    a = read_results(serial.path).to_pandas()
    b = read_results(rerun.path).to_pandas()
    import pandas.testing as pdt
    pdt.assert_frame_equal(a, b, check_exact=True)


@pytest.mark.parametrize("total", [1, 63, 64, 256, 1000, 1024, 2048, 4095, 4096, 100_000])
def test_default_batches_are_few_but_enough(total):
    """The default batch size: at least 16 batches where batches of 64 allow it (work for
    every worker of a small cluster until the end), stacks of 64 to 256 (the client's and the
    scheduler's cost is per task; a stack's memory grows with it), 256 for a study of 16
    such batches or more, and the batches cover the study's variants once, in order."""
    from hypoid_mbs.studies.runner import _batches, default_batch_size

    size = default_batch_size(total)
    batches = _batches(total, set(), size)
    assert 64 <= size <= 256
    assert len(batches) >= min(16, math.ceil(total / 64))
    assert size == 256 or total < 16 * 256
    assert [i for b in batches for i in b] == list(range(total))


def test_changed_study_moves_old_rows_aside(tmp_path):
    s = study_from_dict(_copy(SMALL))
    run_study(s, tmp_path, scheduler="serial")
    raw = _copy(SMALL)
    raw["design"]["seed"] = 8
    s2 = study_from_dict(raw)
    run = run_study(s2, tmp_path, scheduler="serial")
    assert run.note and "moved" in run.note and run.computed == 24
    assert set(read_results(run.path).column("study_digest").to_pylist()) == {s2.digest}


def test_variant_values_do_not_depend_on_batches(tmp_path):
    s = study_from_dict(_copy(SMALL))
    a = read_results(run_study(s, tmp_path / "a", scheduler="serial", batch_size=1).path)
    b = read_results(run_study(s, tmp_path / "b", scheduler="serial", batch_size=24).path)
    assert a.equals(b) or all(
        (x == y) or (isinstance(x, float) and math.isnan(x) and math.isnan(y))
        for ca, cb in zip(a.columns, b.columns, strict=True)
        for x, y in zip(ca.to_pylist(), cb.to_pylist(), strict=True))
    assert np.all(np.diff(a.column("variant").to_numpy()) == 1)


def test_cli_study_serial_and_clear_errors(tmp_path):
    from click.testing import CliRunner

    from hypoid_mbs.cli.main import main

    study = tmp_path / "s.toml"
    study.write_text((REPO / "scenarios" / "seed_study.toml").read_text()
                     .replace("samples = 256", "samples = 6").replace("points = 1000",
                                                                      "points = 50"))
    res = CliRunner().invoke(main, ["study", str(study), "--scheduler", "serial"])
    assert res.exit_code == 0, res.output
    assert "6 computed" in res.output
    assert read_results(tmp_path / "logs" / "seed_study" / "results.parquet").num_rows == 6
    bad = tmp_path / "bad.toml"
    bad.write_text(study.read_text().replace('method = "lhs"', 'method = "grid"'))
    res = CliRunner().invoke(main, ["study", str(bad)])
    assert res.exit_code == 2 and "design.method" in res.output and "Traceback" not in res.output


def test_a_failed_solve_is_a_row(tmp_path, monkeypatch):
    """The stacked solve fails for the batch; each variant is then solved alone, and the one
    whose solve fails (here: forced for a mesh stiffness above 2.8e8 N/m) becomes a
    'solver error' row with the message while the others are ok."""
    import hypoid_mbs.studies.batch_kv as batch
    import hypoid_mbs.studies.variants as variants

    def broken(*_a, **_k):
        raise ArithmeticError("stacked solve failed")

    real = variants._outputs

    def sometimes(study, scenario, seed=0):
        if scenario.stiffness.mesh_mean > 2.8e8:
            raise np.linalg.LinAlgError("singular matrix")
        return real(study, scenario, seed)

    monkeypatch.setattr(batch, "batch_kv", broken)
    monkeypatch.setattr(variants, "_outputs", sometimes)
    s = study_from_dict(_copy(SMALL))
    run = run_study(s, tmp_path, scheduler="serial", batch_size=6)
    t = read_results(run.path).to_pandas()
    assert len(t) == 24
    failed = t["status"] == "solver error"
    assert run.failed == (t["status"] != "ok").sum()
    expected = (t["stiffness.mean_mesh_stiffness_n_per_m"] > 2.8e8) & (
        t["damping.mesh_damping_ratio"] < 1.0)
    assert failed.any() and (failed == expected).all()
    assert t.loc[failed, "message"].str.contains("LinAlgError: singular matrix").all()
    assert t.loc[failed, "max_kv"].isna().all()


def test_tolerance_study_draws_pitch_deviations_per_variant(tmp_path):
    """[tolerance]: each variant draws ISO 17485 deviations from its own seed; Kv over the
    hunting cycle exceeds the error-free Kv of the same drive, and differs between draws."""
    from hypoid_mbs.studies.tolerance import pitch_error_kv, variant_scenario

    raw = {"name": "tol", "base_scenario": "seed_table",
           "design": {"method": "monte_carlo", "samples": 3, "seed": 4},
           "solver": {"from_rpm": 2000.0, "to_rpm": 4500.0, "points": 3},
           "outputs": {"names": ["max_kv"]},
           "tolerance": {"grade": 8},
           "parameters": [{"key": "damping.mesh_damping_ratio", "distribution": "uniform",
                           "low": 0.049, "high": 0.051}]}
    s = study_from_dict(raw)
    t = read_results(run_study(s, tmp_path, scheduler="serial").path).to_pandas()
    assert (t["status"] == "ok").all()
    assert t["max_kv"].nunique() == 3
    free, _ = pitch_error_kv(variant_scenario(s.base, 8, None, 3, 16),
                             np.linspace(2000.0, 4500.0, 3))
    assert (t["max_kv"] > free.max()).all()
    raw["outputs"]["names"] = ["min_fn_n"]
    with pytest.raises(ScenarioError, match="with \\[tolerance\\]"):
        study_from_dict(raw)


def test_exudyn_runup_study(tmp_path):
    """solver = exudyn_runup: each variant's Kv envelope from a short Exudyn run-up; its
    maximum over 1500-2500 rpm lies within 3 % of the analytic steady Kv maximum of the same
    variant (the ramp's inertia load and the moving resonance make up the rest)."""
    import hypoid_mbs as hm
    from hypoid_mbs.studies.inputs import set_inputs

    raw = {"name": "runup", "base_scenario": "seed",
           "design": {"method": "lhs", "samples": 2, "seed": 1},
           "solver": {"name": "exudyn_runup", "from_rpm": 1500.0, "to_rpm": 2500.0,
                      "duration_s": 0.1},
           "outputs": {"names": ["max_kv", "speed_of_max_kv_rpm", "min_fn_n"], "peaks": 1},
           "parameters": [{"key": "damping.support_damping_ratio", "distribution": "uniform",
                           "low": 0.015, "high": 0.03}]}
    s = study_from_dict(raw)
    t = read_results(run_study(s, tmp_path, scheduler="serial").path).to_pandas()
    assert (t["status"] == "ok").all(), t["message"].tolist()
    for _, row in t.iterrows():
        scen = set_inputs(s.base, {s.parameters[0].targets[0]:
                                   row["damping.support_damping_ratio"]})
        analytic = hm.dynamic_load_factor(scen, np.linspace(1500, 2500, 400)).max_kv
        assert row["max_kv"] == pytest.approx(analytic, rel=0.03)
        assert row["peak1_kv"] <= row["max_kv"] and 0 < row["min_fn_n"]
    raw["outputs"]["names"] = ["bearing_factor_gear"]
    with pytest.raises(ScenarioError, match="with solver exudyn_runup"):
        study_from_dict(raw)


def test_hill_study_rows_are_the_hill_curve(tmp_path):
    from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
    from hypoid_mbs.solvers.analytic.harmonic_balance import lti_comparison

    raw = {"name": "hill", "base_scenario": "seed_table",
           "design": {"method": "monte_carlo", "samples": 1, "seed": 1},
           "solver": {"name": "hill", "from_rpm": 2000.0, "to_rpm": 2400.0, "points": 3},
           "outputs": {"names": ["max_kv", "min_fn_n"]},
           "parameters": [{"key": "damping.mesh_damping_ratio", "distribution": "uniform",
                           "low": 0.04, "high": 0.06}]}
    s = study_from_dict(raw)
    row = read_results(run_study(s, tmp_path, scheduler="serial").path).to_pandas().iloc[0]
    assert row["status"] == "ok", row["message"]
    from hypoid_mbs.studies.inputs import set_inputs
    scen = set_inputs(s.base, {s.parameters[0].targets[0]: row["damping.mesh_damping_ratio"]})
    mesh = tooth_pair_mesh(scen)
    c = lti_comparison(scen, np.linspace(2000.0, 2400.0, 3), excitation=mesh)
    assert row["max_kv"] == c.kv_hill.max()
    assert row["min_fn_n"] == pytest.approx(c.min_force_hill.min() * mesh.static_mesh_force)
