"""The certified fast path of the waveform extrema at the orders of a tooth-pair mesh (up to
24; :data:`periodic_extrema.FAST_MAX_ORDER`) against the general routine and a dense grid.

Its certificate (converged step, concave window by Taylor's theorem with sum h^4 |P_h|, no
other sample within the grid bound) does not depend on the order; both routines are exact to
round-off, so they agree to 1e-14 of sum |P_h| (a few ulps of the terms), and both lie within
the dense grid's own error bound 1/2 (pi/N)^2 sum h^2 |P_h| of its extremum.
"""

from __future__ import annotations

import numpy as np
import pytest

import hypoid_mbs as hm
from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
from hypoid_mbs.model.mesh_dynamics import mesh_dynamics
from hypoid_mbs.solvers.analytic import periodic_extrema as pe
from hypoid_mbs.solvers.analytic.kv_curve import resonance_grid
from hypoid_mbs.solvers.analytic.steady_state import output_phasors


def _check(p: np.ndarray, h: np.ndarray, dense: int = 40_000) -> None:
    got_max, got_min = pe.extrema(0.0, p, h)
    ref_max, ref_min = pe.general_extrema(0.0, p, h)
    scale = np.abs(p).sum(axis=1)
    assert np.max(np.abs(got_max - ref_max) / scale) <= 1e-14
    assert np.max(np.abs(got_min - ref_min) / scale) <= 1e-14
    phi = np.linspace(0, 2 * np.pi, dense, endpoint=False)
    f = np.real(p[:200] @ np.exp(1j * np.outer(h, phi)))
    err = 0.5 * (np.pi / dense) ** 2 * (np.abs(p[:200]) @ h.astype(float) ** 2)
    tol = 1e-13 * scale[:200]
    assert np.all(got_max[:200] >= f.max(axis=1) - tol)
    assert np.all(got_max[:200] <= f.max(axis=1) + err + tol)
    assert np.all(got_min[:200] <= f.min(axis=1) + tol)
    assert np.all(got_min[:200] >= f.min(axis=1) - err - tol)


@pytest.mark.parametrize("orders", [8, 24])
def test_random_high_order_series(orders):
    """Random series, amplitudes falling like a loaded TE's (1/h, random phases and scatter)."""
    rng = np.random.default_rng(orders)
    h = np.arange(1, orders + 1)
    p = (rng.normal(size=(3000, orders)) + 1j * rng.normal(size=(3000, orders))) \
        * rng.uniform(0.0, 1.0, (3000, orders)) ** 2 / h
    assert pe._certified(p, h)[2].mean() > 0.05  # both paths are exercised
    _check(p, h)


def test_tooth_pair_mesh_force_waveforms():
    """The mesh force of the seed's tooth-pair mesh (24 orders) on the speeds that resolve
    its resonances: most are certified, and all agree with the general routine."""
    s = hm.load_scenario("seed")
    md = mesh_dynamics(s, tooth_pair_mesh(s))
    speeds = np.unique(resonance_grid(md, 500.0, 12000.0)[0])[::4]
    p, _ = output_phasors(md, speeds, False)
    assert pe._certified(np.ascontiguousarray(p), md.harmonics)[2].mean() > 0.5
    _check(p, md.harmonics)
