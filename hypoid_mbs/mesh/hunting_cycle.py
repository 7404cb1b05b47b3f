"""Load sharing over the hunting-tooth cycle for many pitch-error draws at once, and the
orders of the cycle that carry its energy.

Over the hunting cycle of L = lcm(z1, z2) mesh cycles the quasi-static deflection of the
tooth pairs (:func:`hypoid_mbs.mesh.tooth_pairs.share_load`) solves
sum_j k_j max(delta - e_j, 0) = F. Where every engaged pair carries load (delta > e_j
wherever k_j > 0), that is the last segment of the piecewise-linear solution,

    delta(phi) = [F + sum_j k_j e_j(phi)] / sum_j k_j
               = delta_0(phi) + sum_j w_j(phi) e_p[j mod z1] + sum_j w_j(phi) e_g[j mod z2],

with w_j = k_j / sum_j k_j, delta_0 the error-free deflection (k_j and the ease-off repeat
every mesh cycle) and e_p, e_g the teeth's position errors along the line of action in mesh
order. The pinion sum repeats every z1 mesh cycles and the gear sum every z2, so of the
orders m of the hunting cycle (m / L per mesh cycle) only the **rotation orders** carry
energy: the multiples of L / z1 (pinion rotation and its harmonics, the mesh orders among
them) and the multiples of L / z2 (gear rotation). For the seed (11/41 teeth, 3 harmonics per
mesh cycle: 1353 orders) these are 33 + 120 = 153 orders; every other order's coefficient is
the FFT's round-off (measured 5e-13 of sum |c| for grade-6 draws). The draws differ only in
e_p, e_g, so the weights w_j, the pair indices and delta_0 are built once per gear set and
each draw's deflection is a gather and a weighted sum (vectorised over draws and phases).

A draw where some engaged pair separates at a sampled phase (large errors against a light
load: grade 11 on the seed) is not of this form; :meth:`HuntingLoadSharing.deflection` flags
it so that the caller solves it with the exact sorting solution over all orders instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hypoid_mbs.mesh.tooth_pairs import ToothPairSet


def rotation_orders(teeth_pinion: int, teeth_gear: int, top: int) -> tuple[np.ndarray,
                                                                         np.ndarray]:
    """Orders 1..``top`` of the hunting cycle that carry energy where every engaged pair is
    loaded (module docstring): the multiples of L/z1 (pinion rotation, mesh orders among
    them) and the multiples of L/z2 that are not multiples of L/z1 (gear rotation)."""
    cycles = math.lcm(teeth_pinion, teeth_gear)
    pinion_step, gear_step = cycles // teeth_pinion, cycles // teeth_gear
    pinion = np.arange(pinion_step, top + 1, pinion_step)
    gear = np.arange(gear_step, top + 1, gear_step)
    return pinion, gear[gear % pinion_step != 0]


@dataclass(frozen=True)
class HuntingLoadSharing:
    """The error-free pairs' share of the load at the hunting cycle's sample phases: the
    linear map from the teeth's position errors to the deflection (module docstring)."""

    force: float  # F_n_bar (N)
    base_deflection: np.ndarray  # delta_0 (N,): every engaged pair loaded, no pitch errors
    weights: np.ndarray  # w_j = k_j / sum k (N, P), 0 where a pair is not engaged
    ease_off: np.ndarray  # e_j of the error-free pairs (N, P), -inf where not engaged
    pinion_tooth: np.ndarray  # j mod z1 of each candidate pair (N, P)
    gear_tooth: np.ndarray  # j mod z2 (N, P)
    stiffness: np.ndarray  # sum of the engaged k_j (N,): k(phi) when every pair is loaded

    def deflection(self, pinion_errors: np.ndarray,
                   gear_errors: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """delta (V, N) of V draws from their teeth's position errors (V, z1), (V, z2) in
        mesh order, and whether every engaged pair of the draw carries load at every phase
        (V,): where it does not, delta is not the draw's (module docstring)."""
        tooth = (np.asarray(pinion_errors)[:, self.pinion_tooth]
                 + np.asarray(gear_errors)[:, self.gear_tooth])  # (V, N, P)
        delta = self.base_deflection + np.einsum("np,vnp->vn", self.weights, tooth)
        gap = delta[..., None] - (self.ease_off + tooth)  # > 0: the pair is compressed
        return delta, np.all(gap > 0.0, axis=(1, 2))


def hunting_load_sharing(pair_set: ToothPairSet, phase: np.ndarray,
                         force: float) -> HuntingLoadSharing:
    """The linear load sharing of the error-free ``pair_set`` at ``phase`` (rad) under the
    mesh force F; ``pair_set``'s own pitch errors must be zero."""
    if np.any(pair_set.pinion_errors) or np.any(pair_set.gear_errors):
        raise ValueError("the error-free pair set expected")
    k, e, _ = pair_set.pair_state(phase)
    engaged = k > 0.0
    k = np.where(engaged, k, 0.0)
    total = k.sum(axis=1)
    base = (force + np.sum(k * np.where(engaged, e, 0.0), axis=1)) / total
    # the candidate pairs' indices j as ToothPairSet.pair_state numbers them
    newest = np.floor(np.asarray(phase, dtype=float) / (2.0 * math.pi)).astype(np.int64)
    j = newest[:, None] - np.arange(k.shape[1])[None, :]
    z1, z2 = len(pair_set.pinion_errors), len(pair_set.gear_errors)
    return HuntingLoadSharing(force, base, k / total[:, None], np.where(engaged, e, -np.inf),
                              j % z1, j % z2, total)
