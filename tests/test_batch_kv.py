"""The stacked Kv solver of studies against the per-variant public path.

Same equations, different code (stacked numpy LAPACK against scipy's eigh/eig and the
complex-mode module; the mesh receptance in real arithmetic against the complex broadcast):
matrices equal to round-off, Kv curves and min Fn within 1e-12 of the static force (Kv ~ 1-2,
so ~1e-12 relative; both exact to round-off, observed ~1e-14), peaks at the same grid speeds.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import hypoid_mbs as hm
from hypoid_mbs.model.linear_model import linear_model
from hypoid_mbs.solvers.analytic.peaks import peak_indices
from hypoid_mbs.studies.batch_kv import _parameters, batch_kv, batch_matrices


def _variants():
    s = hm.load_scenario("seed")
    out = [s]
    rng = np.random.default_rng(5)
    for _ in range(5):
        st = dataclasses.replace(
            s.stiffness, mesh_mean=s.stiffness.mesh_mean * rng.uniform(0.7, 1.3),
            support_pinion=tuple(s.stiffness.support_pinion * rng.uniform(0.5, 2, 3)),
            support_gear=tuple(s.stiffness.support_gear * rng.uniform(0.5, 2, 3)))
        ms = dataclasses.replace(s.mass, gear_mass=s.mass.gear_mass * rng.uniform(0.8, 1.2),
                                 pinion_inertia=s.mass.pinion_inertia * rng.uniform(0.8, 1.2))
        dm = dataclasses.replace(s.damping, mesh_ratio=rng.uniform(0.02, 0.1))
        ex = dataclasses.replace(s.excitation,
                                 lte_amplitudes=tuple(np.array(s.excitation.lte_amplitudes)
                                                      * rng.uniform(0.5, 2, 3)),
                                 lte_phases=tuple(rng.uniform(-3, 3, 3)))
        out.append(s.replace(stiffness=st, mass=ms, damping=dm, excitation=ex))
    return out


def test_matrices_equal_the_linear_model():
    scen = _variants()
    M, K, C, c_mesh, m_e = batch_matrices(_parameters(scen))
    for b, s in enumerate(scen):
        model = linear_model(s)
        scale = np.max(np.abs(model.K))
        np.testing.assert_allclose(M[b], model.M, rtol=0, atol=1e-15 * np.max(model.M))
        np.testing.assert_allclose(K[b], model.K, rtol=0, atol=1e-13 * scale)
        np.testing.assert_allclose(C[b], model.C, rtol=0, atol=1e-13 * np.max(np.abs(model.C)))
        assert c_mesh[b] == pytest.approx(model.mesh_damping, rel=1e-14)


def test_kv_curves_equal_the_public_path():
    scen = _variants()
    n = np.linspace(100, 12000, 1000)  # as the example study: low speeds give multi-crest
    r = batch_kv(scen, n)  # waveforms, so all three extrema paths are taken
    for b, s in enumerate(scen):
        c = hm.dynamic_load_factor(s, n, bearings=False)
        np.testing.assert_allclose(r.kv[b], c.kv, rtol=0, atol=1e-12)
        np.testing.assert_allclose(r.fn_min[b] / c.static_mesh_force,
                                   c.fn_min / c.static_mesh_force, rtol=0, atol=1e-12)
        assert r.static_mesh_force[b] == pytest.approx(c.static_mesh_force, rel=1e-12)
        # the peaks on the study's grid (the public curve also refines them between grid
        # points; a study reports every path's outputs on its own grid)
        grid = peak_indices(c.kv)
        grid = grid[np.argsort(-c.kv[grid], kind="stable")]
        assert [p[0] for p in r.peaks[b]] == [float(x) for x in n[grid]]
        f = hm.modal_analysis(linear_model(s))
        np.testing.assert_allclose(r.frequencies_hz[b], [m.frequency_hz for m in f.elastic],
                                   rtol=1e-12)


def _modal(s, ratio=0.03):
    return s.replace(damping=dataclasses.replace(s.damping, model="modal",
                                                 modal_ratios=(ratio,)))

def _stacked_rows(model: str, outputs: list[str], peaks: int, points: int):
    """(study, values, rows) of a two-input study of the seed (mesh stiffness, gear mass) on
    500-9000 rpm, its three variants solved on the stacked path (asserted), for the element
    dampers or modal damping."""
    from hypoid_mbs.studies.study_file import study_from_dict
    from hypoid_mbs.studies.variants import evaluate_batch, uses_batches

    study = study_from_dict({
        "name": "stacked", "base_scenario": "seed",
        "design": {"method": "monte_carlo", "samples": 3, "seed": 3},
        "solver": {"name": "analytic", "from_rpm": 500.0, "to_rpm": 9000.0, "points": points},
        "outputs": {"names": outputs, "peaks": peaks},
        "parameters": [
            {"key": "stiffness.mean_mesh_stiffness_n_per_m", "distribution": "uniform",
             "low": 2.0e8, "high": 3.0e8},
            {"key": "mass.gear_mass_kg", "distribution": "uniform", "low": 12.0, "high": 18.0}],
    })
    if model == "modal":
        study = dataclasses.replace(study, base=_modal(study.base))
    assert uses_batches(study)
    values = np.array([[2.2e8, 13.0], [2.5e8, 15.0], [2.9e8, 17.5]])
    return study, values, evaluate_batch(study, [0, 1, 2], values, [0, 0, 0])



@pytest.mark.parametrize("model", ["elements", "modal"])
def test_study_rows_equal_the_single_path_for_both_damping_models(model):
    """A study's stacked rows against dynamic_load_factor of each variant's own scenario
    (the public single path): the grid maximum, its speed, min Fn and the peaks. Both are
    exact to round-off (see the module docstring), so 1e-12 on Kv ~ 1.1; with modal damping
    the stacked path once used the element dampers instead (max Kv 1.0952 against 1.0938)."""
    from hypoid_mbs.studies.inputs import set_inputs

    study, values, rows = _stacked_rows(model, ["max_kv", "speed_of_max_kv_rpm", "min_fn_n"],
                                        peaks=2, points=300)
    n = np.linspace(500.0, 9000.0, 300)
    for row, v in zip(rows, values, strict=True):
        assert row["status"] == "ok", row["message"]
        s = set_inputs(study.base, {p.targets[0]: x for p, x in
                                    zip(study.parameters, v, strict=True)})
        assert s.damping.model == model
        c = hm.dynamic_load_factor(s, n, bearings=False)
        i = int(np.argmax(c.kv))
        assert row["max_kv"] == pytest.approx(c.kv[i], rel=0, abs=1e-12)
        assert row["speed_of_max_kv_rpm"] == n[i]
        assert row["min_fn_n"] == pytest.approx(np.min(c.fn_min),
                                                abs=1e-12 * c.static_mesh_force)
        # peak column k holds one resonance (mode, harmonic) in every variant (peak_columns):
        # whichever grid peak it took, its height is the single path's Kv at that grid peak
        grid = set(peak_indices(c.kv).tolist())
        for k in range(2):
            (j,) = np.flatnonzero(n == row[f"peak{k + 1}_speed_rpm"])
            assert j in grid
            assert row[f"peak{k + 1}_kv"] == pytest.approx(c.kv[j], rel=0, abs=1e-12)


def test_modal_damping_matrix_and_ratios_as_the_single_model():
    """The stacked modal damping matrix equals linear_model's, and each elastic mode gets
    the entered ratio back from the stacked complex modes (Caughey damping decouples them:
    zeta_j = -Re lambda / |lambda| exactly, up to eig round-off)."""
    from hypoid_mbs.studies.batch_kv import modal_damping

    scen = [_modal(s, r) for s, r in zip(_variants(), (0.01, 0.03, 0.05, 0.08, 0.1, 0.2),
                                         strict=True)]
    from hypoid_mbs.model.elastic_modes import elastic_subspace
    from hypoid_mbs.model.linear_model import chain_rotation

    p = _parameters(scen)
    M, K, C, c_mesh, _ = batch_matrices(p)
    lam, phi_e = elastic_subspace(M, K, chain_rotation(p["lp"], p["lg"], M))
    modal_damping(scen, M, lam, phi_e, C, c_mesh)
    for b, s in enumerate(scen):
        model = linear_model(s)
        np.testing.assert_allclose(C[b], model.C, rtol=0, atol=1e-12 * np.max(np.abs(model.C)))
        assert c_mesh[b] == model.mesh_damping == 0.0
        ce = np.swapaxes(phi_e[b], 0, 1) @ C[b] @ phi_e[b]
        np.testing.assert_allclose(ce, np.diag(2 * s.damping.modal_ratios[0] * np.sqrt(lam[b])),
                                   rtol=0, atol=1e-12 * np.max(np.abs(ce)))


def test_wide_frequency_span_takes_the_stacked_path():
    """Soft pinion supports put the frequency span between 1e4 (where the stacked solver's
    old eigenvalue threshold gave up) and the 1e6 the single model accepts: both paths now
    find the rigid-body mode from the kinematics, so the stacked curve is computed and
    equals the single path's."""
    s = hm.load_scenario("seed")
    soft = s.replace(stiffness=dataclasses.replace(s.stiffness, support_pinion=(1.0, 1.2, 0.9)))
    f = [m.frequency_hz for m in hm.modal_analysis(linear_model(soft)).elastic]
    assert 1e4 < f[-1] / f[0] < 1e6
    n = np.linspace(100, 12000, 500)
    # two eigen-solvers (stacked numpy, scipy) agree on the slowest mode's omega^2 to
    # ~eps (f_max/f_min)^2 relative (model.elastic_modes), here ~5e-7; Kv no closer
    tol = np.finfo(float).eps * (f[-1] / f[0]) ** 2
    for x in (soft, _modal(soft)):
        r = batch_kv([x, s], n)
        c = hm.dynamic_load_factor(x, n, bearings=False)
        np.testing.assert_allclose(r.kv[0], c.kv, rtol=0, atol=tol)
        np.testing.assert_allclose(r.frequencies_hz[0], f, rtol=tol)


def test_a_variant_beyond_the_span_is_refused_by_the_per_variant_path():
    """Beyond the single model's span the stacked solve declines the batch (ArithmeticError)
    and the study's rows come from the per-variant path: the refusal on its own row."""
    from hypoid_mbs.studies.study_file import study_from_dict
    from hypoid_mbs.studies.variants import evaluate_batch

    study = study_from_dict({
        "name": "span", "base_scenario": "seed",
        "design": {"method": "monte_carlo", "samples": 2, "seed": 3},
        "solver": {"name": "analytic", "from_rpm": 500.0, "to_rpm": 9000.0, "points": 50},
        "outputs": {"names": ["max_kv"], "peaks": 0},
        "parameters": [{"key": "stiffness.support_stiffness_pinion_n_per_m",
                        "distribution": "uniform", "low": 1e-6, "high": 2e8}],
    })
    s = study.base
    tiny = s.replace(stiffness=dataclasses.replace(s.stiffness, support_pinion=(1e-6,) * 3))
    with pytest.raises(ArithmeticError):
        batch_kv([tiny, s], np.linspace(500.0, 9000.0, 50))
    rows = evaluate_batch(study, [0, 1], np.array([[1e-6], [2e8]]), [0, 0])
    assert rows[0]["status"] == "input refused" and "support" in rows[0]["message"]
    assert rows[1]["status"] == "ok" and rows[1]["max_kv"] > 1.0


@pytest.mark.parametrize("model", ["elements", "modal"])
def test_bearing_factors_equal_the_public_path(model):
    """The stacked bearing factors (the largest max_t |F_b| / |F_b_bar| over the grid) against
    dynamic_load_factor's bearing factors of each variant at the same speeds (complex modes
    of the full model by scipy, the complex broadcast, norm_max on every speed). Both are
    exact to round-off (norm_max refines to round-off; the stacked path refines only the
    speeds whose upper bound reaches its variant's lower bound, which cannot drop the
    maximum), so 1e-10 on factors ~1.1 is far above the ~1e-14 observed and far below any
    modelling change: with modal damping a support damper left in (the per-variant model has
    none) moves the factors by 4e-6 to 8e-5. 1000 speeds over the whole range, as the
    example study."""
    scen = _variants() if model == "elements" else [_modal(s, r) for s, r in
                                                    zip(_variants(), (0.01, 0.03, 0.05, 0.08,
                                                                      0.1, 0.2), strict=True)]
    n = np.linspace(100, 12000, 1000)
    r = batch_kv(scen, n, bearings=True)
    plain = batch_kv(scen, n)
    assert plain.bearing_kv == {}
    np.testing.assert_array_equal(r.kv, plain.kv)  # the mesh row is unchanged by the rows
    for b, s in enumerate(scen):
        c = hm.dynamic_load_factor(s, n)
        assert set(r.bearing_kv) == set(c.bearing_kv) == {"pinion", "gear"}
        for member, kv in c.bearing_kv.items():
            assert r.bearing_kv[member][b] == pytest.approx(np.max(kv), rel=0, abs=1e-10)
            assert np.max(kv) > 1.0  # a dynamic part is present: the test can see a change


@pytest.mark.parametrize("model", ["elements", "modal"])
def test_study_with_bearing_factors_takes_the_stacked_path(model):
    """A study asking for bearing factors is now solved stacked (uses_batches), and its rows
    equal the per-variant path's rows (evaluate_variant: dynamic_load_factor per variant) to
    round-off, every output column; 1e-10 as above."""
    from hypoid_mbs.studies.variants import evaluate_variant

    names = ["max_kv", "speed_of_max_kv_rpm", "min_fn_n", "bearing_factor_pinion",
             "bearing_factor_gear"]
    study, values, rows = _stacked_rows(model, names, peaks=0, points=400)
    for i, (row, v) in enumerate(zip(rows, values, strict=True)):
        single = evaluate_variant(study, i, v, 0)
        assert row["status"] == single["status"] == "ok", (row["message"], single["message"])
        assert set(row) == set(single)
        for name in names:
            scale = abs(single["min_fn_n"]) if name == "min_fn_n" else 1.0
            assert row[name] == pytest.approx(single[name], rel=0, abs=1e-10 * max(scale, 1.0))
        assert single["bearing_factor_gear"] > 1.0
