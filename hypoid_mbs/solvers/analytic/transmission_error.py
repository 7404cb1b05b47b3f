"""Dynamic transmission error per mesh harmonic over pinion speed (analytic, modal
superposition of the linearized model; definition in :mod:`hypoid_mbs.results.transmission_error`).

D_h = h^T X_h with X_h the steady response to harmonic h of the LTE. From the mesh-force
phasors of the Kv curve (the same broadcast over speeds x harmonics x complex modes),
D_h = c_h + P_h / (k_bar + i h omega_m c), which is h^T X_h by the definition of P_h.
"""

from __future__ import annotations

import numpy as np

from hypoid_mbs.model.linear_model import TG
from hypoid_mbs.model.mesh_dynamics import MeshDynamics
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.transmission_error import TransmissionErrorSpectrum
from hypoid_mbs.solvers.analytic.kv_curve import check_speeds, refined_samples, speed_range
from hypoid_mbs.solvers.analytic.steady_state import mesh_dynamics, output_phasors


def transmission_error(scenario: Scenario, speeds_rpm=None, *, excitation=None,
                       dynamics: MeshDynamics | None = None, resolve: bool = True
                       ) -> TransmissionErrorSpectrum:
    """Analytic DTE phasors D_h(n_p) (m) over ``speeds_rpm`` (default: the Kv curve's range),
    and at the speeds that resolve each harmonic's resonance peaks between them (as the Kv
    curve's, :func:`~hypoid_mbs.solvers.analytic.kv_curve.refined_samples`): a coarse grid
    cannot step over the peak the report prints.

    ``excitation`` as in :func:`hypoid_mbs.solvers.analytic.steady_state.mesh_dynamics`;
    ``dynamics`` that model already built (for a caller that needs it too).
    ``resolve=False`` leaves out the resonance speeds (for a caller that reports the DTE on
    its own grid only; the phasors at ``speeds_rpm`` are unchanged).
    """
    n = speed_range() if speeds_rpm is None else check_speeds(speeds_rpm)
    md = mesh_dynamics(scenario, excitation) if dynamics is None else dynamics
    h = md.harmonics.size

    def phasors(speeds: np.ndarray) -> np.ndarray:
        P, _ = output_phasors(md, speeds, bearings=False)
        return md.coefficients + P / md.mesh_impedance(md.harmonic_omega(speeds))

    def columns(speeds: np.ndarray) -> np.ndarray:  # |D_h|, Re D_h, Im D_h
        D = phasors(speeds)
        return np.concatenate([np.abs(D), D.real, D.imag], axis=1)

    D = phasors(n)
    extra_n, extra = (refined_samples(md, n, columns(n), columns, list(range(h))) if resolve
                      else (np.empty(0), np.empty((0, 3 * h))))
    return TransmissionErrorSpectrum(
        speeds_rpm=n, harmonics=md.harmonics, phasors=D, lte_coefficients=md.coefficients,
        # the rotation radius of the flank (and mesh point) the model meshes on: |h_g| is
        # lambda_g on the drive flank, |lambda_c,g| on the coast flank
        lambda_g=abs(float(md.model.mesh_vector[TG])), teeth_pinion=md.teeth_pinion,
        resonance_speeds_rpm=extra_n, resonance_phasors=extra[:, h:2 * h] + 1j * extra[:, 2 * h:])
