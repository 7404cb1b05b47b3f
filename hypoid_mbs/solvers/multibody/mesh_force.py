"""The mesh force law for the time-domain model, in two forms that must agree.

    Fn = k(phi) (delta - e(phi)) + c (delta' - e'),    phi = z_p theta_p,

with the unloaded error e(phi) = LTE(phi) for constant k_bar, and
e(phi) = LTE(phi) + Fn_bar/k_bar - Fn_bar/k(phi) when k varies (a loaded TE already
contains the deflection due to k(phi) under the mean load).

Options (both off reproduces the linear law of the analytic solver):

- ``contact_loss``: the teeth separate; the drive flank carries Fn = max(0, k (delta - e) +
  c (delta' - e')) while delta - e > 0 and nothing otherwise. A unilateral contact cannot pull:
  the *total* force, damper included, is >= 0 (a flank separating faster than it is
  compressed carries nothing, as in the tooth-pair connector).
- ``backlash`` b > 0 (m, the normal backlash at the coast flank, implies contact loss): the
  coast flank has its own line of action n_c and mesh vector h_c
  (:mod:`hypoid_mbs.geometry.hypoid`); its compression is

      g_c = delta_c + rho e - b,   delta_c = h_c^T X,   rho = -lambda_c,g / lambda_g > 0,

  because e is taken as a kinematic transmission error (as if the gear were turned ahead by
  e / lambda_g, which closes the coast clearance by rho e). It carries
  F_c = max(0, k g_c + c g_c') along n_c (generalized force -F_c h_c), with the drive flank's
  k(phi) and c (the coast flank's own stiffness is not known; an assumption). Results report
  the signed Fn = F_drive - F_coast (negative: coast-flank contact).

Contact onset is smoothed over |gap| < eps = CONTACT_SMOOTHING (10 nm) about each switching
point: the elastic part k (g + eps)^2 / (4 eps) joins 0 and k g with matching slope, the damper
is faded in by (g + eps) / (2 eps). Without it the damper force c (delta' - e') would jump at
contact and the implicit integrator's Newton iteration chatters between the two states and
fails; with it the force law is C1 in the gap. The change is below k eps = 2.5 N for the seed
(0.01 % of its static mesh force) and only while the teeth are within 10 nm of touching.

:class:`MeshForceLaw` evaluates one state with ``math`` on scalars (the Exudyn user function
calls it every Newton iteration, numpy on 12-vectors would cost ~10x) and arrays with
numpy (post-processing of the recorded states). A test checks that the two agree.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.excitation import MeshExcitation

DRIVE, SEPARATED, COAST = 1, 0, -1  # contact state codes
CONTACT_SMOOTHING = 1e-8  # eps (m), see the module docstring


@dataclass(frozen=True)
class MeshForceLaw:
    """Mesh force from deflection, its rate and the mesh phase (SI)."""

    excitation: MeshExcitation
    damping: float  # c (N s/m)
    static_force: float  # Fn_bar = T_L / lambda_g, for the unloaded error with varying k
    contact_loss: bool = False
    backlash: float | None = None  # b (m); None: no coast-flank contact
    coast_error_ratio: float = 1.0  # rho = -lambda_c,g / lambda_g (module docstring)

    def __post_init__(self) -> None:
        if self.backlash is not None and not (
                self.backlash > 4 * CONTACT_SMOOTHING and math.isfinite(self.backlash)):
            raise HypoidInputError("backlash_um", 1e6 * self.backlash,
                                   f"a finite value > {4e6 * CONTACT_SMOOTHING:g} µm")

    @property
    def separates(self) -> bool:
        return self.contact_loss or self.backlash is not None

    @property
    def linear(self) -> bool:
        """The linear law (constant k_bar, no separation): one Newton update per step
        suffices (:func:`~hypoid_mbs.solvers.multibody.integration.linear_step`)."""
        return self.constant_stiffness and not self.separates

    @property
    def constant_stiffness(self) -> bool:
        """A Fourier LTE has k = k_bar; other sources may vary k(phi)."""
        return type(self.excitation) is MeshExcitation

    # ---- scalar path (user function) -------------------------------------------------------
    def scalar_force(self) -> callable:
        """The per-call force law of the mesh user function (:func:`scalar_force`); every
        force law the builder takes (also the tooth-pair sum) offers this method."""
        return scalar_force(self)

    def scalar_coast_force(self) -> callable | None:
        """The coast flank's per-call law (:func:`scalar_coast_force`), None without
        backlash."""
        return scalar_coast_force(self)

    def scalar_error(self) -> callable:
        """A fast ``f(phi) -> (e, de/dphi, k)`` on floats."""
        ex = self.excitation
        if self.constant_stiffness:
            orders = [int(n) for n in ex.harmonics]
            re = [float(c.real) for c in ex.coefficients]
            im = [float(c.imag) for c in ex.coefficients]
            terms = list(zip(orders, re, im, strict=True))
            k_bar = float(ex.mean_stiffness)
            cos, sin = math.cos, math.sin

            def error(phi: float) -> tuple[float, float, float]:
                # Re(c e^{i n phi}) = a cos(n phi) - b sin(n phi)
                e = de = 0.0
                for n, a, b in terms:
                    cn, sn = cos(n * phi), sin(n * phi)
                    e += a * cn - b * sn
                    de -= n * (a * sn + b * cn)
                return e, de, k_bar

            def retune(re_new, im_new, k_new: float) -> None:
                """New c_h (same orders) and k_bar between steps (a load-following mesh):
                the closure's cells are rebound, so ``error`` runs the same code."""
                nonlocal k_bar
                terms[:] = list(zip(orders, re_new, im_new, strict=True))
                k_bar = k_new
            error.retune = retune
            return error

        def error_generic(phi: float) -> tuple[float, float, float]:
            e, de, k = self.unloaded_error(np.array([phi]))
            return float(e[0]), float(de[0]), float(k[0])
        return error_generic

    # ---- array path (post-processing) ------------------------------------------------------
    def unloaded_error(self, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """e(phi), de/dphi and k(phi)."""
        ex = self.excitation
        phi = np.asarray(phi, dtype=float)
        e, de = ex.lte(phi), ex.dlte_dphi(phi)
        k = np.asarray(ex.stiffness(phi), dtype=float) * np.ones_like(phi)
        if not self.constant_stiffness:
            k_bar, f_bar = ex.mean_stiffness, self.static_force
            # d/dphi of -Fn_bar/k(phi) by a central difference: k(phi) may be a table.
            step = 1e-6
            dk = (np.asarray(ex.stiffness(phi + step)) - np.asarray(ex.stiffness(phi - step))) / (
                2 * step)
            e = e + f_bar / k_bar - f_bar / k
            de = de + f_bar * dk / k**2
        return e, de, k

    def force(self, delta: np.ndarray, delta_t: np.ndarray, phi: np.ndarray,
              phi_t: np.ndarray, delta_c: np.ndarray | None = None,
              delta_c_t: np.ndarray | None = None, *,
              mesh: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
              ) -> tuple[np.ndarray, np.ndarray]:
        """Signed Fn = F_drive - F_coast and the contact state (DRIVE, SEPARATED, COAST) for
        arrays of states; ``delta_c``, ``delta_c_t`` (h_c^T X, h_c^T X') are needed with
        backlash. ``mesh`` = (e, de/dphi, k, c) per sample replaces this law's own (a mesh
        whose LTE, k_bar and c follow the load, :mod:`load_following_mesh`)."""
        e, de, k = self.unloaded_error(phi) if mesh is None else mesh[:3]
        c = self.damping if mesh is None else mesh[3]
        gap = np.asarray(delta, dtype=float) - e
        rate = np.asarray(delta_t, dtype=float) - de * phi_t
        fn = k * gap + c * rate
        state = np.full(gap.shape, DRIVE)
        if self.separates:
            eps = CONTACT_SMOOTHING
            fn = np.maximum(np.where(gap > eps, fn, _onset(k, c, gap, rate, eps)), 0.0)
            state = np.where(fn > 0.0, DRIVE, SEPARATED)
            if self.backlash is not None:
                if delta_c is None or delta_c_t is None:
                    raise ValueError("the coast flank's deflection delta_c is needed with "
                                     "backlash")
                rho = self.coast_error_ratio
                gap_c = np.asarray(delta_c, dtype=float) + rho * e - self.backlash
                rate_c = np.asarray(delta_c_t, dtype=float) + rho * de * phi_t
                fc = np.maximum(_onset(k, c, gap_c, rate_c, eps), 0.0)
                state = np.where(fc > 0.0, COAST, state)
                fn = fn - fc
        return fn, state


def _onset(k, c, g, rate, eps):
    """Smoothed force on a flank at gap g (array form): 0 below -eps, C1 join to k g + c rate
    at +eps."""
    s = np.clip((g + eps) / (2 * eps), 0.0, 1.0)
    return np.where(g > eps, k * g + c * rate, k * s * s * eps + c * rate * s)


def scalar_force(law: MeshForceLaw) -> callable:
    """``f(delta, delta_t, phi, phi_t) -> (Fn, dFn/d delta, dFn/d delta_t)`` of the drive flank
    on floats (with separation Fn >= 0, damper included)."""
    error = law.scalar_error()
    c = float(law.damping)
    separates = law.separates
    eps = CONTACT_SMOOTHING

    def force(delta: float, delta_t: float, phi: float, phi_t: float):
        e, de, k = error(phi)
        gap = delta - e
        rate = delta_t - de * phi_t
        if not separates:
            return k * gap + c * rate, k, c
        return _unilateral(k, c, gap, rate, eps)

    def retune(re_new, im_new, k_new: float, c_new: float) -> None:
        nonlocal c
        error.retune(re_new, im_new, k_new)
        c = c_new
    force.retune = getattr(error, "retune", None) and retune
    return force


def scalar_coast_force(law: MeshForceLaw) -> callable | None:
    """``f(delta_c, delta_c_t, phi, phi_t) -> (F_c, dF_c/d delta_c, dF_c/d delta_c_t)`` of the
    coast flank (F_c >= 0 along n_c), or None without backlash."""
    if law.backlash is None:
        return None
    error = law.scalar_error()
    c, b, rho = float(law.damping), float(law.backlash), float(law.coast_error_ratio)
    eps = CONTACT_SMOOTHING

    def force(delta_c: float, delta_c_t: float, phi: float, phi_t: float):
        e, de, k = error(phi)
        return _unilateral(k, c, delta_c + rho * e - b, delta_c_t + rho * de * phi_t, eps)

    def retune(re_new, im_new, k_new: float, c_new: float) -> None:
        nonlocal c
        error.retune(re_new, im_new, k_new)
        c = c_new
    force.retune = getattr(error, "retune", None) and retune
    return force


def _unilateral(k: float, c: float, gap: float, rate: float, eps: float):
    """One flank, smoothed onset, never pulling: (F, dF/d gap, dF/d rate) on floats."""
    if gap > eps:
        f = k * gap + c * rate
        return (f, k, c) if f > 0.0 else (0.0, 0.0, 0.0)
    if gap > -eps:  # onset: k s^2 eps + c rate s, s = (gap + eps)/(2 eps)
        s = (gap + eps) / (2 * eps)
        f = k * s * s * eps + c * rate * s
        return (f, k * s + c * rate / (2 * eps), c * s) if f > 0.0 else (0.0, 0.0, 0.0)
    return 0.0, 0.0, 0.0
