"""The scenarios and studies a user is told to run are installed with the package (package
data) and load by name; ``.ci/run`` also loads each of them from the built wheel in a fresh
environment."""

from __future__ import annotations

import fnmatch
import re
import tomllib
from pathlib import Path

import hypoid_mbs as hm
from hypoid_mbs.parameters.scenario import BUILTIN

REPO = Path(__file__).resolve().parents[1]


def _package_data_globs(package: str) -> list[str]:
    with (REPO / "pyproject.toml").open("rb") as fh:
        return tomllib.load(fh)["tool"]["setuptools"]["package-data"][package]


def test_every_builtin_file_is_package_data():
    for package in ("hypoid_mbs.parameters", "hypoid_mbs.studies"):
        globs = _package_data_globs(package)
        folder = REPO.joinpath(*package.split("."), "builtin")
        files = [p.relative_to(folder.parent).as_posix() for p in folder.iterdir()
                 if p.is_file()]
        assert files and all(any(fnmatch.fnmatch(f, g) for g in globs) for f in files)


def test_builtin_studies_load_by_name_and_equal_the_checkout_copies():
    from hypoid_mbs.studies.study_file import builtin_studies

    assert {"seed_study", "seed_sobol"} <= set(builtin_studies())
    for name in builtin_studies():
        shipped = REPO / "hypoid_mbs" / "studies" / "builtin" / f"{name}.toml"
        assert shipped.read_bytes() == (REPO / "scenarios" / f"{name}.toml").read_bytes()
        assert hm.load_study(name).name == name


def test_every_builtin_loads_by_name():
    for name in BUILTIN:
        s = hm.load_scenario(name)
        assert s.source == f"builtin:{name}" and s.name == name


def test_the_readme_runs_only_installed_scenarios():
    """Every ``hypoid-mbs COMMAND SCENARIO`` in the README names a built-in scenario (a path
    into the checkout would not exist after ``pip install .``); ``worker`` takes a scheduler's
    address instead."""
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    named = re.findall(r"hypoid-mbs (?!worker )[a-z-]+ ([A-Za-z_./][\w./-]*)", readme)
    assert "contact_loss" in named
    from hypoid_mbs.studies.study_file import builtin_studies

    assert [n for n in named if n not in BUILTIN and n not in builtin_studies()
            and n.upper() != "SCENARIO"
            and not n.startswith("FILE")] == []


def test_ci_loads_the_builtins_from_the_wheel():
    ci = (REPO / ".ci" / "run").read_text(encoding="utf-8")
    assert "wheel-venv/bin/hypoid-mbs\" geometry \"$name\"" in ci
