"""Outputs of the 14-DOF analytic solver: the dynamic transmission error against the 10-DOF
DTE solver in the exact limit (tilts locked), and the ``sixdof`` recording read back with
rerun's reader (series bit for bit against the result arrays, the static bearing-force
arrows against the members' force balance, the review, the command's recording options)."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

from hypoid_mbs.cli.main import main
from hypoid_mbs.model.six_dof_model import frame_matrix, point_layout
from hypoid_mbs.outputs.recording.six_dof import (
    COMMAND,
    arrow_scale_n_per_mm,
)
from hypoid_mbs.outputs.review import read_entities, review
from hypoid_mbs.parameters.scenario import load_scenario
from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve
from hypoid_mbs.solvers.analytic.transmission_error import transmission_error

SEED = load_scenario("seed")
SPEEDS = np.linspace(300.0, 12000.0, 400)


def test_tilts_locked_dte_equals_the_ten_dof_transmission_error():
    """The 14-DOF D_h = h^T X_h (direct phasors, complex modes of the constrained system)
    against the 10-DOF solver's D_h = c_h + P_h / (k_bar + i w c) (another formula, another
    modal basis) on the same speeds: both exact, so they differ by round-off only, the
    dynamic stiffness's conditioning (~1e4 near resonance) times eps: 1e-10 of max |D_h|."""
    ten = transmission_error(SEED, SPEEDS)
    six = six_dof_curve(SEED, SPEEDS, layout=point_layout(SEED, (0.004, 0.15)),
                        lock_tilts=True, bearings=False, refine_dte=True).dte
    np.testing.assert_array_equal(six.harmonics, ten.harmonics)
    np.testing.assert_allclose(six.phasors, ten.phasors, rtol=0,
                               atol=1e-10 * np.abs(ten.phasors).max())
    np.testing.assert_allclose(six.lte_coefficients, ten.lte_coefficients, rtol=1e-14)
    assert six.lambda_g == ten.lambda_g
    # the DTE is no copy of the LTE: the dynamics move it by more than the tolerance
    assert np.abs(six.phasors - six.lte_coefficients).max() > 1e-3 * np.abs(
        six.lte_coefficients).max()
    # The peaks resolved between the speeds: the same modes (to round-off), so the same
    # refinement grids; each order's peak equals the 10-DOF one to 1e-9 (round-off above),
    # at a speed within 1e-6 rpm, and lies above the grid's own maximum.
    for i in range(ten.harmonics.size):
        (a6, n6), (a10, n10) = six.peak(i), ten.peak(i)
        assert a6 == pytest.approx(a10, rel=1e-9)
        assert n6 == pytest.approx(n10, abs=1e-6)
        assert a6 >= 1e6 * np.abs(six.phasors[:, i]).max()


def test_recorded_series_are_the_result_arrays_bit_for_bit(final_drive_recording):
    """Scalars are stored as float64: what comes back is the arrays handed in, exactly. The
    peak force is the factor times the static force's magnitude (the same float64 product)."""
    path, _, _, curve, ten = final_drive_recording
    data = read_entities(path, {"kv/analytic", "kv/ten_dof", "bearing_force/peak_n",
                                "bearing_force/factor", "misalignment/translation_um",
                                "dte/amplitude_um"})
    names = list(curve.bearing_kv)
    assert len(names) == 4  # final_drive: two bearings per member
    n_b = curve.bearing_resolved(names[0])[0]
    factor = np.column_stack([curve.bearing_resolved(b)[1] for b in names])
    static = np.array([np.linalg.norm(curve.static_bearing_forces[b][:3]) for b in names])
    assert np.array_equal(data["bearing_force/factor"].matrix(), factor)
    assert np.array_equal(data["bearing_force/peak_n"].matrix(), factor * static)
    # Kv with its peaks resolved between the speeds (what the summary's maximum is of)
    assert np.array_equal(data["kv/analytic"].scalars(), curve.resolved()[1])
    assert np.array_equal(data["kv/ten_dof"].scalars(), ten.resolved()[1])
    assert np.array_equal(data["misalignment/translation_um"].matrix(),
                          1e6 * curve.misalignment_amplitude[:, :3])
    assert np.array_equal(data["dte/amplitude_um"].matrix(), 1e6 * np.abs(curve.dte.phasors))
    # on the pinion-speed timeline, one row per speed
    speed = data["bearing_force/peak_n"].indexes["speed (rpm)"]
    assert np.array_equal(speed, np.rint(n_b).astype(np.int64))
    speed = data["dte/amplitude_um"].indexes["speed (rpm)"]
    assert np.array_equal(speed, np.rint(curve.speeds_rpm).astype(np.int64))


def test_static_force_arrows_balance_the_mesh_force(final_drive_recording):
    """The arrows read back (times their stated scale) are the bearings' static loads on the
    housing; the shafts carry torque only, so per member they sum to the static mesh force
    F_n_bar along the line of action, equal and opposite on pinion and gear (Newton's third
    law through the mesh: an independent check of the arrows' direction and scale), and
    their moments about the mean point place the bearing points. The vectors are stored as
    float32: 1e-6 relative."""
    path, _, model, curve, _ = final_drive_recording
    vectors = np.array(read_entities(path, {"world/bearings/static_force"},
                                     "Arrows3D:vectors")["world/bearings/static_force"]
                       .values[-1], dtype=float)
    points = np.array(read_entities(path, {"world/bearings"}, "Points3D:positions")
                      ["world/bearings"].values[-1], dtype=float)
    largest = max(np.linalg.norm(f[:3]) for f in curve.static_bearing_forces.values())
    forces = vectors * arrow_scale_n_per_mm(model, largest) * 1e3  # m of arrow -> N
    n_p = len(model.bearings["pinion"])
    pinion, gear = forces[:n_p].sum(axis=0), forces[n_p:].sum(axis=0)
    f_bar = curve.static_mesh_force
    n = model.geometry.line_of_action
    np.testing.assert_allclose(pinion, -gear, rtol=0, atol=1e-6 * f_bar)
    np.testing.assert_allclose(abs(pinion @ n), f_bar, rtol=1e-6)
    np.testing.assert_allclose(np.cross(pinion, n), 0.0, atol=1e-6 * f_bar)
    # Moments about the mean point P, where the mesh force acts: the bearings' forces at the
    # recorded points and their own moments (bearing frame -> global) balance the shaft
    # torque, which is along the member's axis, so nothing is left across it. This places
    # the points: a bearing drawn elsewhere on (or off) the axis leaves a moment of
    # F * offset. float32 points and arrows: 1e-5 of F_n_bar times the bearing span.
    geo = model.geometry
    for member, rows in (("pinion", slice(0, n_p)), ("gear", slice(n_p, None))):
        frame = getattr(geo, member)
        r = frame_matrix(frame)
        own = sum(r @ curve.static_bearing_forces[b.name][3:] for b in model.bearings[member])
        moment = np.cross(points[rows] - geo.mean_point, forces[rows]).sum(axis=0) + own
        across = moment - (moment @ frame.axis) * frame.axis
        span = np.ptp(points[rows] @ frame.axis) + np.linalg.norm(geo.mean_point - frame.center)
        assert np.linalg.norm(across) < 1e-5 * f_bar * span, member
        # the points lie on the member's axis (distance from the line through O)
        off = (points[rows] - frame.center) - np.outer(
            (points[rows] - frame.center) @ frame.axis, frame.axis)
        np.testing.assert_allclose(off, 0.0, atol=1e-6)


def test_review_accepts_the_recording(final_drive_recording):
    """review proves the file whole (every chunk decodes, the data digest matches) and checks
    the summary's max Kv against the recorded kv/analytic series bit for bit."""
    path, s, _, curve, _ = final_drive_recording
    back = review(path)
    assert back.command == COMMAND and back.scenario == s.name
    assert back.kv_analytic == curve.kv_max
    assert back.static_mesh_force_n == curve.static_mesh_force


def test_sixdof_command_records_and_honours_no_record(tmp_path):
    """``--record-dir`` writes the file the message names; ``--no-record`` writes none."""
    args = ["sixdof", "final_drive", "--no-exudyn", "--from", "1000", "--to", "6000",
            "--points", "40", "--plot", str(tmp_path / "p.png")]
    out = CliRunner().invoke(main, [*args, "--record-dir", str(tmp_path / "rec")])
    assert out.exit_code == 0, out.output
    files = list((tmp_path / "rec").glob("*.rrd"))
    assert len(files) == 1 and str(files[0]) in out.output
    assert "h = 1:" in out.output and "peaks resolved" in out.output  # the DTE is printed
    off = CliRunner().invoke(main, [*args, "--no-record", "--record-dir", str(tmp_path / "no")])
    assert off.exit_code == 0, off.output
    assert "recording: off" in off.output
    assert not (tmp_path / "no").exists() or not list((tmp_path / "no").glob("*.rrd"))


def test_refined_dte_peaks_with_gyroscopics_match_a_dense_grid():
    """With the spin on, the resonances move off the spin-free grids the refinement starts
    from: each order's refined peak (from a 60-speed grid) must still be the maximum a
    dense 0.3-rpm grid finds. A half-power width 2 zeta n is >= ~10 rpm for these modes, so
    the dense grid's error at a peak is <= (0.15 / 5)^2 / 2 ~ 5e-4: 1e-3 relative."""
    s = load_scenario("final_drive")
    coarse = six_dof_curve(s, np.linspace(300.0, 12000.0, 60), bearings=False,
                           refine_dte=True).dte
    dense = six_dof_curve(s, np.linspace(300.0, 12000.0, 39001), bearings=False).dte
    for i in range(coarse.harmonics.size):
        amp, at = coarse.peak(i)
        j = int(np.argmax(np.abs(dense.phasors[:, i])))
        assert amp == pytest.approx(1e6 * abs(dense.phasors[j, i]), rel=1e-3)
        assert at == pytest.approx(dense.speeds_rpm[j], abs=1.0)
