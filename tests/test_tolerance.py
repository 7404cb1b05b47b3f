"""Tolerance Monte Carlo: the hunting-cycle route against the error-free mesh and extrema."""

from __future__ import annotations

import numpy as np
import pytest

import hypoid_mbs as hm
from hypoid_mbs.solvers.analytic.periodic_extrema import extrema
from hypoid_mbs.studies.tolerance import (
    pitch_error_kv,
    series_maximum,
    tolerance_monte_carlo,
    tolerance_report,
    variant_scenario,
)

SPEEDS = np.array([1500.0, 3000.0, 4500.0])


def test_fft_maximum_equals_the_general_extrema():
    """Random series of 60 orders: the FFT-sampled, Newton-refined maximum equals
    periodic_extrema's (both exact to round-off; 1e-12 of sum |P|)."""
    rng = np.random.default_rng(2)
    P = (rng.normal(size=(200, 60)) + 1j * rng.normal(size=(200, 60))) / np.arange(1, 61)
    orders = np.arange(1, 61)
    ref, _ = extrema(0.0, P, orders)
    np.testing.assert_allclose(series_maximum(P, orders), ref, rtol=0,
                               atol=1e-12 * np.abs(P).sum(axis=1).max())


def test_zero_deviations_reproduce_the_error_free_kv():
    """Pitch errors drawn with a zero tolerance: a hunting cycle of 451 mesh cycles whose
    sub-mesh orders all vanish, solved by the hunting route, against the one-cycle mesh solved
    by dynamic_load_factor (round-off: observed 1e-13)."""
    s = hm.load_scenario("seed_table")
    free, cycles_free = pitch_error_kv(variant_scenario(s, 6, None, 3, 16), SPEEDS)
    zero, cycles = pitch_error_kv(variant_scenario(s, 6, 12345, 3, 16, zero=True), SPEEDS)
    assert cycles_free == 1 and cycles == 451
    np.testing.assert_allclose(zero, free, rtol=1e-10)


def test_p95_grows_with_the_grade_number():
    s = hm.load_scenario("seed_table")
    r = tolerance_monte_carlo(s, (5, 7, 9), 4, 1, SPEEDS)
    p95 = [np.max(g.percentiles[1]) for g in r.grades]
    assert p95[0] < p95[1] < p95[2]
    # and every grade's draws load the mesh more than the error-free mesh
    for g in r.grades:
        assert np.all(np.max(g.kv, axis=1) > np.max(g.error_free))


def test_cli_tolerance_prints_percentiles_and_writes_the_figure(tmp_path):
    from click.testing import CliRunner

    from hypoid_mbs.cli.main import main

    res = CliRunner().invoke(main, ["tolerance", "seed_table", "--grades", "6", "--variants",
                                    "2", "--points", "2"])
    assert res.exit_code == 0, res.output
    assert "P95" in res.output
    (png,) = (tmp_path / "logs").glob("seed_table-tolerance-*.png")
    assert png.stat().st_size > 10_000
    bad = CliRunner().invoke(main, ["tolerance", "seed_table", "--grades", "3"])
    assert bad.exit_code == 2 and "grades" in bad.output


def test_error_free_peak_on_the_default_grid_matches_a_fine_grid():
    """The default `tolerance` grid (12 speeds, 500-6000 rpm, 500 rpm apart) steps over the
    resonances (measured on the seed: its own maximum 1.0043 against 1.0354); with the speeds
    ``kv`` places around the error-free mesh's peaks the maximum is the fine grid's. Reference:
    20 001 speeds (0.275 rpm apart) of the same mesh by dynamic_load_factor; a grid of spacing
    dn is within (Kv - 1)(dn / (2 zeta n))^2 of a peak, < 6e-6 for a 0.04 excess at n > 2000
    rpm even for zeta = 0.005, so 1e-5."""
    from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
    from hypoid_mbs.solvers.analytic.kv_curve import dynamic_load_factor, speed_range

    s = hm.load_scenario("seed")
    r = tolerance_monte_carlo(s, (6,), 1, 1, speed_range(500.0, 6000.0, 12))
    base = variant_scenario(s, 6, None, 3, 16)
    fine = dynamic_load_factor(base, speed_range(500.0, 6000.0, 20001),
                               excitation=tooth_pair_mesh(base).lte_series, bearings=False)
    assert np.max(r.grades[0].error_free) == pytest.approx(np.max(fine.kv), abs=1e-5)
    assert r.user_speeds == 12 and r.speeds_rpm.size > 12
    assert np.all(np.isin(speed_range(500.0, 6000.0, 12), r.speeds_rpm))


def test_study_and_monte_carlo_draw_the_same_deviations_for_a_variant_seed():
    """A study with [tolerance] and tolerance_monte_carlo, same seed: variant 0's seed is
    SeedSequence([2, 0]) = 2 834 126 987 >= 2^31 in both (the scenario key takes it mod 2^31;
    the paths once differed there). The study's max Kv on its grid equals the Monte Carlo's
    Kv of variant 0 at the same speeds (the same computation: round-off, 1e-12)."""
    from hypoid_mbs.studies.inputs import set_inputs
    from hypoid_mbs.studies.sampling import design_values, variant_seed
    from hypoid_mbs.studies.study_file import study_from_dict
    from hypoid_mbs.studies.variants import evaluate_variant

    raw = {"name": "tol", "base_scenario": "seed_table",
           "design": {"method": "monte_carlo", "samples": 1, "seed": 2},
           "solver": {"from_rpm": 2000.0, "to_rpm": 4500.0, "points": 3},
           "outputs": {"names": ["max_kv"]}, "tolerance": {"grade": 8},
           "parameters": [{"key": "damping.mesh_damping_ratio", "distribution": "uniform",
                           "low": 0.049, "high": 0.051}]}
    study = study_from_dict(raw)
    values = design_values(study)[0]
    seed = variant_seed(study, 0)
    assert seed >= 2**31
    row = evaluate_variant(study, 0, values, seed)
    assert row["status"] == "ok", row["message"]
    scenario = set_inputs(study.base, {t: float(values[0]) * t.to_si
                                       for t in study.parameters[0].targets})
    grid = np.linspace(2000.0, 4500.0, 3)
    mc = tolerance_monte_carlo(scenario, (8,), 1, 2, grid)
    assert mc.seeds[0] == seed
    at_grid = np.isin(mc.speeds_rpm, grid)
    assert row["max_kv"] == pytest.approx(np.max(mc.grades[0].kv[0, at_grid]), rel=1e-12)


def test_draws_are_gears_of_the_grade_and_the_report_counts_them():
    """Every drawn tooth set meets f_ptT and F_pT of its grade; the report's shares are
    counted from the deviations (1 for both members), and say how the draws were made."""
    s = hm.load_scenario("seed_table")
    r = tolerance_monte_carlo(s, (7,), 3, 5, SPEEDS)
    g = r.grades[0]
    np.testing.assert_array_equal(g.within_single, [1.0, 1.0])
    np.testing.assert_array_equal(g.within_cumulative, [1.0, 1.0])
    text = tolerance_report(r)
    assert "within F_pT" in text and "eccentricity" in text and "ISO 10300-1:2023" in text


def test_stacked_draws_equal_the_per_variant_path():
    """grade_kv (model, modes and mesh gain once, the draws' linear load sharing, P = c G on
    the rotation orders, the hunting maxima of all draws together) against pitch_error_kv
    per draw (everything rebuilt, exact load sharing, P from output_phasors at all 1353
    orders). They differ by the order of sums and products (z (z c T - c) against
    c z (z T - 1), the weighted sum against the sorted one): a few ulp per phasor, observed
    3e-12 of Kv - 1; 1e-10."""
    from hypoid_mbs.studies.tolerance import grade_kv, variant_seeds

    s = hm.load_scenario("seed_table")
    speeds = np.linspace(1800.0, 2600.0, 9)
    seeds = variant_seeds(3, 3)
    stacked, cycles = grade_kv(s, 7, seeds, speeds)
    assert cycles == 451
    for row, sd in zip(stacked, seeds, strict=True):
        alone, _ = pitch_error_kv(variant_scenario(s, 7, sd, 3, 16), speeds)
        np.testing.assert_allclose(row - 1.0, alone - 1.0, rtol=1e-10, atol=0)


@pytest.mark.parametrize("model", ["elements", "modal"])
def test_tolerance_path_equals_the_single_path_for_both_damping_models(model):
    """The error-free draw of the tolerance path against dynamic_load_factor of the same
    tooth-pair mesh, for the element dampers and for modal damping (the paths once took
    different damping models): the same linear model and phasors, so round-off (1e-10)."""
    import dataclasses

    s = hm.load_scenario("seed_table")
    if model == "modal":
        s = s.replace(damping=dataclasses.replace(s.damping, model="modal",
                                                  modal_ratios=(0.03,)))
    v = variant_scenario(s, 6, None, 3, 16)
    kv, _ = pitch_error_kv(v, SPEEDS)
    single = hm.dynamic_load_factor(v, SPEEDS, excitation=hm.tooth_pair_mesh(v), bearings=False)
    np.testing.assert_allclose(kv, single.kv, rtol=1e-10)
