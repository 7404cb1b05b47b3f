"""Drive of the multibody model: speed profile, speed controller on the input, load torque.

Controller design (bandwidth far below the first elastic mode)
--------------------------------------------------------------
The controller measures the drive's *mean* speed, the inertia-weighted average

    theta_bar = w^T theta,   w = [J_m, J_p, r J_g, r J_L] / J,   r = lambda_p / lambda_g,
    J = J_m + J_p + r^2 (J_g + J_L)       (inertia of the chain referred to the input),

and applies at the input inertia  T_m = T_ff + k_c (theta_ref - theta_bar)
+ c_c (omega_ref - theta_bar'),  with the feed-forward T_ff = T_L lambda_p / lambda_g (the
static input torque) and theta_ref = integral of omega_ref. theta_bar is the coordinate of the
rigid-body mode phi_0 (phi_0^T M X / phi_0^T M phi_0), and every elastic mode is M-orthogonal
to phi_0, so the controller sees no elastic motion: it is an exact modal filter, the ideal of
the usual low-pass-filtered speed signal. The rigid mode then obeys

    J e'' + c_c e' + k_c e = 0,   e = theta_ref - theta_bar,

a second-order loop with natural frequency f_c = sqrt(k_c/J)/(2 pi) and damping ratio zeta_c.
With zeta_c = 1/sqrt(2) (default) the -3 dB bandwidth of the speed loop equals f_c. Default
f_c = f_1/20 (f_1 the lowest elastic mode; 12 Hz for the seed); at most f_1/10 is accepted.
Because the elastic modes are decoupled from the loop, the steady response equals that of the
free-floating linear model of the analytic solver, which the cross-checks use.

It is a connector to a prescribed reference, not a preStep load update (those lag
one step, may diverge): the reference terms k_c theta_ref(t) + c_c omega_ref(t) enter as a
load evaluated inside the residual at the current time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.model.linear_model import TG, TL, TM, TP, LinearModel

RPM = 2.0 * math.pi / 60.0
DEFAULT_BANDWIDTH_FRACTION = 1.0 / 20.0  # of the lowest elastic mode
MAX_BANDWIDTH_FRACTION = 1.0 / 10.0
DEFAULT_CONTROLLER_DAMPING = 1.0 / math.sqrt(2.0)


@dataclass(frozen=True)
class SpeedProfile:
    """Pinion reference speed: omega_0 until t_start, a linear ramp over ``duration`` to
    omega_1, then omega_1 (rad/s). A constant speed has omega_0 = omega_1."""

    omega_0: float
    omega_1: float
    t_start: float = 0.0
    duration: float = 0.0

    @classmethod
    def constant(cls, speed_rpm: float) -> SpeedProfile:
        return cls(speed_rpm * RPM, speed_rpm * RPM)

    @classmethod
    def ramp(cls, rpm_from: float, rpm_to: float, duration: float,
             t_start: float = 0.0) -> SpeedProfile:
        return cls(rpm_from * RPM, rpm_to * RPM, t_start, duration)

    @property
    def rate(self) -> float:
        """Angular acceleration of the ramp (rad/s^2)."""
        return 0.0 if self.duration <= 0 else (self.omega_1 - self.omega_0) / self.duration

    def omega(self, t: float) -> float:
        tau = min(max(t - self.t_start, 0.0), self.duration)
        return self.omega_0 + self.rate * tau

    def angle(self, t: float) -> float:
        """integral_0^t omega dt."""
        t0, T, a = self.t_start, self.duration, self.rate
        if t <= t0:
            return self.omega_0 * t
        tau = min(t - t0, T)
        angle = self.omega_0 * t0 + self.omega_0 * tau + 0.5 * a * tau * tau
        if t > t0 + T:
            angle += self.omega_1 * (t - t0 - T)
        return angle

    def omega_array(self, t: np.ndarray) -> np.ndarray:
        tau = np.clip(np.asarray(t, dtype=float) - self.t_start, 0.0, self.duration)
        return self.omega_0 + self.rate * tau


@dataclass(frozen=True)
class TorqueProfile:
    """Load torque T_L(t) on the output (N m): piecewise linear through ``(times_s[i],
    torques_nm[i])``, constant before the first and after the last point. A torque below zero
    drives the gear backwards against the pinion: the coast flank carries it, through the
    backlash if there is one (a tip-out to coast, the clunk of a drive reversal)."""

    times_s: tuple[float, ...]
    torques_nm: tuple[float, ...]

    def __post_init__(self) -> None:
        t, q = self.times_s, self.torques_nm
        if len(t) != len(q) or not t:
            raise HypoidInputError("torque profile", f"{len(t)} times, {len(q)} torques",
                                   "as many torques as times, at least one")
        if not all(math.isfinite(x) for x in (*t, *q)):
            raise HypoidInputError("torque profile", (t, q), "finite times (s) and torques")
        if any(b <= a for a, b in zip(t, t[1:], strict=False)) or t[0] < 0.0:
            raise HypoidInputError("torque profile times_s", t, "increasing times >= 0 s")

    @classmethod
    def ramp(cls, torque_from: float, torque_to: float, duration_s: float,
             t_start: float = 0.0) -> TorqueProfile:
        if not duration_s > 0.0:
            raise HypoidInputError("duration_s", duration_s, "a ramp time > 0 s")
        return cls((t_start, t_start + duration_s), (torque_from, torque_to))

    @property
    def initial(self) -> float:
        return self.torques_nm[0]

    @property
    def end_time(self) -> float:
        return self.times_s[-1]

    def torque(self, t, lower=min, upper=max):
        """T_L(t) as T_0 + sum_i slope_i (clip(t, t_i, t_i+1) - t_i): only min/max, so
        Exudyn's symbolic functions can record it (``lower``/``upper``: their min/max)."""
        out = self.torques_nm[0]
        if len(self.times_s) == 1:  # constant: still an expression of t for the recorder
            return out + 0.0 * t
        for (a, b), (qa, qb) in zip(zip(self.times_s, self.times_s[1:], strict=False),
                                    zip(self.torques_nm, self.torques_nm[1:], strict=False),
                                    strict=True):
            out = out + (qb - qa) / (b - a) * (lower(upper(t, a), b) - a)
        return out

    def torque_array(self, t: np.ndarray) -> np.ndarray:
        return np.interp(np.asarray(t, dtype=float), self.times_s, self.torques_nm)


@dataclass(frozen=True)
class SpeedController:
    """Gains of the mean-speed controller (see the module docstring)."""

    weights: np.ndarray  # (4,) on theta_m, theta_p, theta_g, theta_L
    inertia: float  # J, referred to the input (kg m^2)
    stiffness: float  # k_c (N m/rad)
    damping: float  # c_c (N m s/rad)
    feed_forward: float  # T_ff = T_m (N m)

    @property
    def natural_frequency_hz(self) -> float:
        return math.sqrt(self.stiffness / self.inertia) / (2 * math.pi)

    @property
    def damping_ratio(self) -> float:
        return self.damping / (2 * math.sqrt(self.stiffness * self.inertia))

    def weight_row(self) -> np.ndarray:
        """w on the 10 DOFs of X (zero on translations)."""
        row = np.zeros(10)
        row[[TM, TP, TG, TL]] = self.weights
        return row


def chain_inertia(model: LinearModel) -> float:
    """J = J_m + J_p + r^2 (J_g + J_L): the chain's inertia referred to the input."""
    m = model.scenario.mass
    r = model.geometry.lambda_p / model.geometry.lambda_g
    return m.input_inertia + m.pinion_inertia + r * r * (m.gear_inertia + m.output_inertia)


def design_mean_weights(model: LinearModel) -> np.ndarray:
    """w (10,) with theta_bar = w^T X = phi_0^T M X / phi_0^T M phi_0 (phi_0 scaled to 1 on
    theta_p): the rigid-body coordinate, blind to every elastic mode."""
    phi0 = model.rigid_body_mode / model.rigid_body_mode[TP]
    return (model.M @ phi0) / (phi0 @ model.M @ phi0)


def design_speed_controller(model: LinearModel, lowest_elastic_hz: float,
                            bandwidth_hz: float | None = None,
                            damping_ratio: float = DEFAULT_CONTROLLER_DAMPING,
                            spin_dofs: tuple[int, int, int, int] = (TM, TP, TG, TL),
                            inertia: float | None = None,
                            feed_forward: float | None = None) -> SpeedController:
    """k_c = J (2 pi f_c)^2, c_c = 2 zeta_c sqrt(k_c J). ``spin_dofs``: where theta_m,
    theta_p, theta_g, theta_L sit in the model's X; ``inertia`` and ``feed_forward``: J
    and T_ff if not :func:`chain_inertia` and the model's input torque (a model whose
    members' inertias are not the scenario's)."""
    limit = MAX_BANDWIDTH_FRACTION * lowest_elastic_hz
    f_c = DEFAULT_BANDWIDTH_FRACTION * lowest_elastic_hz if bandwidth_hz is None else bandwidth_hz
    if not (math.isfinite(f_c) and 0 < f_c <= limit):
        raise HypoidInputError("controller_bandwidth_hz", bandwidth_hz,
                               f"0 < f_c <= {limit:.4g} Hz (a tenth of the lowest elastic mode)")
    if not (math.isfinite(damping_ratio) and 0.3 <= damping_ratio <= 2.0):
        raise HypoidInputError("controller_damping_ratio", damping_ratio,
                               "0.3 ... 2 (a well-damped loop)")
    inertia = chain_inertia(model) if inertia is None else inertia
    weights = design_mean_weights(model)[list(spin_dofs)]
    k_c = inertia * (2 * math.pi * f_c) ** 2
    return SpeedController(weights, inertia, k_c, 2 * damping_ratio * math.sqrt(k_c * inertia),
                           model.input_torque if feed_forward is None else feed_forward)
