"""Mesh excitation: loaded transmission error LTE(phi) and mesh stiffness k(phi).

phi is the mesh phase, 2 pi per mesh cycle (phi = z_p theta_p). LTE is a displacement along
the line of action (m); positive LTE means material missing, so it unloads the mesh:
F_n = k (delta - e) + c (delta' - e') with e = LTE for constant k.

The one object here is shared by every solver (analytic, harmonic balance, Exudyn connector),
so all of them see the same mesh.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hypoid_mbs.mesh.lte_table import fit_lte_table, read_lte_table, scenario_table_path
from hypoid_mbs.parameters.scenario import Scenario


@dataclass(frozen=True)
class MeshExcitation:
    """LTE(phi) = sum_n A_n cos(n phi + phase_n), n = 1..H; stiffness k(phi) = k_bar.

    ``coefficients[n-1] = A_n exp(i phase_n)``, so LTE(phi) = Re sum_n c_n exp(i n phi).
    """

    coefficients: np.ndarray  # complex, shape (H,), metres
    mean_stiffness: float  # k_bar, N/m
    source: str = "fourier"
    flank: str = "drive"  # the flank it was measured on: the model is built on it
    # Where an LTCA table gives them (mean over the cycle), in the geometry's frame
    # (hypoid_mbs.geometry.hypoid): the model's mesh vector is built from them
    # (linear_model); None: the geometry's mean point P and the flank's line of action.
    mesh_point: np.ndarray | None = None  # (3,) m
    line_of_action: np.ndarray | None = None  # (3,) unit, direction of the force on the gear

    @property
    def harmonics(self) -> np.ndarray:
        """Harmonic orders n = 1..H."""
        return np.arange(1, len(self.coefficients) + 1)

    @property
    def amplitudes(self) -> np.ndarray:
        return np.abs(self.coefficients)

    def lte(self, phi: np.ndarray | float) -> np.ndarray:
        """LTE at mesh phase phi (m)."""
        return fourier_series(phi, self.coefficients)

    def dlte_dphi(self, phi: np.ndarray | float) -> np.ndarray:
        """d LTE / d phi (m/rad); times the mesh angular rate gives d LTE/dt."""
        return fourier_series(phi, 1j * self.harmonics * self.coefficients)

    def stiffness(self, phi: np.ndarray | float) -> np.ndarray:
        """Mesh stiffness k(phi) (N/m): constant k_bar for a Fourier LTE."""
        return np.full(np.shape(phi), self.mean_stiffness)


DIRECT_ORDERS = 256  # up to this many orders: one complex exponential per point and order
ORDER_BLOCK = 512  # orders per block of the recurrence (memory: points x ORDER_BLOCK)


def fourier_series(phi: np.ndarray | float, coefficients: np.ndarray) -> np.ndarray:
    """Re sum_{n=1}^{H} c_n e^{i n phi} at every phi (any shape), c_n = coefficients[n-1].

    Few orders: e^{i n phi} directly. Many (a hunting-tooth cycle has ~1e4): the powers z^n of
    z = e^{i phi} by the recurrence z^(n0 + j) = z^n0 z^j over blocks of ORDER_BLOCK orders -
    complex products instead of exponentials, ~12x faster at 1e4 orders. |z| = 1 to
    round-off, so the powers' relative error grows like n eps (~1e-12 at 1e4 orders), as does
    that of the exponentials, whose arguments n phi carry n eps too.
    """
    phi = np.asarray(phi, dtype=float)
    c = np.asarray(coefficients, dtype=complex)
    if c.size <= DIRECT_ORDERS:
        return np.real(np.exp(1j * np.multiply.outer(phi, np.arange(1, c.size + 1))) @ c)
    z = np.exp(1j * phi.ravel())
    width = min(ORDER_BLOCK, c.size)
    powers = np.cumprod(np.broadcast_to(z[:, None], (z.size, width)), axis=1)  # z^1..z^width
    base = np.ones_like(z)  # z^n0
    out = np.zeros(z.size)
    for n0 in range(0, c.size, width):
        block = base[:, None] * powers[:, :min(width, c.size - n0)]  # z^(n0+1) ...
        out += np.real(block @ c[n0:n0 + block.shape[1]])
        base = block[:, -1]
    return out.reshape(phi.shape)


def mesh_excitation(scenario: Scenario) -> MeshExcitation:
    """The scenario's excitation. The seed's LTE amplitudes are an assumption (the document
    shows only a conceptual curve)."""
    e = scenario.excitation
    if e.lte_table_csv is not None:
        return scenario_table_excitation(scenario)
    phases = e.lte_phases if e.lte_phases is not None else (0.0,) * len(e.lte_amplitudes)
    coeffs = np.array([a * complex(math.cos(p), math.sin(p))
                       for a, p in zip(e.lte_amplitudes, phases, strict=True)])
    return MeshExcitation(coeffs, scenario.stiffness.mesh_mean)


def table_excitation(path: str | Path, teeth_pinion: int, mean_stiffness: float,
                     period_deg: float | None = None,
                     harmonics: int | None = None) -> MeshExcitation:
    """The shared :class:`MeshExcitation` from a table; k_bar from its stiffness column if it
    has one, else ``mean_stiffness`` (the scenario's)."""
    fit = fit_lte_table(read_lte_table(path, teeth_pinion, period_deg), harmonics)
    k_bar = fit.mean_stiffness if fit.mean_stiffness is not None else mean_stiffness
    return MeshExcitation(fit.coefficients, k_bar, source=f"table:{fit.table.source} "
                          f"(H = {fit.harmonics_used}, {100 * fit.retained_variance:.3f} % "
                          "of variance)")


def scenario_table_excitation(scenario) -> MeshExcitation:
    """The excitation of a scenario whose ``[excitation]`` names an ``lte_table_csv``."""
    e = scenario.excitation
    period = None if e.lte_table_period is None else math.degrees(e.lte_table_period)
    return table_excitation(scenario_table_path(scenario), scenario.gear_set.teeth_pinion,
                            scenario.stiffness.mesh_mean, period, e.lte_table_harmonics)
