"""The mesh at any load: LTE(phi), k(phi) and the engaged pairs as functions of torque.

A hypoid's whine is judged at several loads because the loaded transmission error and the
mesh stiffness change with torque (Wang & Lim, Advances in Acoustics and Vibration 2011,
583678: mesh point, line of action, stiffness and backlash from loaded tooth contact analysis
at many loads). Two sources give the mesh at a torque T:

* ``tooth_pairs``: the pairs of :mod:`hypoid_mbs.mesh.tooth_pairs` share the static mesh force
  F_n_bar(T) = T / lambda_g quasi-statically. At a light load the ease-off keeps the pairs
  near their entry and exit unloaded (a pair carries load only where delta > e_j), so fewer
  pairs are engaged, k_bar is lower and the LTE is dominated by the ease-off; as the load
  grows the ease-off closes, more pairs share it and the LTE's shape changes.
* LTCA tables at several torques (:class:`TorqueTables`): one LTE table per torque as
  exported by loaded-tooth-contact software, each fitted as :mod:`hypoid_mbs.mesh.lte_table`
  does; between the tabulated torques each harmonic's real and imaginary part, and k_bar, are
  interpolated by a monotone piecewise-cubic (PCHIP: between two tabulated values it never
  overshoots them, so an interpolated LTE is never larger than both neighbours). Outside the
  tabulated range the tables are refused unless extrapolation is asked for. Where every
  table of a flank gives the mesh point and the line of action (their cycle means), they are
  interpolated the same way and the excitation carries them: the linear model at that torque
  builds its mesh vector h (lever arms and direction) and F_n_bar = T_L / lambda_g from them.

The torque is the load torque T_L on the output (N m). T_L > 0 loads the drive flank;
T_L < 0 (the load drives the gear backwards: coast, overrun) loads the coast flank, whose own
line of action n_c, pressure angle alpha_nC and rotation radii the linear model then takes
(``linear_model(..., flank="coast")``): F_n_bar = |T_L| / |lambda_c,g|, the tooth pairs mesh on
the coast side, LTCA tables at negative torques are the coast flank's. T_L = 0 (float: no
flank loaded, Kv = max Fn / F_n_bar undefined) is refused; so is |T_L| below the scenario's own
lower bound for load_torque_nm. Tables are interpolated within one flank only: the two flanks
are different surfaces, and nothing links the mesh at -100 N m to the mesh at +100 N m. The
scenario's own LTE (``scenario``) is torque-independent: the map then changes only F_n_bar
(and, on coast, the line of action). It is read as a kinematic transmission error e (the gear
turned ahead by e / lambda_g), which the coast flank sees as -rho e, rho = |lambda_c,g| /
lambda_g, as the multibody models' coast contact does (:func:`coast_error_ratio`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.interpolate import PchipInterpolator

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.geometry.hypoid import HypoidGeometry, hypoid_geometry
from hypoid_mbs.mesh.excitation import MeshExcitation, mesh_excitation
from hypoid_mbs.mesh.lte_table import (
    LteTable,
    fit_lte_table,
    read_lte_table,
    read_torque_tables,
)
from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
from hypoid_mbs.model.linear_model import TG
from hypoid_mbs.parameters.scenario import Scenario

MESH_SOURCES = ("tooth_pairs", "scenario", "tables")
MAX_TORQUE_NM = 1e6  # the scenario's own bounds for load_torque_nm
MIN_TORQUE_NM = 1e-6
TORQUE_RANGE = (f"{MIN_TORQUE_NM:g} <= |T_L| <= {MAX_TORQUE_NM:g} N m: > 0 on the drive "
                "flank, < 0 on the coast flank (0 is float: no flank loaded, Kv undefined)")


def flank_of(torque_nm: float) -> str:
    """The flank a load torque loads: "drive" for T_L > 0, "coast" for T_L < 0."""
    return "coast" if torque_nm < 0.0 else "drive"


def coast_error_ratio(geometry: HypoidGeometry) -> float:
    """rho = -lambda_c,g / lambda_g > 0: a kinematic transmission error e (the gear turned
    ahead by e / lambda_g) closes the coast flank by rho e, so the coast flank sees -rho e."""
    return float(geometry.coast_mesh_vector[TG] / geometry.lambda_g)


def check_torques(torques_nm) -> np.ndarray:
    """Load torques (N m): finite, MIN <= |T| <= MAX (either flank), strictly increasing."""
    t = np.atleast_1d(np.asarray(torques_nm, dtype=float))
    if t.ndim != 1 or t.size == 0:
        raise HypoidInputError("torques_nm", torques_nm, "one or more load torques in N m")
    bad = ~np.isfinite(t) | (np.abs(t) < MIN_TORQUE_NM) | (np.abs(t) > MAX_TORQUE_NM)
    if np.any(bad):
        raise HypoidInputError("torques_nm", float(t[bad][0]), "load torques with "
                               + TORQUE_RANGE)
    if np.any(np.diff(t) <= 0):
        i = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise HypoidInputError("torques_nm", f"{t[i]:g} then {t[i + 1]:g}",
                               "strictly increasing torques")
    return t


def scenario_at_torque(scenario: Scenario, torque_nm: float) -> Scenario:
    """The scenario with its load torque T_L replaced (N m, already SI)."""
    return scenario.replace(load=dataclasses.replace(scenario.load,
                                                     load_torque=float(torque_nm)))


@dataclass(frozen=True)
class TorqueTables:
    """LTCA tables at several torques, interpolated per harmonic within each flank (module
    docstring); the mesh point and line of action, where the tables give them, are carried
    per torque (the mean over the cycle), interpolated the same way (the line of action
    renormalized) and handed to the model with the excitation."""

    torques_nm: np.ndarray  # (T,) increasing; < 0: coast-flank tables
    coefficients: np.ndarray  # (T, H) complex c_h (m)
    mean_stiffness: np.ndarray  # (T,) N/m
    sources: tuple[str, ...]
    extrapolate: bool = False
    mesh_points: np.ndarray | None = None  # (T, 3) m, nan where a table has none
    lines_of_action: np.ndarray | None = None  # (T, 3) unit, nan where a table has none

    def _rows(self, torque_nm: float) -> np.ndarray:
        """The tables of ``torque_nm``'s flank, refused outside their range (module
        docstring) unless extrapolating within the flank; 0 (float) is no flank's."""
        check_torques([torque_nm])
        flank = flank_of(torque_nm)
        rows = np.flatnonzero((self.torques_nm < 0.0) == (flank == "coast"))
        if rows.size == 0:
            raise HypoidInputError(
                "torques_nm", float(torque_nm),
                f"torques on a flank with tables: no {flank}-flank table (torque "
                f"{'< 0' if flank == 'coast' else '> 0'}) among "
                + ", ".join(f"{x:g}" for x in self.torques_nm) + " N m")
        t = self.torques_nm[rows]
        if not self.extrapolate and not t[0] <= torque_nm <= t[-1]:
            raise HypoidInputError(
                "torques_nm", float(torque_nm),
                f"torques within the tabulated {t[0]:g}..{t[-1]:g} N m of the {flank} flank "
                "(or allow extrapolation)")
        return rows

    def _interp(self, rows: np.ndarray, torque_nm: float, y: np.ndarray) -> np.ndarray:
        if rows.size == 1:
            return y[rows[0]]
        return PchipInterpolator(self.torques_nm[rows], y[rows], axis=0,
                                 extrapolate=True)(torque_nm)

    def excitation(self, torque_nm: float) -> MeshExcitation:
        """The mesh at ``torque_nm``: c_h and k_bar interpolated (PCHIP) in torque among the
        tables of its flank, with the mesh point and line of action where the flank's tables
        all give them (the model's mesh vector is then built from them)."""
        rows = self._rows(torque_nm)
        flank = flank_of(torque_nm)
        where = dict(mesh_point=self.mesh_point(torque_nm),
                     line_of_action=self.line_of_action(torque_nm))
        if rows.size == 1:
            return MeshExcitation(self.coefficients[rows[0]],
                                  float(self.mean_stiffness[rows[0]]),
                                  source=self.sources[rows[0]], flank=flank, **where)
        c = (self._interp(rows, torque_nm, self.coefficients.real)
             + 1j * self._interp(rows, torque_nm, self.coefficients.imag))
        k = float(self._interp(rows, torque_nm, self.mean_stiffness))
        if k <= 0.0:
            raise HypoidInputError("torques_nm", float(torque_nm),
                                   "a torque where the extrapolated mesh stiffness is > 0")
        t = self.torques_nm[rows]
        return MeshExcitation(np.asarray(c), k, source=f"{flank}-flank tables at "
                              f"{t[0]:g}..{t[-1]:g} N m, interpolated to {torque_nm:g} N m",
                              flank=flank, **where)

    def mesh_point(self, torque_nm: float) -> np.ndarray | None:
        """The tables' mean mesh point (m) at ``torque_nm`` (PCHIP), None if not given."""
        return self._carried(self.mesh_points, torque_nm, unit=False)

    def line_of_action(self, torque_nm: float) -> np.ndarray | None:
        """The tables' line of action (unit) at ``torque_nm`` (PCHIP, renormalized), None if
        not given."""
        return self._carried(self.lines_of_action, torque_nm, unit=True)

    def _carried(self, values: np.ndarray | None, torque_nm: float,
                 unit: bool) -> np.ndarray | None:
        rows = self._rows(torque_nm)
        if values is None or np.isnan(values[rows]).any():
            return None
        v = np.asarray(self._interp(rows, torque_nm, values), dtype=float)
        return unit_vector(v) if unit else v


UNIT_ROUND_OFF = 8 * np.finfo(float).eps


def unit_vector(v) -> np.ndarray:
    """v / |v|, or v itself where |v| = 1 to round-off: a tabulated unit vector (or PCHIP's
    exact reproduction of it) is used as given, so a table holding the geometry's n gives the
    geometry's model bit for bit; rescaling by 1 +- 1 ulp would change only round-off."""
    v = np.asarray(v, dtype=float)
    norm = float(np.linalg.norm(v))
    return v if abs(norm - 1.0) <= UNIT_ROUND_OFF else v / norm


def _cycle_mean(table: LteTable, values: np.ndarray | None, unit: bool) -> np.ndarray:
    """A carried column's mean over the table's cycle (nan if the table has none)."""
    if values is None:
        return np.full(3, np.nan)
    v = values.mean(axis=0)
    return unit_vector(v) if unit else v


def torque_tables(tables: Mapping[float, str | Path] | str | Path, teeth_pinion: int,
                  mean_stiffness: float, harmonics: int | None = None,
                  extrapolate: bool = False) -> TorqueTables:
    """LTCA tables at several torques: one LTE table per torque ({torque N m: CSV path}), or
    one CSV with a ``torque_nm`` column (a path; :func:`~hypoid_mbs.mesh.lte_table.
    read_torque_tables`). All are fitted to the same H (the largest any table needs alone, so
    no table loses an order another keeps); tables without a stiffness column take the
    scenario's ``mean_stiffness``."""
    if isinstance(tables, str | Path):
        read_by_torque = read_torque_tables(tables, teeth_pinion)
    else:
        if not tables:
            raise HypoidInputError("tables", "{}", "at least one {torque_nm: table.csv} entry")
        entries = {float(t): path for t, path in tables.items()}
        check_torques(sorted(entries))
        read_by_torque = {t: read_lte_table(entries[t], teeth_pinion) for t in entries}
    torques = check_torques(sorted(read_by_torque))
    read = [read_by_torque[t] for t in torques]
    if harmonics is None:
        harmonics = max(fit_lte_table(r).harmonics_used for r in read)
    fits = [fit_lte_table(r, harmonics) for r in read]
    k = np.array([f.mean_stiffness if f.mean_stiffness is not None else mean_stiffness
                  for f in fits])
    points = np.array([_cycle_mean(r, r.mesh_point, False) for r in read])
    lines = np.array([_cycle_mean(r, r.line_of_action, True) for r in read])
    return TorqueTables(torques, np.array([f.coefficients for f in fits]), k,
                        tuple(f.table.source for f in fits), extrapolate,
                        None if np.isnan(points).all() else points,
                        None if np.isnan(lines).all() else lines)


def mesh_at_torque(scenario: Scenario, torque_nm: float, source: str = "tooth_pairs",
                   tables: TorqueTables | None = None):
    """(scenario at T_L = ``torque_nm``, its mesh excitation) from ``source`` (module
    docstring); the excitation has the solvers' interface (coefficients, harmonics,
    mean_stiffness, flank), or is None for the scenario's own LTE on the drive flank (the
    solvers' default)."""
    if source not in MESH_SOURCES:
        raise HypoidInputError("mesh", source, "one of " + ", ".join(MESH_SOURCES))
    check_torques([torque_nm])
    s = scenario_at_torque(scenario, torque_nm)
    flank = flank_of(torque_nm)
    if source == "tooth_pairs":
        return s, tooth_pair_mesh(s, flank=flank)
    if source == "tables":
        if tables is None:
            raise HypoidInputError("tables", None, "LTCA tables at several torques "
                                   "(torque_tables) for mesh = 'tables'")
        return s, tables.excitation(torque_nm)
    if flank == "coast":  # the scenario's own LTE as the coast flank sees it
        own = mesh_excitation(s)
        rho = coast_error_ratio(hypoid_geometry(s))
        return s, dataclasses.replace(own, coefficients=-rho * own.coefficients, flank="coast")
    return s, None  # the solvers' default: the scenario's own (torque-independent) LTE
