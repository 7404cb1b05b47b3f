"""Loaded transmission error from a CSV table, fitted to a few mesh harmonics.

Loaded-tooth-contact software (e.g. Gleason CAGE / T900, Romax, KISSsoft) exports the LTE
over one mesh cycle. The table here is a CSV file with a header row naming the columns with
their units:

* the angle: ``phase_deg`` (mesh phase, 360 deg per mesh cycle) or ``roll_angle_deg``
  (pinion roll angle, 360/z_p deg per mesh cycle); the angles increase and span one mesh
  cycle, either closed (last row = first + period, taken as a repeat of the first) or open
  (the wrap-around gap no wider than 1.5 times the widest step); ``period_deg`` overrides
  the period in the angle column's own unit;
* ``lte_um``: the loaded transmission error along the line of action (um; + = material
  missing, unloading the mesh, as in :mod:`hypoid_mbs.mesh.excitation`);
* optionally ``stiffness_n_per_m``: the mesh stiffness k(phi); its mean becomes k_bar (the
  analytic solver keeps k constant: a loaded TE already contains k(phi) under load).

* optionally the mesh point ``mesh_point_x_mm, mesh_point_y_mm, mesh_point_z_mm`` and the
  line of action ``line_of_action_x, line_of_action_y, line_of_action_z`` (a unit vector per
  row, to 1e-3: exported cosines are rounded), in the frame of
  :mod:`hypoid_mbs.geometry.pitch_cones` (gear axis Z, pinion axis X, offset along Y), all
  three of a group or none; the line of action is the direction of the mesh force on the
  gear (as the geometry's n: toward the gear's pitch-line velocity on the drive flank,
  backwards on the coast flank). The mesh point is the geometry's mean point's counterpart
  (mm in the file, m inside). Their means over the cycle become, per torque, the point and
  direction the linear model builds its mesh vector from (lever arms (r x n) . axis about
  each member's axis: :func:`hypoid_mbs.model.linear_model.linear_model`).

Lines starting with ``#`` are comments. At least 8 data rows, numbers only.

**Tables at several torques in one file** (:func:`read_torque_tables`): the same columns
plus ``torque_nm``, the load torque T_L on the output at which each row was computed
(> 0: drive flank, < 0: coast flank; |T_L| within load_torque_nm's range). The rows of each
torque form one table over one mesh cycle, checked as above; row order between torques is
free, within a torque the angles increase.

The LTE is fitted by least squares to LTE(phi) = a_0 + Re sum_{n=1..H} c_n e^{i n phi}
(exact for a table sampled from a Fourier series of degree <= H, uniform or not). By default
H is the smallest order whose fit holds >= 99.9 % of the table's variance about its mean; the
constant a_0 does not excite the drive (it only shifts the static deflection) and is dropped.
The fit becomes the solvers' :class:`MeshExcitation` in :mod:`hypoid_mbs.mesh.excitation`
(``table_excitation``).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.parameters.scenario import Excitation, Load, Stiffness, read_text_file

ANGLE_COLUMNS = ("phase_deg", "roll_angle_deg")
LTE_COLUMN = "lte_um"
STIFFNESS_COLUMN = "stiffness_n_per_m"
MESH_POINT_COLUMNS = ("mesh_point_x_mm", "mesh_point_y_mm", "mesh_point_z_mm")
LINE_OF_ACTION_COLUMNS = ("line_of_action_x", "line_of_action_y", "line_of_action_z")
TORQUE_COLUMN = "torque_nm"
KNOWN_COLUMNS = (*ANGLE_COLUMNS, LTE_COLUMN, STIFFNESS_COLUMN, *MESH_POINT_COLUMNS,
                 *LINE_OF_ACTION_COLUMNS)
MAX_MESH_POINT_MM = 1e4  # a mesh point within 10 m of the origin: any gear set fits
UNIT_TOLERANCE = 1e-3  # |line of action| = 1 to the rounding of exported cosines
MIN_ROWS = 8
DEFAULT_VARIANCE = 0.999
# The last row repeats the first when it lies within this fraction of the smallest angle step
# of first + period (exported tables round the angles, e.g. 360/11 deg to 6 decimals).
CLOSED_TOLERANCE = 0.01
OPEN_GAP_FACTOR = 1.5  # an open table's wrap gap may be at most this times its widest step


@dataclass(frozen=True)
class LteTable:
    """A checked table over one mesh cycle (SI: mesh phase in rad, LTE in m)."""

    source: str
    angle_column: str
    phase: np.ndarray  # mesh phase phi (rad), increasing, within one period, duplicate dropped
    lte: np.ndarray  # m
    stiffness: np.ndarray | None  # N/m
    mesh_point: np.ndarray | None = None  # (N, 3) m, if the table gives it
    line_of_action: np.ndarray | None = None  # (N, 3) unit, if the table gives it


@dataclass(frozen=True)
class LteFit:
    """Least-squares Fourier fit of an LTE table."""

    table: LteTable
    coefficients: np.ndarray  # complex c_n, n = 1..H (m)
    mean_lte: float  # a_0 (m), dropped from the excitation
    retained_variance: float  # fraction of the table's variance held by the H harmonics
    mean_stiffness: float | None  # mean of the stiffness column (N/m), if any

    @property
    def harmonics_used(self) -> int:
        return len(self.coefficients)


def _error(source: str, field: str, value: object, allowed: str) -> HypoidInputError:
    return HypoidInputError(field, value, allowed, source)


def _parse(path: str | Path, known: tuple[str, ...]):
    """The header and the numeric rows of a CSV table: (source, column names, angle column,
    [(file line, row)], values (rows, columns)); each error names the file, line, column and
    value."""
    path = Path(path)
    src = str(path)
    if not path.is_file():
        raise _error(src, "excitation.lte_table_csv", src, "an existing CSV file")
    text = read_text_file(path, "excitation.lte_table_csv")  # UTF-8, BOM accepted
    lines = [(i + 1, row) for i, row in enumerate(csv.reader(io.StringIO(text, newline="")))
             if row and not row[0].lstrip().startswith("#")
             and any(c.strip() for c in row)]
    if not lines:
        raise _error(src, "header", "<empty>", "a header row: " + ", ".join(known))
    header_line, header = lines[0]
    names = [c.strip().lower() for c in header]
    unknown = [n for n in names if n not in known]
    if unknown:
        hint = (" (a table at several torques, with torque_nm, is read as LTCA tables: "
                "hypoid-mbs map --mesh tables --table FILE)" if unknown[0] == TORQUE_COLUMN
                else "")
        raise _error(src, f"line {header_line} header", unknown[0],
                     "column names with units: one of " + ", ".join(known) + hint)
    angle = [n for n in names if n in ANGLE_COLUMNS]
    if len(angle) != 1:
        raise _error(src, f"line {header_line} header", header,
                     "exactly one angle column: phase_deg or roll_angle_deg")
    if LTE_COLUMN not in names:
        raise _error(src, f"line {header_line} header", header, "a column lte_um")
    if len(set(names)) != len(names):
        raise _error(src, f"line {header_line} header", header, "each column once")
    for group in (MESH_POINT_COLUMNS, LINE_OF_ACTION_COLUMNS):
        if any(c in names for c in group) and not all(c in names for c in group):
            raise _error(src, f"line {header_line} header", header,
                         "all three of " + ", ".join(group) + " or none")
    rows = lines[1:]
    data = np.empty((len(rows), len(names)))
    for r, (line, row) in enumerate(rows):
        if len(row) != len(names):
            raise _error(src, f"line {line}", row, f"{len(names)} values ({', '.join(names)})")
        for c, text in enumerate(row):
            try:
                v = float(text)
            except ValueError:
                raise _error(src, f"line {line}, column {names[c]}", text,
                             "a number") from None
            if not math.isfinite(v):
                raise _error(src, f"line {line}, column {names[c]}", text,
                             "a finite number (no NaN or inf)")
            data[r, c] = v
    return src, names, angle[0], rows, data


def read_lte_table(path: str | Path, teeth_pinion: int,
                   period_deg: float | None = None) -> LteTable:
    """Read and check an LTE table; each error names the row (file line), column and value."""
    src, names, angle, rows, data = _parse(path, KNOWN_COLUMNS)
    return _cycle(src, names, angle, rows, data, teeth_pinion, period_deg)


def read_torque_tables(path: str | Path, teeth_pinion: int,
                       period_deg: float | None = None) -> dict[float, LteTable]:
    """Read one CSV holding tables at several torques (a ``torque_nm`` column, module
    docstring): {torque N m: its table}, each checked as :func:`read_lte_table` checks one."""
    src, names, angle, rows, data = _parse(path, (*KNOWN_COLUMNS, TORQUE_COLUMN))
    if TORQUE_COLUMN not in names:
        raise _error(src, "header", names, "a column torque_nm (tables at several torques)")
    t_spec = _spec(Load, "load_torque")
    torque = data[:, names.index(TORQUE_COLUMN)]
    bad = (np.abs(torque) < t_spec.lo) | (np.abs(torque) > t_spec.hi)
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise _error(src, f"line {rows[k][0]}, column {TORQUE_COLUMN}", float(torque[k]),
                     f"a load torque with {t_spec.lo:g} <= |T_L| <= {t_spec.hi:g} N m (> 0: "
                     "drive flank, < 0: coast flank; 0 is float, no flank loaded)")
    out = {}
    for t in dict.fromkeys(torque.tolist()):  # in order of first appearance
        mine = np.flatnonzero(torque == t)
        out[float(t)] = _cycle(f"{src} (torque_nm = {t:g})", names, angle,
                               [rows[i] for i in mine], data[mine], teeth_pinion, period_deg)
    return out


def _cycle(src: str, names: list[str], angle_name: str, rows: list, data: np.ndarray,
           teeth_pinion: int, period_deg: float | None) -> LteTable:
    """One mesh cycle's rows checked (angles, period, value ranges), in SI."""
    angle = [angle_name]
    if len(rows) < MIN_ROWS:
        raise _error(src, "rows", len(rows), f"at least {MIN_ROWS} data rows")
    col = {n: data[:, i] for i, n in enumerate(names)}
    ang = col[angle[0]]
    steps = np.diff(ang)
    if np.any(steps <= 0):
        k = int(np.flatnonzero(steps <= 0)[0])
        raise _error(src, f"line {rows[k + 1][0]}, column {angle[0]}", float(ang[k + 1]),
                     f"increasing angles (previous row {ang[k]:g})")
    default = 360.0 if angle[0] == "phase_deg" else 360.0 / teeth_pinion
    period = default if period_deg is None else float(period_deg)
    if not (math.isfinite(period) and period > 0):
        raise _error(src, "excitation.lte_table_period_deg", period_deg, "a number > 0 (deg)")
    span = ang[-1] - ang[0]
    keep = slice(None)
    if abs(span - period) <= CLOSED_TOLERANCE * steps.min():
        keep = slice(0, -1)  # closed table: the last row repeats the first one period later
    elif not (0 < period - span <= OPEN_GAP_FACTOR * steps.max()):
        what = ("360 deg of mesh phase" if angle[0] == "phase_deg"
                else f"360/z_p = {default:g} deg of pinion roll")
        raise _error(src, f"column {angle[0]}", f"{ang[0]:g} .. {ang[-1]:g} deg (span {span:g})",
                     f"one mesh cycle: {what}" + (f" (stated period {period:g} deg)"
                                                  if period_deg is not None else "")
                     + ", closed (last = first + period) or open (wrap gap <= 1.5 steps)")
    phase = 2 * np.pi * (ang[keep] - ang[0]) / period
    stiff = col.get(STIFFNESS_COLUMN)
    # The table's values get the scenario's ranges: LTE within +- the largest LTE amplitude
    # accepted, stiffness within the mean mesh stiffness range.
    lte_hi = _spec(Excitation, "lte_amplitudes").hi
    k_spec = _spec(Stiffness, "mesh_mean")
    _check_column(src, rows, LTE_COLUMN, col[LTE_COLUMN], -lte_hi, lte_hi, False,
                  f"an LTE within +-{lte_hi:g} um (as lte_amplitudes_um)")
    if stiff is not None:
        _check_column(src, rows, STIFFNESS_COLUMN, stiff, k_spec.lo, k_spec.hi, k_spec.lo_open,
                      f"a stiffness in ({k_spec.lo:g}, {k_spec.hi:g}] N/m (as "
                      f"{k_spec.name})")
    lte = col[LTE_COLUMN][keep]
    if np.ptp(lte) <= 1e-9 * max(1.0, float(np.max(np.abs(lte)))):
        raise _error(src, f"column {LTE_COLUMN}", f"{float(lte[0]):g} on every row",
                     "an LTE that varies over the mesh cycle (a constant LTE does not excite "
                     "the drive: Kv = 1 without a table)")
    point, line = _carried_columns(src, rows, col)
    return LteTable(src, angle[0], phase, 1e-6 * col[LTE_COLUMN][keep],
                    None if stiff is None else stiff[keep],
                    None if point is None else point[keep],
                    None if line is None else line[keep])


def _carried_columns(src: str, rows: list, col: dict[str, np.ndarray]
                     ) -> tuple[np.ndarray | None, np.ndarray | None]:
    """The mesh point (m) and the line of action (unit), (N, 3) each, if the table has them."""
    point = line = None
    if MESH_POINT_COLUMNS[0] in col:
        for name in MESH_POINT_COLUMNS:
            _check_column(src, rows, name, col[name], -MAX_MESH_POINT_MM, MAX_MESH_POINT_MM,
                          False, f"a coordinate within +-{MAX_MESH_POINT_MM:g} mm")
        point = 1e-3 * np.column_stack([col[n] for n in MESH_POINT_COLUMNS])
    if LINE_OF_ACTION_COLUMNS[0] in col:
        line = np.column_stack([col[n] for n in LINE_OF_ACTION_COLUMNS])
        _check_column(src, rows, "line_of_action_x..z (length)", np.linalg.norm(line, axis=1),
                      1.0 - UNIT_TOLERANCE, 1.0 + UNIT_TOLERANCE, False,
                      f"a unit vector (length 1 +- {UNIT_TOLERANCE:g})")
    return point, line




def _spec(cls: type, field: str):
    return next(f.metadata["key"] for f in dataclasses.fields(cls) if f.name == field)


def _check_column(src: str, rows: list, name: str, values: np.ndarray, lo: float, hi: float,
                  lo_open: bool, allowed: str) -> None:
    """The first value of a column outside [lo, hi] (lo excluded if ``lo_open``), as an
    error naming the file, line and column."""
    bad = (values < lo) | (values > hi) | ((values == lo) if lo_open else False)
    if np.any(bad):
        k = int(np.flatnonzero(bad)[0])
        raise _error(src, f"line {rows[k][0]}, column {name}", float(values[k]), allowed)


def _basis(phase: np.ndarray, order: int) -> np.ndarray:
    """Columns 1, cos n phi, sin n phi (n = 1..order)."""
    n = np.arange(1, order + 1)
    arg = np.outer(phase, n)
    return np.hstack([np.ones((phase.size, 1)), np.cos(arg), np.sin(arg)])


def _least_squares(phase: np.ndarray, values: np.ndarray, order: int):
    coef, *_ = np.linalg.lstsq(_basis(phase, order), values, rcond=None)
    a, b = coef[1:order + 1], coef[order + 1:]
    # a cos + b sin = Re[(a - i b) e^{i n phi}]
    return coef[0], a - 1j * b, _basis(phase, order) @ coef


def fit_lte_table(table: LteTable, harmonics: int | None = None,
                  variance: float = DEFAULT_VARIANCE) -> LteFit:
    """Fit H harmonics: ``harmonics`` if given, else the smallest H holding ``variance``."""
    n_rows = table.phase.size
    h_max = (n_rows - 1) // 2  # 2H + 1 unknowns need at least as many rows
    if harmonics is not None:
        if isinstance(harmonics, bool) or not isinstance(harmonics, int) \
                or not 1 <= harmonics <= h_max:
            raise _error(table.source, "excitation.lte_table_harmonics", harmonics,
                         f"a whole number from 1 to {h_max} ((rows - 1)/2 for {n_rows} rows)")
        orders = [harmonics]
    else:
        orders = range(1, h_max + 1)
    total = float(np.sum((table.lte - table.lte.mean()) ** 2))
    for order in orders:
        mean, coeffs, fitted = _least_squares(table.phase, table.lte, order)
        held = 1.0 - float(np.sum((table.lte - fitted) ** 2)) / total if total > 0 else 1.0
        if held >= variance or harmonics is not None:
            break
    k_mean = None
    if table.stiffness is not None:
        k_mean = float(_least_squares(table.phase, table.stiffness, order)[0])
    return LteFit(table, coeffs, float(mean), held, k_mean)


def scenario_table_path(scenario) -> Path:
    """``excitation.lte_table_csv`` resolved relative to the scenario file (built-in
    scenarios: the built-in directory; no file: the working directory)."""
    raw = Path(scenario.excitation.lte_table_csv)
    if raw.is_absolute():
        return raw
    src = scenario.source or ""
    if src.startswith("builtin:"):
        return Path(str(resources.files("hypoid_mbs.parameters").joinpath("builtin"))) / raw
    return (Path(src).parent if src else Path.cwd()) / raw
