"""The tolerance Monte Carlo's stacked path: linear load sharing over the hunting cycle, the
rotation orders that carry its energy, the hunting maximum, and Kv against the per-variant
path (exact sorting load sharing, all 1353 orders, maximum from one FFT over the cycle)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hypoid_mbs as hm
from hypoid_mbs.mesh.hunting_cycle import hunting_load_sharing, rotation_orders
from hypoid_mbs.mesh.tooth_pairs import _tooth_position_errors, tooth_pair_mesh
from hypoid_mbs.studies.hunting_maximum import hunting_maximum
from hypoid_mbs.studies.tolerance import (
    grade_kv,
    pitch_error_kv,
    series_maximum,
    variant_scenario,
    variant_seeds,
)


def test_rotation_orders_of_the_seed_set():
    """11/41 teeth over 451 mesh cycles, 3 harmonics (1353 orders): multiples of 41 (33, the
    mesh orders 451, 902, 1353 among them) and of 11 that are not multiples of 41 (123 - 3)."""
    pinion, gear = rotation_orders(11, 41, 1353)
    assert pinion.size == 33 and np.all(pinion % 41 == 0)
    assert gear.size == 120 and np.all(gear % 11 == 0) and not np.any(gear % 41 == 0)
    assert {451, 902, 1353} <= set(pinion.tolist())


def _draw(grade: int, seed: int):
    s = hm.load_scenario("seed_table")
    free = variant_scenario(s, grade, None, 3, 16)
    sc = variant_scenario(s, grade, seed, 3, 16)
    free_mesh, mesh = tooth_pair_mesh(free), tooth_pair_mesh(sc)
    share = hunting_load_sharing(free_mesh.pair_set, mesh.phase, mesh.static_mesh_force)
    e_p, e_g = _tooth_position_errors(sc, hm.linear_model(sc).geometry, free_mesh.ratios)
    delta, loaded = share.deflection(e_p[None], e_g[None])
    return mesh, delta[0], bool(loaded[0])


@pytest.mark.parametrize("grade", [5, 8])
def test_linear_load_sharing_equals_the_sorting_solution(grade):
    """Where every engaged pair is loaded, delta = (F + sum k e)/sum k (the sorting
    solution's last segment) as weights times the teeth's errors: the same deflection as
    tooth_pair_mesh's exact load sharing to round-off of the sums (1e-12 of its span), and
    the full FFT of it has off the rotation orders only round-off: below 1e-10 of sum |c_m|
    (the share above which the stacked path solves a draw over all orders)."""
    for sd in variant_seeds(5, 2):
        mesh, delta, loaded = _draw(grade, sd)
        sharing = mesh.load_sharing(mesh.phase)
        assert loaded == bool(np.all((sharing.pair_force > 0) | (sharing.pair_stiffness <= 0)))
        assert loaded
        span = np.ptp(mesh.deflection)
        np.testing.assert_allclose(delta, mesh.deflection, rtol=0, atol=1e-12 * span)
        c = np.abs(mesh.coefficients)
        kept = np.zeros(c.size, dtype=bool)
        kept[np.concatenate(rotation_orders(11, 41, c.size)) - 1] = True
        assert c[~kept].sum() <= 1e-10 * c.sum()
        assert c[kept].sum() > 0.99 * c.sum()


def test_a_separating_pair_is_flagged():
    """A grade-11 draw on the seed separates pairs (the exact load sharing has an engaged,
    unloaded pair): the linear map must say so, and its spectrum then has energy off the
    rotation orders (why such a draw is solved over all orders)."""
    flagged = 0
    for sd in variant_seeds(5, 3):
        mesh, _, loaded = _draw(11, sd)
        sharing = mesh.load_sharing(mesh.phase)
        separated = np.any((sharing.pair_stiffness > 0) & (sharing.pair_force <= 0))
        assert loaded == (not separated)
        flagged += separated
    assert flagged >= 1


@pytest.mark.parametrize("z1, z2", [(11, 41), (10, 15)])
def test_hunting_maximum_equals_the_full_series_maximum(z1, z2):
    """Random pinion and gear parts (3 z1 and 3 z2 orders of periods z1 and z2, with the
    mesh orders' energy on top as in a draw) placed at their hunting orders: the maximum
    from the two parts' samples against series_maximum of the full series (one FFT over the
    whole cycle, itself checked against a dense grid in test_tolerance), to round-off of the
    sums (1e-12 of sum |P_m|); and never below a dense 16-per-order grid's best sample.
    10/15 teeth (gcd 5) leave pairs of pinion and gear cycles that never meet."""
    rng = np.random.default_rng(7)
    h = 3
    cycles, g = math.lcm(z1, z2), math.gcd(z1, z2)
    rows = 6
    A = (rng.normal(size=(rows, h * z1)) + 1j * rng.normal(size=(rows, h * z1))) * 0.2
    A[:, z1 - 1::z1] *= 20.0  # the mesh orders (k = z1, 2 z1, 3 z1 of the pinion part)
    B = (rng.normal(size=(rows, h * z2)) + 1j * rng.normal(size=(rows, h * z2))) * 0.1
    B[:, z2 // g - 1::z2 // g] = 0.0  # orders shared with the pinion part belong to it
    full = np.zeros((rows, h * cycles), dtype=complex)
    full[:, np.arange(1, h * z1 + 1) * (cycles // z1) - 1] += A
    full[:, np.arange(1, h * z2 + 1) * (cycles // z2) - 1] += B
    ref = series_maximum(full, np.arange(1, h * cycles + 1))
    got = hunting_maximum(A, B, z1, z2)
    scale = np.abs(full).sum(axis=1)
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * scale.max())
    x = np.arange(16 * h * cycles) / (16 * h)  # mesh cycles
    dense = (np.exp(2j * np.pi * np.outer(x, np.arange(1, h * cycles + 1)) / cycles)
             @ full.T).real.max(axis=0)
    assert np.all(got >= dense - 1e-12 * scale)


def test_stacked_path_equals_the_per_variant_path_over_grades():
    """grade_kv (rotation orders, linear load sharing, hunting maximum; all-orders path for
    a draw with a separating pair) against pitch_error_kv per draw (exact load sharing, all
    1353 orders, one FFT over the cycle), grades 5, 8 and 11 (11: some draws separate), on
    speeds across the seed's main resonance. They differ by the order of sums and products:
    observed ~3e-12 of Kv - 1; 1e-10."""
    s = hm.load_scenario("seed_table")
    speeds = np.linspace(1800.0, 2600.0, 7)
    seeds = variant_seeds(3, 3)
    for grade in (5, 8, 11):
        stacked, cycles = grade_kv(s, grade, seeds, speeds)
        assert cycles == 451
        for row, sd in zip(stacked, seeds, strict=True):
            alone, _ = pitch_error_kv(variant_scenario(s, grade, sd, 3, 16), speeds)
            np.testing.assert_allclose(row - 1.0, alone - 1.0, rtol=1e-10, atol=0)


def test_stacked_path_equals_the_per_variant_path_on_teeth_sharing_a_factor():
    """A 10/15 gear set (gcd 5: a hunting cycle of 30 mesh cycles in which pinion and gear
    cycles i, j meet only where i = j mod 5, so the per-phase bound U_k is not attained and
    the best sample comes from the meeting pairs): grade_kv against pitch_error_kv per draw,
    grades 6 and 11, to the same 1e-10 of Kv - 1 as the seed's set (observed ~2e-14)."""
    import dataclasses

    s = hm.load_scenario("seed_table")
    s = s.replace(gear_set=dataclasses.replace(s.gear_set, teeth_pinion=10, teeth_gear=15))
    speeds = np.linspace(1500.0, 4500.0, 5)
    seeds = variant_seeds(4, 3)
    for grade in (6, 11):
        stacked, cycles = grade_kv(s, grade, seeds, speeds)
        assert cycles == 30
        for row, sd in zip(stacked, seeds, strict=True):
            alone, _ = pitch_error_kv(variant_scenario(s, grade, sd, 3, 16), speeds)
            np.testing.assert_allclose(row - 1.0, alone - 1.0, rtol=1e-10, atol=0)
