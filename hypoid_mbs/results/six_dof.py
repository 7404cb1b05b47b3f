"""Results of the analytic solver on the 14-DOF model (:mod:`hypoid_mbs.model.six_dof_model`).

Frozen containers only; the physics is in :mod:`hypoid_mbs.solvers.analytic.six_dof`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from hypoid_mbs.results.transmission_error import TransmissionErrorSpectrum

MISALIGNMENT_UNITS = ("m", "m", "m", "rad")


@dataclass(frozen=True)
class SixDofCurve:
    """Kv, bearing forces per bearing and the misalignment at the mesh over pinion speed.

    Mesh force Fn(t) = F_n_bar + Re sum_h P_h e^{i h omega_m t}; each bearing's load on the
    housing, in its frame (F_t, F_r, F_a, M_t, M_r, M_a), static + Re sum_h B_h e^{...};
    the misalignment (Delta E, Delta P, Delta G, Delta Sigma) likewise.
    """

    speeds_rpm: np.ndarray  # (S,)
    gyroscopic: bool
    harmonics: np.ndarray  # (H,)
    static_mesh_force: float
    kv: np.ndarray  # (S,) max_t Fn / F_n_bar
    fn_max: np.ndarray
    fn_min: np.ndarray  # < 0: the teeth separate there (linear result invalid)
    mesh_force_phasors: np.ndarray  # (S, H)
    static_bearing_forces: dict[str, np.ndarray]  # name -> (6,)
    bearing_phasors: dict[str, np.ndarray]  # name -> (S, H, 6)
    bearing_kv: dict[str, np.ndarray]  # name -> (S,) max_t |F(t)| / |F_bar| (forces t, r, a)
    static_misalignment: np.ndarray  # (4,) Delta E, P, G (m), Delta Sigma (rad)
    misalignment_phasors: np.ndarray  # (S, H, 4)
    misalignment_amplitude: np.ndarray  # (S, 4) max_t |Delta(t) - Delta_bar|
    # Dynamic transmission error D_h = h^T X_h, h the 14-DOF mesh vector (its rotational part
    # included): the mesh deflection minus its static part, as the 10-DOF one
    # (:mod:`hypoid_mbs.results.transmission_error`); its resonance samples if refined.
    dte: TransmissionErrorSpectrum
    # Extra speeds that resolve the Kv peaks between the user's speeds (grids around the
    # Campbell crossings, then finer around each local maximum), with Kv and min Fn there;
    # likewise for the bearing factors. Not part of the arrays above.
    resonance_speeds_rpm: np.ndarray = field(default_factory=lambda: np.empty(0))
    resonance_kv: np.ndarray = field(default_factory=lambda: np.empty(0))
    resonance_fn_min: np.ndarray = field(default_factory=lambda: np.empty(0))
    resonance_bearing_speeds_rpm: np.ndarray = field(default_factory=lambda: np.empty(0))
    resonance_bearing_kv: dict[str, np.ndarray] = field(default_factory=dict)
    # The steady response over one mesh cycle at the speed of maximum Kv (its phasors).
    cycle_at_kv_max: SteadyCycle | None = None

    def resolved(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(speeds, Kv, min Fn) at the user's and the resonance speeds, ascending: the curve
        with its peaks resolved (what to plot, record and take the maximum of)."""
        return _merged(self.speeds_rpm, self.resonance_speeds_rpm,
                       (self.kv, self.resonance_kv), (self.fn_min, self.resonance_fn_min))

    def bearing_resolved(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(speeds, dynamic factor) of bearing ``name`` with its resonance samples."""
        return _merged(self.speeds_rpm, self.resonance_bearing_speeds_rpm,
                       (self.bearing_kv[name], self.resonance_bearing_kv.get(
                           name, np.empty(0))))

    def bearing_peak(self, name: str) -> tuple[float, float]:
        """(max dynamic factor, its speed) of bearing ``name``, peaks resolved."""
        n, k = self.bearing_resolved(name)
        i = int(np.argmax(k))
        return float(k[i]), float(n[i])

    @property
    def kv_max(self) -> float:
        """The maximum Kv, peaks resolved whatever the user's grid."""
        return float(np.max(self.resolved()[1]))

    @property
    def speed_at_kv_max(self) -> float:
        n, kv, _ = self.resolved()
        return float(n[int(np.argmax(kv))])


def _merged(n: np.ndarray, extra_n: np.ndarray, *columns: tuple[np.ndarray, np.ndarray]
            ) -> tuple[np.ndarray, ...]:
    """The speeds n and extra_n together, ascending, and each (at n, at extra_n) column."""
    if extra_n.size == 0:  # a column without resonance samples (bearings=False)
        return (n, *(a for a, _ in columns))
    order = np.argsort(np.concatenate([n, extra_n]), kind="stable")
    return (np.concatenate([n, extra_n])[order],
            *(np.concatenate([a, b])[order] for a, b in columns))


@dataclass(frozen=True)
class SixDofSteadyRun:
    """An Exudyn steady run of the spinning 14-DOF model: the recorded mesh cycles."""

    speed_rpm: float
    harmonics: np.ndarray  # (H,)
    mesh_force_phasors: np.ndarray  # (H,) P_h of the dynamic mesh force
    t: np.ndarray  # (N,) recorded samples, whole mesh cycles
    dofs: np.ndarray  # (N, 14) X(t)
    velocities: np.ndarray  # (N, 14) X'(t)
    mesh_force: np.ndarray  # (N,) dynamic Fn(t) = k (delta - e) + c (delta' - e')
    excitation_force: np.ndarray  # (N,) k e + c e': the LTE's load along h
    wall_time_s: float
    steps: int  # time steps of the whole run (settling included)


@dataclass(frozen=True)
class BearingSensitivity:
    """How one bearing parameter moves the modes and the Kv maximum (central differences).

    ``parameter`` "position": derivatives per mm of the bearing's position along the axis;
    "stiffness": elasticities, relative change per relative change of its whole 6x6 matrix.
    """

    bearing: str
    parameter: str
    frequencies: np.ndarray  # (m,) d f_j (Hz/mm) or (dlog f_j / dlog k)
    kv_max: float  # d Kv_max (per mm) or dlog Kv_max / dlog k (the speed grid's maximum)


@dataclass(frozen=True)
class SteadyCycle:
    """The steady response at one pinion speed over a mesh cycle, from its phasors:
    X(phi) = X_bar + Re sum_h X_h e^{i h phi}, phi the mesh phase (2 pi per tooth passing,
    t = phi / omega_m, omega_m = z_p Omega_p)."""

    speed_rpm: float
    teeth_pinion: int
    harmonics: np.ndarray  # (H,)
    static_state: np.ndarray  # (14,) X_bar
    dof_phasors: np.ndarray  # (H, 14) X_h

    @property
    def mesh_frequency(self) -> float:
        """omega_m = z_p Omega_p (rad/s)."""
        return self.teeth_pinion * self.speed_rpm * 2.0 * np.pi / 60.0

    def phases(self, frames: int) -> np.ndarray:
        """``frames`` mesh phases equally spaced over one cycle, from 0."""
        return 2.0 * np.pi * np.arange(frames) / frames

    def displacements(self, phases: np.ndarray) -> np.ndarray:
        """(F, 14) X(phi) at the given mesh phases."""
        rot = np.exp(1j * np.multiply.outer(np.asarray(phases, float), self.harmonics))
        return self.static_state + (rot @ self.dof_phasors).real

    def velocities(self, phases: np.ndarray) -> np.ndarray:
        """(F, 14) X'(phi) = Re sum_h i h omega_m X_h e^{i h phi}."""
        rot = np.exp(1j * np.multiply.outer(np.asarray(phases, float), self.harmonics))
        return (rot @ (1j * self.mesh_frequency * self.harmonics[:, None]
                       * self.dof_phasors)).real

    def bearing_loads(self, model, phases: np.ndarray) -> dict[str, np.ndarray]:
        """(F, 6) each bearing's load on the housing in its frame over the phases:
        K_b d + C_b d' (``model``: the SixDofModel the phasors are of)."""
        x, v = self.displacements(phases), self.velocities(phases)
        return {name: x @ d.T @ model.bearing_stiffness[name].T
                + v @ d.T @ model.bearing_damping[name].T
                for name, d in model.bearing_outputs.items()}
