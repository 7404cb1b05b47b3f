"""Exact modal superposition for a non-proportionally damped system (complex modes).

The drive's damping C = Cs + c h h^T is not proportional to M or K, so the undamped modes do
not decouple it. Superposition is made exact in two steps:

1. Project onto the elastic undamped modes Phi_e (mass-normalized, K Phi_e = M Phi_e Lambda).
   The rigid-body mode phi_0 is dropped: K phi_0 = C phi_0 = 0 and the mesh excitation is
   proportional to h with h^T phi_0 = 0, so its modal force and response are
   exactly zero. The reduced system is q'' + Phi_e^T C Phi_e q' + Lambda q = Phi_e^T F.
2. Write it in first-order form y = [q, q'], y' = A y + B f with
   A = [[0, I], [-Lambda, -Ce]], B = [0; I], and diagonalize A = V diag(lambda_k) V^-1
   (2m complex modes, no Jordan block because the zero eigenvalue is gone).

The steady response to F e^{i Omega t} is then the exact sum over complex modes

    X = sum_k  d_k (l_k . F) / (i Omega - lambda_k),   d_k = Phi_e V[:m, k],
                                                        l_k = (V^-1)[k, m:] Phi_e^T,

identical to the direct solve (K - Omega^2 M + i Omega C)^-1 F up to round-off.

An excitation frequency on an undamped mode's pole (i Omega = lambda_k, Re lambda_k = 0) has
no steady response: it grows without bound. Where |i Omega - lambda_k| is within the
eigenvalues' own accuracy (:attr:`ComplexModes.pole_resolution`) the receptance is refused
(:class:`UndampedResonanceError`, naming the frequency and the mode) instead of returning
0/0 = NaN or a round-off-sized denominator.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.linalg import eig, eigh

from hypoid_mbs.errors import HypoidInputError

RIGID_TOLERANCE = 1e-8  # |omega^2| below this fraction of the largest: rigid (as model.modal)
# Conjugate partners (eigenvalues, residues) agree to round-off: eig of a real matrix returns
# exact conjugates, the residues are products of them with real vectors.
PAIR_TOLERANCE = 1e-9
PAIR_BLOCK = 8192  # excitation frequencies per block of the paired receptance


class UndampedResonanceError(HypoidInputError):
    """A requested excitation frequency lies on the pole of an undamped mode: the steady
    response there is unbounded (no damping limits it), so none is returned.

    ``index``: position of that frequency in the array of excitation frequencies given
    (for :meth:`at_speed`); ``mode``: the mode's number as in the mode table (rigid mode 0).
    """

    def __init__(self, excitation_hz: float, mode: int, mode_hz: float,
                 index: tuple[int, ...] = (), speed_rpm: float | None = None,
                 harmonic: int | None = None):
        self.excitation_hz, self.mode, self.mode_hz = excitation_hz, mode, mode_hz
        self.index, self.speed_rpm, self.harmonic = index, speed_rpm, harmonic
        what, here = (("a frequency off", "it is") if speed_rpm is None else
                      ("a speed whose mesh harmonics avoid",
                       f"here mesh harmonic {harmonic} excites {excitation_hz:.6g} Hz,"))
        allowed = (f"{what} undamped mode #{mode} ({mode_hz:.6g} Hz): {here} exactly that "
                   "mode's natural frequency, and the mode has no damping, so the steady "
                   "response is unbounded (give the mode damping, e.g. damping ratios > 0, or "
                   "choose another speed)")
        if speed_rpm is None:
            super().__init__("excitation frequency (Hz)", excitation_hz, allowed)
        else:
            super().__init__("speed_rpm", speed_rpm, allowed)

    def at_speed(self, speed_rpm: float, harmonic: int) -> UndampedResonanceError:
        """The same refusal naming the pinion speed and the mesh harmonic behind it."""
        return UndampedResonanceError(self.excitation_hz, self.mode, self.mode_hz, self.index,
                                      float(speed_rpm), int(harmonic))


@dataclass(frozen=True)
class ComplexModes:
    """First-order modes of the elastic reduced system, mapped back to the physical DOFs."""

    eigenvalues: np.ndarray  # (2m,) complex lambda_k
    displacement_shapes: np.ndarray  # (n, 2m) d_k
    force_participation: np.ndarray  # (2m, n) l_k
    undamped_index: np.ndarray  # (2m,) index j of the elastic undamped mode each k belongs to
    undamped_omega: np.ndarray  # (m,) omega_j of the elastic undamped modes (rad/s)
    elastic_columns: np.ndarray  # (m,) column of each elastic mode in eigh(K, M)
    # (m,) phi_j^T C phi_j / (2 omega_j) of the mass-normalised undamped modes: the ratio a
    # mode gets when the damping couples the modes weakly; the fallback of
    # :meth:`modal_damping_ratios` where the complex modes cannot be attributed one to one
    # (overdamped modes, or several on one dominant undamped mode).
    projected_damping: np.ndarray | None = None

    @property
    def damping_ratios(self) -> np.ndarray:
        """zeta_k = -Re(lambda_k)/|lambda_k| of each complex mode."""
        return -self.eigenvalues.real / np.abs(self.eigenvalues)

    def modal_damping_ratios(self) -> np.ndarray:
        """(m,) the damping ratio each elastic undamped mode j actually gets: zeta of its
        complex pair, -Re(lambda)/|lambda|. Pairs (Im lambda > 0) are matched to the undamped
        modes by :attr:`undamped_index` when that is one-to-one, else by ascending |lambda|
        (degenerate undamped modes may share a dominant index)."""
        m = self.undamped_omega.size
        if np.all(np.bincount(self.undamped_index, minlength=m) == 2):
            # Each undamped mode owns two eigenvalues la, lb = roots of l^2 + 2 zeta w l + w^2:
            # zeta = -(la + lb) / (2 sqrt(la lb)), a conjugate pair (zeta < 1) or, for an
            # overdamped mode, two real roots (zeta >= 1) alike.
            zeta = np.empty(m)
            for j in range(m):
                la, lb = self.eigenvalues[self.undamped_index == j]
                zeta[j] = float(-(la + lb).real / (2.0 * np.sqrt(abs(la * lb))))
            return zeta
        upper = np.flatnonzero(self.eigenvalues.imag > 0)
        lam = self.eigenvalues[upper]
        owner = self.undamped_index[upper]
        if upper.size != m:
            if self.projected_damping is None:
                raise ValueError(f"{m - upper.size} elastic modes are overdamped (no complex "
                                 "pair)")
            return self.projected_damping.copy()
        if np.unique(owner).size != m:
            owner = np.empty(m, dtype=int)
            owner[np.argsort(np.abs(lam))] = np.argsort(self.undamped_omega)
        zeta = np.empty(m)
        zeta[owner] = -lam.real / np.abs(lam)
        return zeta

    @property
    def pole_resolution(self) -> float:
        """How close (rad/s) i Omega may come to a pole lambda_k before the receptance is
        round-off: eig is backward stable, |d lambda| <~ n eps |lambda|_max for the 2m = n
        first-order modes (balanced), so a smaller |i Omega - lambda_k| (only possible for an
        undamped mode, |Re lambda| = zeta |lambda| otherwise) is not resolved."""
        lam = self.eigenvalues
        return float(lam.size * np.finfo(float).eps * np.max(np.abs(lam), initial=0.0))

    def _check_off_poles(self, omega: np.ndarray) -> None:
        """Refuse an excitation frequency on an undamped mode's pole
        (:class:`UndampedResonanceError`)."""
        # |i Omega - lambda_k| >= |Re lambda_k| for real Omega: only modes with |Re lambda_k|
        # near the resolution can be hit (twice it: the computed modulus is exact to an ulp;
        # none, with every mode damped), so only they are compared (the full broadcast cost
        # as much as the receptance itself)
        resolution = self.pole_resolution
        near = np.flatnonzero(np.abs(self.eigenvalues.real) <= 2.0 * resolution)
        if near.size == 0:
            return
        hit = np.abs(1j * omega[..., None] - self.eigenvalues[near]) <= resolution
        if hit.any():
            *where, k = (int(i) for i in np.argwhere(hit)[0])
            k = int(near[k])
            j = int(self.undamped_index[k])
            raise UndampedResonanceError(
                float(omega[tuple(where)]) / (2.0 * np.pi), int(self.elastic_columns[j]),
                float(self.undamped_omega[j]) / (2.0 * np.pi), tuple(where))

    def residues(self, outputs: np.ndarray, force: np.ndarray) -> np.ndarray:
        """r[o, k] = (outputs[o] . d_k)(l_k . force): output o per unit force pattern.

        ``outputs`` is (n_out, n) (rows select or combine DOFs), ``force`` is (n,).
        """
        return (np.atleast_2d(outputs) @ self.displacement_shapes) * (
            self.force_participation @ force)[None, :]

    def modal_terms(self, omega: np.ndarray, residues: np.ndarray) -> np.ndarray:
        """Each complex mode's term r_k/(i Omega - lambda_k), shape omega.shape + residues.shape.

        Broadcast over any array of excitation frequencies Omega (rad/s); no Python loop.
        Refuses an Omega on an undamped mode's pole (:class:`UndampedResonanceError`).
        """
        omega = np.asarray(omega, dtype=float)
        self._check_off_poles(omega)
        return residues / (1j * omega[..., None, None] - self.eigenvalues)

    def transfer(self, omega: np.ndarray, residues: np.ndarray) -> np.ndarray:
        """Sum of :meth:`modal_terms` over the modes: shape omega.shape + (n_out,).

        Computed as a matrix product of the modal receptances 1/(i Omega - lambda_k) with the
        residues, so memory stays at omega.size x 2m however many outputs. When the modes and
        residues come in complex-conjugate pairs (any real M, C, K with real outputs and
        forces, all modes underdamped) each pair is summed in real arithmetic
        (:meth:`_pair_transfer`): half the terms, no complex division; same result to
        round-off (a test compares both). Refuses an Omega on an undamped mode's pole
        (:class:`UndampedResonanceError`): there the pair's denominator is 0 and its
        numerator too.
        """
        omega = np.asarray(omega, dtype=float)
        self._check_off_poles(omega)
        residues = np.atleast_2d(residues)
        pairs = self._conjugate_pairs
        if pairs is not None:
            upper, partner = pairs
            r_up = residues[:, upper]
            scale = np.max(np.abs(residues), initial=0.0)
            if np.allclose(residues[:, partner], np.conj(r_up), rtol=0.0,
                           atol=PAIR_TOLERANCE * scale):
                return self._pair_transfer_blocks(omega, self.eigenvalues[upper], r_up)
        return (1.0 / (1j * omega[..., None] - self.eigenvalues)) @ residues.T

    @classmethod
    def _pair_transfer_blocks(cls, omega: np.ndarray, lam: np.ndarray, r: np.ndarray
                              ) -> np.ndarray:
        """:meth:`_pair_transfer` in blocks of PAIR_BLOCK frequencies: its (frequencies,
        pairs) temporaries then stay in cache (~1.7x faster on the ~1e5 frequencies of a
        24-harmonic Kv refinement); row by row the same arithmetic."""
        if omega.size <= PAIR_BLOCK:
            return cls._pair_transfer(omega, lam, r)
        flat = omega.reshape(-1)
        out = np.empty(flat.shape + (r.shape[0],), dtype=complex)
        for lo in range(0, flat.size, PAIR_BLOCK):
            out[lo:lo + PAIR_BLOCK] = cls._pair_transfer(flat[lo:lo + PAIR_BLOCK], lam, r)
        return out.reshape(omega.shape + (r.shape[0],))

    @staticmethod
    def _pair_transfer(omega: np.ndarray, lam: np.ndarray, r: np.ndarray) -> np.ndarray:
        """sum over pairs of r/(i W - lam) + conj(r)/(i W - conj(lam)), for lam (m,) with
        Im lam > 0 and residues r (n_out, m).

        Over a common denominator a pair is N/D with D = (|lam|^2 - W^2) - 2 i W Re(lam) and
        N = c + 2 i W Re(r), c = -2 Re(r conj(lam)); with u + i v = D/|D|^2 (real arrays),
        Re = u c + 2 W v Re(r), Im = 2 W u Re(r) - v c, summed over the pairs by two real
        matrix products.
        """
        w = omega[..., None]
        u = np.abs(lam) ** 2 - w * w  # Re D
        v = w * (-2.0 * lam.real)  # Im D
        den = u * u
        den += v * v
        np.divide(u, den, out=u)
        np.divide(v, den, out=v)
        c = (-2.0 * (r * np.conj(lam)).real).T  # (m, n_out)
        both = np.concatenate([c, r.real.T], axis=1)  # (m, 2 n_out)
        a, b = u @ both, v @ both
        k = c.shape[1]
        two_w = 2.0 * w
        return (a[..., :k] + two_w * b[..., k:]) + 1j * (two_w * a[..., k:] - b[..., :k])

    @cached_property
    def _conjugate_pairs(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(upper, partner): the modes with Im lambda > 0 and the index of each one's complex
        conjugate, or None unless every mode belongs to exactly one such pair."""
        lam = self.eigenvalues
        upper = np.flatnonzero(lam.imag > 0)
        if 2 * upper.size != lam.size:
            return None
        partner = np.argmin(np.abs(lam[None, :] - np.conj(lam[upper])[:, None]), axis=1)
        tol = PAIR_TOLERANCE * np.max(np.abs(lam))
        if (np.unique(partner).size != upper.size or np.any(lam[partner].imag >= 0)
                or np.any(np.abs(lam[partner] - np.conj(lam[upper])) > tol)):
            return None
        return upper, partner

    def response(self, omega: float, force: np.ndarray) -> np.ndarray:
        """Complex amplitude X of the steady response to F e^{i Omega t} (all n DOFs);
        refused on an undamped mode's pole (:class:`UndampedResonanceError`)."""
        self._check_off_poles(np.asarray(omega, dtype=float))
        eta = (self.force_participation @ force) / (1j * omega - self.eigenvalues)
        return self.displacement_shapes @ eta


def complex_modes(M: np.ndarray, K: np.ndarray, C: np.ndarray,
                  elastic_modes: tuple[np.ndarray, np.ndarray] | None = None) -> ComplexModes:
    """Complex modes of (M, C, K) on the elastic subspace (rigid-body modes dropped).

    ``elastic_modes``: the undamped elastic (omega^2, shapes) when known (the drive's, with
    its rigid-body mode from the kinematics: :func:`hypoid_mbs.model.modal.elastic_modes`);
    otherwise eigh(K, M) with the modes below RIGID_TOLERANCE of the largest dropped.
    """
    if elastic_modes is None:
        w2, phi = eigh(K, M)
        elastic = np.flatnonzero(np.abs(w2) >= RIGID_TOLERANCE * np.max(np.abs(w2)))
        phi_e, lam = phi[:, elastic], w2[elastic]
    else:
        lam, phi_e = elastic_modes
        # Column of each elastic mode in the ascending eigh(K, M): the rigid mode is first.
        elastic = np.arange(1, len(lam) + 1)
    m = len(elastic)
    ce = phi_e.T @ C @ phi_e
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-np.diag(lam), -ce]])
    ev, V = eig(A)
    V_inv = np.linalg.inv(V)
    # Each complex mode belongs to the undamped mode dominating its displacement part (for
    # attribution only; the superposition itself does not depend on it).
    q_part = V[:m, :]
    undamped = np.argmax(np.abs(q_part), axis=0)
    return ComplexModes(
        eigenvalues=ev,
        displacement_shapes=phi_e @ q_part,
        force_participation=V_inv[:, m:] @ phi_e.T,
        undamped_index=undamped,
        undamped_omega=np.sqrt(lam),
        elastic_columns=elastic,
        projected_damping=np.diag(ce) / (2.0 * np.sqrt(np.clip(lam, 1e-300, None))),
    )


def modal_damping_by_mode(M: np.ndarray, K: np.ndarray, C: np.ndarray) -> dict[int, float]:
    """Mode index of eigh(K, M) (as :func:`hypoid_mbs.model.modal.modal_analysis` numbers
    them) -> the damping ratio that elastic mode gets from the complex modes of (M, C, K)."""
    modes = complex_modes(M, K, C)
    return {int(c): float(z) for c, z in zip(modes.elastic_columns,
                                              modes.modal_damping_ratios(), strict=True)}
