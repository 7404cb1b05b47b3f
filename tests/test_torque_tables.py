"""LTCA tables at several torques in one CSV (a ``torque_nm`` column), checked against a
hand-made table.

- Each torque's rows are sampled here from a known Fourier series of degree 3, so their fit
  must return its coefficients (least squares is exact for such a table: 1e-12);
- one file with a torque_nm column gives what one file per torque gives (the reader's second
  route);
- negative torques are coast rows: the coast flank's mesh comes from them alone (never from
  the drive rows across the float band);
- the mesh point and the line of action are read (mm -> m), carried per torque and
  interpolated (PCHIP through two points is the straight line);
- bad rows: each error names the file, the line, the column, the value and the range.
"""

from __future__ import annotations

import numpy as np
import pytest

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.load_dependence import torque_tables
from hypoid_mbs.mesh.lte_table import read_lte_table, read_torque_tables

Z_P = 11
K_BAR = 2.5e8
PHASES = np.linspace(0.0, 360.0, 24, endpoint=False)
# torque -> (amplitudes um, phases rad, stiffness N/m, mesh point mm, line of action)
TABLES = {
    -1000.0: ((1.5, 0.5, 0.2), (0.1, 0.7, -0.4), 2.3e8, (40.0, -30.0, 60.0), (0.0, 0.6, 0.8)),
    500.0: ((1.0, 0.4, 0.1), (0.0, 0.3, 0.6), 2.2e8, (41.0, -31.0, 61.0), (0.6, 0.0, 0.8)),
    2500.0: ((3.0, 0.2, 0.3), (0.2, -0.3, 1.0), 2.6e8, (43.0, -33.0, 59.0), (0.8, 0.0, 0.6)),
}
HEAD = ("torque_nm,phase_deg,lte_um,stiffness_n_per_m,mesh_point_x_mm,mesh_point_y_mm,"
        "mesh_point_z_mm,line_of_action_x,line_of_action_y,line_of_action_z")


def _lte(amplitudes, phases) -> np.ndarray:
    x = np.radians(PHASES)
    return sum(a * np.cos((n + 1) * x + p)
               for n, (a, p) in enumerate(zip(amplitudes, phases, strict=True)))


def _rows(torque, amplitudes, phases, k, point, line) -> list[str]:
    return [f"{torque:g},{p:.6f},{v:.12f},{k:.6e}," + ",".join(f"{x:g}" for x in point)
            + "," + ",".join(f"{x:g}" for x in line)
            for p, v in zip(PHASES, _lte(amplitudes, phases), strict=True)]


def _write(path, tables=TABLES, interleave=False) -> str:
    blocks = [_rows(t, *v) for t, v in tables.items()]
    if interleave:  # row order between torques is free
        body = [r for group in zip(*blocks, strict=True) for r in group]
    else:
        body = [r for b in blocks for r in b]
    path.write_text("# LTCA export, three loads\n" + "\n".join([HEAD, *body]) + "\n")
    return str(path)


@pytest.mark.parametrize("interleave", [False, True])
def test_one_file_gives_each_torque_s_table(tmp_path, interleave):
    path = _write(tmp_path / "ltca.csv", interleave=interleave)
    read = read_torque_tables(path, Z_P)
    assert sorted(read) == sorted(TABLES)
    tables = torque_tables(path, Z_P, K_BAR, harmonics=3)
    np.testing.assert_array_equal(tables.torques_nm, [-1000.0, 500.0, 2500.0])
    for i, (t, (amps, phases, k, point, line)) in enumerate(sorted(TABLES.items())):
        # the fit returns the series the rows were sampled from (printed to 1e-12 um)
        expected = 1e-6 * np.array(amps) * np.exp(1j * np.array(phases))
        np.testing.assert_allclose(tables.coefficients[i], expected, rtol=1e-9, atol=1e-17)
        assert tables.mean_stiffness[i] == pytest.approx(k, rel=1e-12)
        np.testing.assert_allclose(read[t].mesh_point, np.tile(1e-3 * np.array(point),
                                                               (PHASES.size, 1)))
        np.testing.assert_allclose(read[t].line_of_action, np.tile(line, (PHASES.size, 1)))


def test_one_file_equals_one_file_per_torque(tmp_path):
    together = torque_tables(_write(tmp_path / "all.csv"), Z_P, K_BAR)
    paths = {}
    for t, v in TABLES.items():
        p = tmp_path / f"t{t:g}.csv"
        p.write_text("\n".join([HEAD.removeprefix("torque_nm,")]
                               + [r.split(",", 1)[1] for r in _rows(t, *v)]) + "\n")
        paths[t] = p
    apart = torque_tables(paths, Z_P, K_BAR)
    np.testing.assert_array_equal(together.coefficients, apart.coefficients)
    np.testing.assert_array_equal(together.mean_stiffness, apart.mean_stiffness)
    np.testing.assert_array_equal(together.mesh_points, apart.mesh_points)


def test_coast_rows_are_the_coast_flank(tmp_path):
    tables = torque_tables(_write(tmp_path / "ltca.csv"), Z_P, K_BAR, harmonics=3)
    coast = tables.excitation(-1000.0)
    assert coast.flank == "coast"
    np.testing.assert_array_equal(coast.coefficients, tables.coefficients[0])
    drive = tables.excitation(1500.0)
    assert drive.flank == "drive"
    # PCHIP through the two drive tables is their straight line (round-off)
    np.testing.assert_allclose(drive.coefficients,
                               0.5 * (tables.coefficients[1] + tables.coefficients[2]),
                               rtol=1e-12, atol=1e-18)
    # the mesh point and line of action, carried and interpolated the same way
    np.testing.assert_allclose(tables.mesh_point(1500.0), 1e-3 * np.array([42.0, -32.0, 60.0]),
                               rtol=1e-12)
    mid = np.array([0.7, 0.0, 0.7])
    np.testing.assert_allclose(tables.line_of_action(1500.0), mid / np.linalg.norm(mid),
                               rtol=1e-12)
    # Torques between the flanks' tables, or beyond a flank's range, are refused; a coast
    # torque is never taken from the drive rows, even when extrapolating.
    for t in (-500.0, 100.0, 3000.0):
        with pytest.raises(HypoidInputError, match="torques_nm"):
            tables.excitation(t)
    wide = torque_tables(_write(tmp_path / "ltca.csv"), Z_P, K_BAR, harmonics=3,
                         extrapolate=True)
    np.testing.assert_array_equal(wide.excitation(-200.0).coefficients, tables.coefficients[0])
    only_drive = {t: v for t, v in TABLES.items() if t > 0}
    drive_tables = torque_tables(_write(tmp_path / "d.csv", only_drive), Z_P, K_BAR,
                                 extrapolate=True)
    with pytest.raises(HypoidInputError, match="no coast-flank table"):
        drive_tables.excitation(-1000.0)
    with pytest.raises(HypoidInputError, match="float"):  # not extrapolated to T = 0
        wide.excitation(0.0)


def _bad(tmp_path, edit) -> str:
    text = (tmp_path / "ok.csv")
    _write(text)
    lines = text.read_text().splitlines()
    edit(lines)
    bad = tmp_path / "bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    return str(bad)


def test_bad_rows_name_file_line_column_value_and_range(tmp_path):
    # line 5 of the file = the 3rd data row (line 1 a comment, line 2 the header)
    def zero_torque(lines):
        lines[4] = "0" + lines[4][lines[4].index(","):]

    path = _bad(tmp_path, zero_torque)
    with pytest.raises(HypoidInputError) as e:
        read_torque_tables(path, Z_P)
    msg = str(e.value)
    assert path in msg and "line 5, column torque_nm" in msg and "0.0" in msg
    assert "1e-06 <= |T_L| <= 1e+06" in msg and "float" in msg

    def long_line(lines):
        cells = lines[6].split(",")
        cells[-1] = "0.9"
        lines[6] = ",".join(cells)

    path = _bad(tmp_path, long_line)
    with pytest.raises(HypoidInputError, match=r"line 7, column line_of_action_x..z.*unit "
                                               r"vector \(length 1 \+- 0.001\)"):
        read_torque_tables(path, Z_P)

    def far_point(lines):
        cells = lines[3].split(",")
        cells[5] = "2e4"
        lines[3] = ",".join(cells)

    with pytest.raises(HypoidInputError, match=r"line 4, column mesh_point_y_mm.*20000.*"
                                               r"\+-10000 mm"):
        read_torque_tables(_bad(tmp_path, far_point), Z_P)

    def few_rows(lines):
        del lines[2:2 + 20]  # the coast table keeps 4 of its 24 rows

    with pytest.raises(HypoidInputError, match=r"torque_nm = -1000\).*at least 8"):
        read_torque_tables(_bad(tmp_path, few_rows), Z_P)


def test_header_errors(tmp_path):
    def no_z(lines):
        lines[1] = lines[1].replace("mesh_point_z_mm", "mesh_point_q")

    with pytest.raises(HypoidInputError, match="mesh_point_q"):
        read_torque_tables(_bad(tmp_path, no_z), Z_P)
    part = tmp_path / "part.csv"
    part.write_text("torque_nm,phase_deg,lte_um,mesh_point_x_mm\n" + "\n".join(
        f"500,{x},{np.cos(np.radians(x))},40" for x in PHASES) + "\n")
    with pytest.raises(HypoidInputError, match="line 1 header.*all three of mesh_point_x_mm"):
        read_torque_tables(part, Z_P)
    p = tmp_path / "one.csv"
    p.write_text("phase_deg,lte_um\n" + "\n".join(f"{x},{np.cos(np.radians(x))}"
                                                 for x in PHASES) + "\n")
    with pytest.raises(HypoidInputError, match="a column torque_nm"):
        read_torque_tables(p, Z_P)
    # ... and a single-load reader points a torque_nm table to the torque tables
    with pytest.raises(HypoidInputError, match="torque_nm.*--mesh tables"):
        read_lte_table(_write(tmp_path / "ltca.csv"), Z_P)


def test_map_command_reads_one_torque_table(tmp_path, seed):
    from click.testing import CliRunner

    from hypoid_mbs.cli.main import main
    from hypoid_mbs.geometry.hypoid import hypoid_geometry

    # the model now meshes at the tables' point and line of action: give the seed's own
    # (mean point, drive n at T > 0, coast n_c at T < 0), as an LTCA export of it would
    geo = hypoid_geometry(seed)
    point = tuple(1e3 * geo.mean_point)
    physical = {t: (*v[:3], point, tuple(geo.line_of_action if t > 0 else
                                         geo.coast_line_of_action))
                for t, v in TABLES.items()}
    path = _write(tmp_path / "ltca.csv", physical)
    r = CliRunner().invoke(main, ["map", "seed", "--mesh", "tables", "--table", path,
                                  "--torques", "-1000,500,2500", "--points", "20",
                                  "--plot", str(tmp_path / "m.png"), "--no-record"])
    assert r.exit_code == 0, r.output
    rows = [x.split() for x in r.output.splitlines()
            if x.strip().startswith(("-1000.0", "500.0", "2500.0"))]
    assert [x[1] for x in rows] == ["coast", "drive", "drive"]
