"""Results of the Exudyn time-domain solver: frozen containers, no physics.

All histories share the time axis ``t`` (s), one sample per integration step (uniform in a
steady run; in a sweep the step follows the speed). ``dofs`` and
``velocities`` are X and X' in the model's DOF order (rad, m; member-frame translations x, y, z =
tangential, radial, axial). ``bearing_forces[member]`` is the support spring + damper force
k x + c x' that the member puts on its support, in its (t, r, a) directions, as in the analytic
results. ``speed_rpm`` is the pinion's actual speed, ``reference_speed_rpm`` the controller's
set point. A run that stopped early has ``complete = False``; its Kv is NaN, never a number.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MEMBERS = ("pinion", "gear")
# Contact state codes of ``contact_state`` (see hypoid_mbs.solvers.multibody.mesh_force).
DRIVE_FLANK, SEPARATED, COAST_FLANK = 1, 0, -1


@dataclass(frozen=True)
class ContactLoss:
    """Where the teeth lost contact (states SEPARATED or COAST_FLANK) during the run."""

    modelled: bool  # the contact-loss option was on (else Fn < 0 is a linear-model artefact)
    fraction: float  # of the samples (of the evaluated window)
    first_time: float | None  # s
    min_mesh_force: float  # N; < 0 without the option means the teeth would separate
    speeds_rpm: np.ndarray  # pinion speeds of the samples out of drive-flank contact

    @property
    def occurred(self) -> bool:
        return self.fraction > 0 or self.min_mesh_force < 0


@dataclass(frozen=True)
class MultibodyRun:
    """Time histories common to every run."""

    kind: str  # "steady", "runup", "coastdown" or "load_change"
    scenario_name: str
    t: np.ndarray
    speed_rpm: np.ndarray
    reference_speed_rpm: np.ndarray
    mesh_force: np.ndarray  # Fn (N)
    mesh_deflection: np.ndarray  # delta = h^T X (m)
    contact_state: np.ndarray  # DRIVE_FLANK / SEPARATED / COAST_FLANK per sample
    dofs: np.ndarray  # (n, 10)
    velocities: np.ndarray  # (n, 10)
    bearing_forces: dict[str, np.ndarray]  # member -> (n, 3)
    static_mesh_force: float  # F_n_bar = T_L / lambda_g
    time_step: float  # s; a sweep's step follows its speed: the smallest one used
    complete: bool
    message: str  # "" when complete; else what stopped the run, when and where
    contact_loss: ContactLoss
    wall_time_s: float
    steps: int

    @property
    def dof_names(self) -> tuple[str, ...]:
        from hypoid_mbs.model.linear_model import DOF_NAMES
        return DOF_NAMES

    @property
    def real_time_factor(self) -> float:
        """Wall time per simulated second (< 1: faster than real time)."""
        span = float(self.t[-1] - self.t[0]) if len(self.t) > 1 else 0.0
        return self.wall_time_s / span if span > 0 else float("nan")


@dataclass(frozen=True)
class MultibodySteady(MultibodyRun):
    """Fixed speed: settle, then ``cycles`` mesh cycles are evaluated (``window``).

    Fn(t) ~ mean + Re sum_h P_h e^{i h phi}, phi = z_p theta_bar (the chain's rigid-body
    angle, omega_m t + const), fitted over the window (least squares on the harmonics 1..H):
    the phasor convention of the analytic SteadyState. With the default mesh phase the
    excitation runs ahead by psi_0 = z_p X_bar_p (static wind-up), so P_h = analytic
    P_h e^{i h psi_0}.
    """

    speed: float = float("nan")  # nominal pinion speed (rpm)
    settle_time: float = float("nan")  # s before the window
    cycles: int = 0
    window: np.ndarray | None = None  # bool mask of the evaluated samples
    harmonics: np.ndarray | None = None
    mesh_force_phasors: np.ndarray | None = None  # complex P_h (N)
    mean_mesh_force: float = float("nan")
    kv: float = float("nan")  # max Fn / F_n_bar over the window (NaN if incomplete)
    fn_max: float = float("nan")
    fn_min: float = float("nan")

    @property
    def mesh_force_amplitudes(self) -> np.ndarray:
        return np.abs(self.mesh_force_phasors)


@dataclass(frozen=True)
class MultibodySweep(MultibodyRun):
    """Speed ramp (run-up or coast-down): Kv envelope, one point per mesh cycle.

    kv[j] = max Fn / F_n_bar over mesh cycle j (z_p theta_bar from 2 pi j to 2 pi (j + 1),
    theta_bar the rigid-body angle), at the mean pinion speed of that cycle, kv_speeds_rpm[j].
    Only complete cycles are used; on an incomplete run the envelope covers what was computed
    and ``complete`` is False.
    """

    rpm_from: float = float("nan")
    rpm_to: float = float("nan")
    duration_s: float = float("nan")
    kv_speeds_rpm: np.ndarray | None = None
    kv: np.ndarray | None = None
    kv_min: np.ndarray | None = None  # min Fn / F_n_bar per cycle
    # Quasi-static mesh load of the ramp itself, (J_g + J_L) alpha_g / lambda_g / F_n_bar: the
    # torque that accelerates the gear side rides on every Kv point (negative when slowing).
    inertia_load_fraction: float = 0.0

    @property
    def peak_kv(self) -> float:
        return float(np.max(self.kv)) if self.complete and len(self.kv) else float("nan")

    @property
    def peak_speed_rpm(self) -> float:
        if not (self.complete and len(self.kv)):
            return float("nan")
        return float(self.kv_speeds_rpm[int(np.argmax(self.kv))])


@dataclass(frozen=True)
class MultibodyLoadChange(MultibodyRun):
    """Fixed set speed, load torque T_L(t) changing (a torque ramp, a tip-in / tip-out, a
    drive -> coast reversal through the backlash).

    ``torque_nm`` is T_L at every sample; per complete mesh cycle j (of the rigid-body angle),
    ``cycle_torques_nm[j]`` is T_L at the cycle's middle and ``kv[j]`` the largest force of
    the flank carrying that torque over the cycle divided by its quasi-static value
    |T_L| / |lambda_g| of that flank (the drive's or the coast's rotation radius): the Kv the
    operating map gives at that torque, if the change is slow. Cycles where |T_L| is below
    10 % of the profile's largest are left out (the ratio to a vanishing force means nothing).
    ``separations`` are the intervals [start, end] (s) with neither flank in contact;
    ``impacts`` the largest flank force within ``impact_window_s`` after each separation ends,
    with its time and flank.
    """

    speed: float = float("nan")  # set pinion speed (rpm)
    torque_profile_times: tuple[float, ...] = ()  # the profile's points (s, N m)
    torque_profile_torques: tuple[float, ...] = ()
    torque_nm: np.ndarray | None = None  # (n,) T_L(t)
    cycle_times_s: np.ndarray | None = None
    cycle_torques_nm: np.ndarray | None = None
    # mean pinion speed of each cycle: the controller holds the mean speed with a lag, so a
    # torque ramp runs slightly off the set speed (a constant offset of dT/dt / k_c)
    cycle_speeds_rpm: np.ndarray | None = None
    kv: np.ndarray | None = None
    separations: tuple[tuple[float, float], ...] = ()
    impacts: tuple[tuple[float, float, int], ...] = ()  # (time s, force N, flank code)
    impact_window_s: float = float("nan")
    # With a load-following mesh (LTCA tables): the torque the tables were read at in each
    # step (the mesh's cycle-mean torque on the gear, N m) and the mean mesh stiffness k_bar
    # there (N/m); None for one mesh throughout.
    mesh_table_torque_nm: np.ndarray | None = None
    mesh_mean_stiffness: np.ndarray | None = None
    mesh_source: str = "scenario"  # the LTE's source: "scenario" or the tables' range

    @property
    def separation_time_s(self) -> float:
        """Total time with both flanks open."""
        return float(sum(b - a for a, b in self.separations))
