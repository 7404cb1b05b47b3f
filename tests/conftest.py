"""Shared fixtures: the seed scenarios and their models (built once per session)."""

from __future__ import annotations

import os
import tomllib
from pathlib import Path

import pytest
from hypothesis import settings

import hypoid_mbs as hm

REPO = Path(__file__).resolve().parents[1]

# CI draws the same examples on every run (a red CI is then reproducible); a developer's run
# keeps hypothesis' random search. `HYPOTHESIS_PROFILE=thorough pytest` is the larger run.
settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None)
settings.register_profile("thorough", deadline=None, max_examples=2000)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci" if os.environ.get("CI") else "dev"))


@pytest.fixture(autouse=True)
def _logs_in_tmp(tmp_path, monkeypatch):
    """Commands write recordings, plots and tables under $HYPOID_MBS_LOGS: keep the repo's
    logs/ clean during tests."""
    monkeypatch.setenv("HYPOID_MBS_LOGS", str(tmp_path / "logs"))


@pytest.fixture(scope="session")
def seed():
    return hm.load_scenario("seed")


@pytest.fixture(scope="session")
def seed_table():
    return hm.load_scenario("seed_table")


@pytest.fixture(scope="session")
def seed_model(seed):
    return hm.linear_model(seed)


@pytest.fixture(scope="session")
def seed_modal(seed_model):
    return hm.modal_analysis(seed_model)


@pytest.fixture()
def seed_raw():
    """The seed scenario as a mutable dict, for building bad inputs."""
    return tomllib.loads((REPO / "scenarios" / "seed.toml").read_text())


@pytest.fixture(scope="session")
def final_drive_recording(tmp_path_factory):
    """The ``sixdof`` recording of final_drive on a coarse grid (the recording, not the
    physics, is under test where it is used), and what it was written from: (path, scenario,
    model, curve, the 10-DOF curve)."""
    import numpy as np

    from hypoid_mbs.model.six_dof_model import six_dof_model
    from hypoid_mbs.outputs.recording.six_dof import COMMAND, write_six_dof
    from hypoid_mbs.outputs.recording.target import RecordingTarget, recording_path
    from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve

    s = hm.load_scenario("final_drive")
    speeds = np.linspace(500.0, 12000.0, 120)
    model = six_dof_model(s)
    curve = six_dof_curve(s, speeds)
    ten = hm.dynamic_load_factor(s, speeds, bearings=False)
    folder = tmp_path_factory.mktemp("sixdof")
    summary = write_six_dof(s, model, curve, ten, report="report text",
                            target=RecordingTarget(directory=folder))
    return recording_path(s.name, COMMAND, summary.detail, folder), s, model, curve, ten
