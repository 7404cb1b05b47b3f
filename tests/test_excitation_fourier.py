"""Fourier LTE: values and derivative against independent evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_mbs.mesh.excitation import (
    DIRECT_ORDERS,
    MeshExcitation,
    fourier_series,
    mesh_excitation,
)


def test_seed_lte_is_the_stated_cosine_series(seed):
    e = mesh_excitation(seed)
    phi = np.linspace(0, 2 * np.pi, 37)
    expected = 1e-6 * (2.0 * np.cos(phi) + 0.6 * np.cos(2 * phi) + 0.25 * np.cos(3 * phi))
    np.testing.assert_allclose(e.lte(phi), expected, rtol=0, atol=1e-18)


def test_derivative_matches_central_difference(seed):
    e = mesh_excitation(seed)
    phi = np.linspace(0.1, 6.0, 13)
    d = 1e-5
    numeric = (e.lte(phi + d) - e.lte(phi - d)) / (2 * d)
    # Central difference error ~ d^2/6 * max|LTE'''| ~ 1e-10 * 9e-6 m: far below 1e-12.
    np.testing.assert_allclose(e.dlte_dphi(phi), numeric, rtol=0, atol=1e-12)


def test_scalar_phase_and_constant_stiffness(seed):
    e = mesh_excitation(seed)
    assert float(e.lte(0.0)) == pytest.approx(2.85e-6, rel=1e-12)
    assert np.all(e.stiffness(np.zeros(4)) == seed.stiffness.mesh_mean)


@pytest.mark.parametrize("orders", [DIRECT_ORDERS + 1, 3000, 10824])
def test_long_series_by_recurrence_equals_the_exponentials(orders):
    """Many orders (a hunting-tooth cycle: 10 824 for the seed with pitch errors) go through
    the power recurrence; it must equal the direct sum of exponentials. Both carry an error
    ~ n eps relative to sum |c_n| (the exponentials through their arguments n phi), so they
    agree to 1e-11 of sum |c_n| at 1e4 orders; measured ~1e-12."""
    rng = np.random.default_rng(7)
    c = (rng.normal(size=orders) + 1j * rng.normal(size=orders)) * 1e-7 / np.arange(1, orders + 1)
    phi = rng.uniform(-50.0, 50.0, size=(3, 97))
    direct = np.real(np.exp(1j * np.multiply.outer(phi, np.arange(1, orders + 1))) @ c)
    got = fourier_series(phi, c)
    assert got.shape == phi.shape
    assert np.max(np.abs(got - direct)) <= 1e-11 * np.sum(np.abs(c))
    ex = MeshExcitation(c, 1e9)
    at = float(np.real(np.exp(1j * 1.3 * np.arange(1, orders + 1)) @ c))
    assert ex.lte(1.3) == pytest.approx(at, abs=1e-11 * np.sum(np.abs(c)))
