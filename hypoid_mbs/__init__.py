"""hypoid_mbs: dynamic mesh load and dynamic load factor Kv of hypoid gear drives.

Pipeline: parameters -> geometry -> mesh/excitation -> model matrices -> solvers (analytic,
multibody) -> results -> outputs (rerun recordings, figures, reports); the command line
(``hypoid_mbs.cli``) composes them.

The public names below are imported on first use (PEP 562): the solvers pull in scipy.signal
and Exudyn, and a command such as ``hypoid-mbs geometry`` needs neither (the whole set took
~1.5 s to import).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

from hypoid_mbs.errors import HypoidInputError, ScenarioError, SolverError

_LAZY = {
    "HypoidGeometry": "hypoid_mbs.geometry.hypoid",
    "hypoid_geometry": "hypoid_mbs.geometry.hypoid",
    "ToothPairMesh": "hypoid_mbs.mesh.tooth_pairs",
    "tooth_pair_mesh": "hypoid_mbs.mesh.tooth_pairs",
    "torque_tables": "hypoid_mbs.mesh.load_dependence",
    "LinearModel": "hypoid_mbs.model.linear_model",
    "linear_model": "hypoid_mbs.model.linear_model",
    "ModalAnalysis": "hypoid_mbs.model.modal",
    "modal_analysis": "hypoid_mbs.model.modal",
    "Scenario": "hypoid_mbs.parameters.scenario",
    "load_scenario": "hypoid_mbs.parameters.scenario",
    "floquet_stability": "hypoid_mbs.solvers.analytic.floquet",
    "harmonic_balance": "hypoid_mbs.solvers.analytic.harmonic_balance",
    "lti_comparison": "hypoid_mbs.solvers.analytic.harmonic_balance",
    "dynamic_load_factor": "hypoid_mbs.solvers.analytic.kv_curve",
    "operating_map": "hypoid_mbs.solvers.analytic.operating_map",
    "steady_state": "hypoid_mbs.solvers.analytic.steady_state",
    "stability_chart": "hypoid_mbs.solvers.analytic.stability_chart",
    "campbell": "hypoid_mbs.solvers.analytic.campbell",
    "order_tracks": "hypoid_mbs.results.order_tracks",
    "order_amplitudes": "hypoid_mbs.solvers.analytic.order_amplitudes",
    "bearing_force_spectra": "hypoid_mbs.solvers.analytic.bearing_spectra",
    "transmission_error": "hypoid_mbs.solvers.analytic.transmission_error",
    "transmission_error_history": "hypoid_mbs.results.transmission_error",
    "sensitivity": "hypoid_mbs.studies.sensitivity",
    "Study": "hypoid_mbs.studies.study_file",
    "load_study": "hypoid_mbs.studies.study_file",
    "run_study": "hypoid_mbs.studies.runner",
    "read_results": "hypoid_mbs.studies.dataset",
    "sobol_indices": "hypoid_mbs.studies.sobol",
    "tolerance_monte_carlo": "hypoid_mbs.studies.tolerance",
    "simulate_coastdown": "hypoid_mbs.solvers.multibody.simulate",
    "simulate_runup": "hypoid_mbs.solvers.multibody.simulate",
    "simulate_steady": "hypoid_mbs.solvers.multibody.simulate",
    "simulate_load_change": "hypoid_mbs.solvers.multibody.simulate",
    "TorqueProfile": "hypoid_mbs.solvers.multibody.drive",
    "six_dof_model": "hypoid_mbs.model.six_dof_model",
    "six_dof_curve": "hypoid_mbs.solvers.analytic.six_dof",
    "six_dof_steady": "hypoid_mbs.solvers.multibody.six_dof_steady",
    "simulate_six_dof_runup": "hypoid_mbs.solvers.multibody.six_dof_runup",
    "simulate_six_dof_coastdown": "hypoid_mbs.solvers.multibody.six_dof_runup",
}

__all__ = [
    "HypoidGeometry",
    "HypoidInputError",
    "LinearModel",
    "ModalAnalysis",
    "Scenario",
    "ScenarioError",
    "SolverError",
    "Study",
    "ToothPairMesh",
    "TorqueProfile",
    "bearing_force_spectra",
    "campbell",
    "dynamic_load_factor",
    "floquet_stability",
    "harmonic_balance",
    "hypoid_geometry",
    "linear_model",
    "load_scenario",
    "load_study",
    "lti_comparison",
    "modal_analysis",
    "operating_map",
    "order_amplitudes",
    "order_tracks",
    "read_results",
    "run_study",
    "sensitivity",
    "simulate_coastdown",
    "simulate_load_change",
    "simulate_runup",
    "simulate_six_dof_coastdown",
    "simulate_six_dof_runup",
    "simulate_steady",
    "six_dof_curve",
    "six_dof_model",
    "six_dof_steady",
    "sobol_indices",
    "stability_chart",
    "steady_state",
    "tolerance_monte_carlo",
    "tooth_pair_mesh",
    "torque_tables",
    "transmission_error",
    "transmission_error_history",
]

if TYPE_CHECKING:  # the same names, eagerly, for type checkers and editors
    from hypoid_mbs.geometry.hypoid import HypoidGeometry, hypoid_geometry
    from hypoid_mbs.mesh.load_dependence import torque_tables
    from hypoid_mbs.mesh.tooth_pairs import ToothPairMesh, tooth_pair_mesh
    from hypoid_mbs.model.linear_model import LinearModel, linear_model
    from hypoid_mbs.model.modal import ModalAnalysis, modal_analysis
    from hypoid_mbs.model.six_dof_model import six_dof_model
    from hypoid_mbs.parameters.scenario import Scenario, load_scenario
    from hypoid_mbs.results.order_tracks import order_tracks
    from hypoid_mbs.results.transmission_error import transmission_error_history
    from hypoid_mbs.solvers.analytic.bearing_spectra import bearing_force_spectra
    from hypoid_mbs.solvers.analytic.campbell import campbell
    from hypoid_mbs.solvers.analytic.floquet import floquet_stability
    from hypoid_mbs.solvers.analytic.harmonic_balance import harmonic_balance, lti_comparison
    from hypoid_mbs.solvers.analytic.kv_curve import dynamic_load_factor
    from hypoid_mbs.solvers.analytic.operating_map import operating_map
    from hypoid_mbs.solvers.analytic.order_amplitudes import order_amplitudes
    from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve
    from hypoid_mbs.solvers.analytic.stability_chart import stability_chart
    from hypoid_mbs.solvers.analytic.steady_state import steady_state
    from hypoid_mbs.solvers.analytic.transmission_error import transmission_error
    from hypoid_mbs.solvers.multibody.drive import TorqueProfile
    from hypoid_mbs.solvers.multibody.simulate import (
        simulate_coastdown,
        simulate_load_change,
        simulate_runup,
        simulate_steady,
    )
    from hypoid_mbs.solvers.multibody.six_dof_runup import (
        simulate_six_dof_coastdown,
        simulate_six_dof_runup,
    )
    from hypoid_mbs.solvers.multibody.six_dof_steady import six_dof_steady
    from hypoid_mbs.studies.dataset import read_results
    from hypoid_mbs.studies.runner import run_study
    from hypoid_mbs.studies.sensitivity import sensitivity
    from hypoid_mbs.studies.sobol import sobol_indices
    from hypoid_mbs.studies.study_file import Study, load_study
    from hypoid_mbs.studies.tolerance import tolerance_monte_carlo


def __getattr__(name: str):
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'hypoid_mbs' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
