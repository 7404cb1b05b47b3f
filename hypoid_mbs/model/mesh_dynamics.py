"""What both solvers build a drive from, once for any number of speeds: the linear model at
the excitation's mean mesh stiffness, its complex modes (:mod:`complex_modes`) and the LTE
harmonics, and the check of a pinion speed.

The analytic solver superposes the complex modes at each harmonic h omega_m; the multibody
solver takes its stable time step from the fastest mode (max |lambda_k|) and its settling
time from the slowest decay (min -Re lambda_k). Both read them from here, so a change to one
solver cannot move the other.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.excitation import mesh_excitation
from hypoid_mbs.model.complex_modes import ComplexModes, complex_modes
from hypoid_mbs.model.linear_model import (
    GEAR_TRANSLATIONS,
    PINION_TRANSLATIONS,
    LinearModel,
    linear_model,
)
from hypoid_mbs.model.modal import elastic_modes
from hypoid_mbs.parameters.scenario import Scenario

RPM = 2.0 * math.pi / 60.0
# Relative difference above which the excitation's mean stiffness replaces the scenario's.
STIFFNESS_MATCH = 1e-12


@dataclass(frozen=True)
class MeshDynamics:
    """What every speed shares: the model, its complex modes and the excitation harmonics."""

    model: LinearModel
    modes: ComplexModes
    harmonics: np.ndarray  # (H,) orders h
    coefficients: np.ndarray  # (H,) complex c_h (m)
    outputs: np.ndarray  # (7, 10): rows h (mesh deflection), then pinion x, y, z, gear x, y, z
    residues: np.ndarray  # (7, 2m) of the outputs per unit force pattern h
    bearing_stiffness: np.ndarray  # (6,) support k of the outputs 1..6
    bearing_damping: np.ndarray  # (6,) support c

    @property
    def teeth_pinion(self) -> int:
        return self.model.scenario.gear_set.teeth_pinion

    def mesh_omega(self, speeds_rpm: np.ndarray | float) -> np.ndarray:
        """omega_m = z_p Omega_p (rad/s)."""
        return self.teeth_pinion * RPM * np.asarray(speeds_rpm, dtype=float)

    def harmonic_omega(self, speeds_rpm: np.ndarray | float) -> np.ndarray:
        """Excitation frequency h omega_m of every harmonic: shape speeds.shape + (H,)."""
        return np.multiply.outer(self.mesh_omega(speeds_rpm), self.harmonics)

    def mesh_impedance(self, omega: np.ndarray) -> np.ndarray:
        """k_bar + i Omega c: the mesh's force per unit (deflection - LTE)."""
        return self.model.mesh_stiffness + 1j * omega * self.model.mesh_damping


def _check_excitation(excitation) -> tuple[np.ndarray, np.ndarray]:
    coeffs = np.asarray(excitation.coefficients, dtype=complex).ravel()
    orders = np.asarray(excitation.harmonics).ravel()
    if coeffs.size < 1:
        raise HypoidInputError("excitation.harmonics", coeffs.size, "at least one harmonic")
    if orders.shape != coeffs.shape:
        raise HypoidInputError("excitation.harmonics", orders.tolist(),
                               f"one order per coefficient ({coeffs.size})")
    if not np.all(np.isfinite(coeffs)):
        raise HypoidInputError("excitation.coefficients", coeffs.tolist(), "finite numbers")
    if np.any(orders < 1) or np.any(orders != np.round(orders)):
        raise HypoidInputError("excitation.harmonics", orders.tolist(),
                               "whole numbers >= 1 (mesh harmonic orders)")
    k_bar = float(excitation.mean_stiffness)
    if not (math.isfinite(k_bar) and k_bar > 0):
        raise HypoidInputError("excitation.mean_stiffness", k_bar, "a finite number > 0 (N/m)")
    return orders.astype(int), coeffs


def mesh_dynamics(scenario: Scenario, excitation=None) -> MeshDynamics:
    """Model, complex modes and excitation, built once for any number of speeds.

    ``excitation``: any object with ``.coefficients`` (complex c_h, m), ``.harmonics`` and
    ``.mean_stiffness``; default :func:`mesh_excitation` of the scenario. If its mean
    stiffness differs from the scenario's, the model is built with the excitation's (one mesh
    for all: e.g. a tooth-pair LTE comes with its own mean stiffness). The model is built on
    the excitation's ``flank`` ("drive" unless it says "coast": the mesh of a reversed load),
    with its mesh vector at the excitation's ``mesh_point`` and ``line_of_action`` where it
    gives them (an LTCA table's, :func:`~hypoid_mbs.model.linear_model.linear_model`).
    """
    if excitation is None:
        excitation = mesh_excitation(scenario)
    orders, coeffs = _check_excitation(excitation)
    k_bar = float(excitation.mean_stiffness)
    st = scenario.stiffness
    if abs(k_bar - st.mesh_mean) > STIFFNESS_MATCH * st.mesh_mean:
        scenario = scenario.replace(stiffness=dataclasses.replace(st, mesh_mean=k_bar))
    model = linear_model(scenario, getattr(excitation, "flank", "drive"),
                         mesh_point=getattr(excitation, "mesh_point", None),
                         line_of_action=getattr(excitation, "line_of_action", None))
    modes = complex_modes(model.M, model.K, model.C, elastic_modes(model))
    dofs = PINION_TRANSLATIONS + GEAR_TRANSLATIONS
    outputs = np.vstack([model.mesh_vector, np.eye(10)[list(dofs)]])
    # Supports are the only springs and dampers on the translational DOFs (linear_model), so
    # the diagonal entries of Ks and Cs are the bearing's k and c.
    return MeshDynamics(
        model=model, modes=modes, harmonics=orders, coefficients=coeffs, outputs=outputs,
        residues=modes.residues(outputs, model.mesh_vector),
        bearing_stiffness=np.diag(model.Ks)[list(dofs)],
        bearing_damping=np.diag(model.Cs)[list(dofs)],
    )


# Highest pinion speed accepted (rpm). No gear drive turns faster (high-speed turbine pinions
# reach ~1e5 rpm); beyond it speeds such as 1e150 rpm overflow the phasors (h omega_m squared)
# and used to give arrays of the wrong length.
MAX_SPEED_RPM = 1e6


def check_speed(speed_rpm: float, field: str = "speed_rpm") -> float:
    try:
        n = float(speed_rpm)
    except (TypeError, ValueError):
        raise HypoidInputError(field, speed_rpm, "a number of rpm > 0") from None
    if not (math.isfinite(n) and 0 < n <= MAX_SPEED_RPM):
        raise HypoidInputError(field, speed_rpm,
                               f"a finite pinion speed > 0 and <= {MAX_SPEED_RPM:g} rpm")
    return n
