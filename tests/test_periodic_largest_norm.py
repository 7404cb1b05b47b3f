"""The pruned largest vector norm (:func:`periodic_extrema.largest_norm`) against the unpruned
maximum and a dense phase grid.

largest_norm refines with :func:`norm_max` only the series whose upper bound |mean| +
sum |P_h| reaches the best value the probes found; it must give the maximum of norm_max over
every series. The kept rows go through the same computation as row by row, in products of
another row count: equal to 1e-13 relative (their round-off). Independent check: a grid of N
phases misses max g = |f|^2 by at most 1/2 (pi/N)^2 max|g''|, max|g''| <= 2 ((sum h |P_h|)^2
+ F sum h^2 |P_h|), F = |mean| + sum |P_h| (periodic_extrema.norm_max), so max |f| by at most
that over max |f| >= |mean| (the period's average of f is the mean): the grid's maximum must
lie below the result and within that. And the test must fail when the bound is too tight
(a bound 1e-3 below the truth, or no margin for round-off, drops the series that holds it).
"""

from __future__ import annotations

import numpy as np
import pytest

import hypoid_mbs as hm
from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
from hypoid_mbs.model.mesh_dynamics import mesh_dynamics
from hypoid_mbs.solvers.analytic import periodic_extrema as pe
from hypoid_mbs.solvers.analytic.steady_state import output_phasors, static_bearing_forces

DENSE = 4096


def _every(mean, ph, orders):
    """norm_max on every series of every group, then the largest per group (no pruning)."""
    g, s = ph.shape[:2]
    flat = ph.reshape(g * s, orders.size, ph.shape[3])
    return pe.norm_max(np.repeat(mean, s, axis=0), flat, orders).reshape(g, s).max(axis=1)


def _grid_check(mean, ph, orders, got):
    g, s, _, m = ph.shape
    flat = ph.reshape(g * s, orders.size, m)
    means = np.repeat(mean, s, axis=0)
    grid = np.linalg.norm(means[:, :, None] + pe.sampled(flat, orders, DENSE), axis=1)
    grid = grid.max(axis=1).reshape(g, s).max(axis=1)
    amp = np.linalg.norm(np.abs(ph), axis=3)  # |P_h| (G, S, H)
    m0 = np.linalg.norm(mean, axis=1)
    h = orders.astype(float)
    g2 = 2 * ((amp @ h) ** 2 + (m0[:, None] + amp.sum(axis=2)) * (amp @ h**2))
    bound = 0.5 * (np.pi / DENSE) ** 2 * g2.max(axis=1) / m0
    assert np.all(grid <= got * (1 + 1e-14)) and np.all(got - grid <= bound)


def _random(harmonics: int, seed: int = 11):
    """Random vector series whose sizes span a decade from series to series (many come close
    to the maximum, so the bounds decide often); every third one with one harmonic along the
    mean, real and large: there |mean| + |P| is the maximum itself and the probe at phase 0
    reaches it (lower = upper up to round-off), the case a too tight bound gets wrong."""
    rng = np.random.default_rng(seed)
    g, s = 4, 300
    orders = np.arange(1, harmonics + 1)
    mean = rng.normal(size=(g, 3))
    size = 10 ** rng.uniform(-1, 0, (g, s, 1, 1))
    ph = size * (rng.normal(size=(g, s, harmonics, 3))
                 + 1j * rng.normal(size=(g, s, harmonics, 3)))
    ph[:, ::3] = 0.0
    ph[:, ::3, 1, :] = (2.0 * harmonics * size[:, ::3, 0] * mean[:, None, :]
                        / np.linalg.norm(mean, axis=1)[:, None, None])
    return mean, ph, orders


@pytest.mark.parametrize("harmonics", [3, 5])
def test_random_series_equal_the_unpruned_maximum(harmonics):
    mean, ph, orders = _random(harmonics)
    got = pe.largest_norm(mean, ph, orders)
    np.testing.assert_allclose(got, _every(mean, ph, orders), rtol=1e-13, atol=0)
    _grid_check(mean, ph, orders, got)


@pytest.mark.parametrize("tighten, margin", [(1e-3, pe.PRUNE_MARGIN), (0.0, -1e-9)])
def test_a_too_tight_bound_is_caught(monkeypatch, tighten, margin):
    """The comparison above fails when the upper bound is 1e-3 below the truth, or the margin
    for round-off is removed (a negative one: the exact ties of the constructed series drop):
    the maximum is then missed by far more than round-off."""
    mean, ph, orders = _random(5)
    bounds = pe._norm_bounds

    def tight(*args):
        lower, upper = bounds(*args)
        return lower, upper * (1.0 - tighten)
    monkeypatch.setattr(pe, "_norm_bounds", tight)
    monkeypatch.setattr(pe, "PRUNE_MARGIN", margin)
    got = pe.largest_norm(mean, ph, orders)
    assert np.max(np.abs(got / _every(mean, ph, orders) - 1.0)) > 1e-6


@pytest.mark.parametrize("name, teeth_mesh", [("seed", False), ("final_drive", True)])
def test_bearing_forces_of_a_drive_equal_the_unpruned_maximum(name, teeth_mesh):
    """The bearing forces of the 10-DOF model over a Kv curve's speeds (the seed's
    3-harmonic LTE; final_drive with its 24-harmonic tooth-pair mesh), per member."""
    s = hm.load_scenario(name)
    md = mesh_dynamics(s, tooth_pair_mesh(s) if teeth_mesh else None)
    speeds = np.linspace(500.0, 12000.0, 400)
    _, B = output_phasors(md, speeds, True)
    static = static_bearing_forces(md)
    for i, member in enumerate(static):
        mean = static[member][None, :]
        ph = B[None, :, :, 3 * i:3 * i + 3]
        got = pe.largest_norm(mean, ph, md.harmonics)
        np.testing.assert_allclose(got, _every(mean, ph, md.harmonics), rtol=1e-13, atol=0)
        _grid_check(mean, ph, md.harmonics, got)
