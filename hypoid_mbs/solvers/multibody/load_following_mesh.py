"""A mesh connector that follows the load: LTE harmonics, k_bar, c and (where the tables give
them) the mesh vector read from LTCA tables at the mesh's own cycle-mean torque, once per
time step.

Which load
----------
An LTCA table at torque T describes one whole mesh cycle under the *mean* load T: its LTE(phi)
already holds the variation of the deflection over the cycle. The table is therefore read at
the cycle-mean of the torque the mesh transmits, not at the instantaneous force (which
oscillates at the mesh frequency by Kv - 1 and would modulate k_bar at that frequency, a
parametric excitation the table does not describe). The transmitted torque is the mesh's
torque on the gear,

    T_m(t) = -(h_g F_d + h_c,g F_c) = lambda_g F_d - |h_c,g| F_c          (signed: < 0 coast)

(h_g = -lambda_g, h_c,g the gear rows of the drive and coast mesh vectors; in steady drive
T_m = lambda_g F_n_bar = T_L), and the torque the tables are read at is its running mean over
the last mesh cycle at the set speed, N = round(1 / (f_m dt)) steps:

    T_hat(t_n+1) = (1/N) sum_{j=n-N+1..n} T_m(t_j),

started with T_m = T_L(0) for the N samples before t = 0 (the run starts in the static state
at T_L(0)). A moving mean over exactly one cycle removes every mesh harmonic of T_m at steady
speed, so T_hat = T_L in a steady run (the map's torque), and follows a ramp with the delay of
half a cycle (T_m/2 dT_L/dt: 5 N m at 2200 rpm and 4000 N m/s on the seed, 0.3 % of
its 2000 N m).

No algebraic loop, and stable
-----------------------------
T_hat for step n+1 uses samples up to t_n only (the converged state at the start of the
step): the coefficients are constants within a step, so the step's equations are those of a
fixed mesh (linear for the linear law: one Newton update as for the fixed mesh, the same
Jacobian k_bar h h^T, c h h^T). Feeding back a lagged estimate cannot destabilise the run:
the mean mesh force is fixed by the torques (statics: F_n_bar = T_L / lambda_g whatever
k_bar is), so a change of k_bar moves the deflection, not T_hat; the loop gain from T_hat
back to T_hat is zero at low frequency and the one-cycle mean blocks the mesh frequencies.
The one-step lag is 1/N of the window (N = 192 at the default 64 steps per period of the
third harmonic): a shift of the window by one sample.

Interpolation
-------------
Per harmonic (real and imaginary part) and for k_bar, the monotone piecewise cubic of
:class:`~hypoid_mbs.mesh.load_dependence.TorqueTables` (PCHIP), its coefficients computed
once (:class:`MeshLoadTable`) and evaluated per step by one segment search and a Horner
cubic on a (2H + 1)-vector. The mesh damping follows k_bar as the model's
c = 2 zeta sqrt(k_bar m_e) does: c(T) = c_0 sqrt(k_bar(T) / k_bar,0) (modal damping has no
mesh damper: it stays at the start torque's modes). T_hat is held within the range the
tables were checked on (the tabulated torques, or with extrapolation also the profile's):
a dynamic excursion beyond it (an impact) reads the end row, never an unchecked cubic.

Mesh point and line of action
-----------------------------
Where a flank's tables give the mesh point r and the line of action n (every table of that
flank, as ``TorqueTables.excitation`` takes them), the flank's mesh vector follows them too:
r and n are interpolated per component by the flank's own PCHIP (:class:`MeshPath`), n
renormalized, at the same T_hat, and h (or h_c) is rebuilt from them by the geometry's own
``mesh_vector_at`` (lever arms (r x n) . axis, translational rows n), the one function the
linear model uses (at the start; per step its formula on floats, :class:`FloatMeshVector`,
equal to round-off). The connector's force -F h and its Jacobian k h h^T, c h h^T take the new h
from the next step on (``retarget`` rebinds the user functions' cells; a step's equations stay
those of a fixed mesh). Each flank reads its own tables: across the float band the drive
vector is held at the drive side's innermost row, the coast vector at the coast side's, so
the flank not in contact keeps its nearest loaded geometry. A flank whose tables give neither
keeps the scenario's vector (P and its n). The mesh force is F = T_m / lambda_g(T_hat) in the
mean (gear moment balance with the current arm), and the recorded deflections use the vector
each step ran with. The deflection stays continuous when h changes: delta' = h(t) . X' is the
contact's relative normal velocity, so delta = h . X + delta_0, delta_0 collecting
(h_old - h_new) . X at each change (:mod:`mesh_element`); a lever-arm change would otherwise
be multiplied by the spin angles. Not followed: the coast error ratio rho (mesh_force) and
the drive's feed-forward ratio, which keep the geometry's z1/z2 values (the speed loop absorbs
the difference).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from hypoid_mbs.geometry.hypoid import HypoidGeometry
from hypoid_mbs.mesh.load_dependence import UNIT_ROUND_OFF, TorqueTables, unit_vector
from hypoid_mbs.model.linear_model import loaded_mesh_vector
from hypoid_mbs.solvers.multibody.mesh_force import MeshForceLaw


def _constant(row: np.ndarray) -> np.ndarray:
    """One cubic segment (highest power first) that is ``row`` everywhere."""
    cubic = np.zeros((4, 1, row.size))
    cubic[3, 0] = row
    return cubic


def _flank_cubics(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(segment starts, PPoly cubics) of one flank's rows y (T, m) at torques t (T,): the
    PCHIP through them (segment i starts at row i; beyond the top row the last cubic goes on:
    extrapolation, where allowed, bounded by the caller's lower/upper), or, for one table, a
    constant."""
    if t.size == 1:
        return t, _constant(y[0])
    return t[:-1], np.asarray(PchipInterpolator(t, y, axis=0, extrapolate=True).c)


def _segments(cubics: np.ndarray) -> list[list[tuple[float, float, float, float]]]:
    """Per segment, the (c3, c2, c1, c0) of each column as plain floats: evaluated once per
    step in Python (a loop over a few floats is ~5x faster than numpy on them)."""
    return [[tuple(float(v) for v in cubics[:, i, j]) for j in range(cubics.shape[2])]
            for i in range(cubics.shape[1])]


def _horner(breaks: tuple[float, ...], segments: list, t: float) -> list[float]:
    """The piecewise cubic at t: one segment search and a Horner cubic per column."""
    i = min(max(bisect_right(breaks, t) - 1, 0), len(segments) - 1)
    dx = t - breaks[i]
    return [((a * dx + b) * dx + c) * dx + d for a, b, c, d in segments[i]]


@dataclass(frozen=True)
class MeshPath:
    """One flank's mesh point (m) and line of action over torque: the PCHIP of
    [r_x, r_y, r_z, n_x, n_y, n_z] through its tables, evaluated within [lower, upper] and held
    beyond (module docstring)."""

    torques_nm: tuple[float, ...]
    cubics: np.ndarray  # (4, segments, 6), highest power first
    lower: float
    upper: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "_segments", _segments(self.cubics))

    def at(self, torque_nm: float) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """(mesh point, unit line of action) at ``torque_nm``, as floats (per step: numpy on
        3-vectors costs more than the arithmetic); n renormalized as ``unit_vector`` does."""
        v = _horner(self.torques_nm, self._segments,
                    min(max(torque_nm, self.lower), self.upper))
        n = v[3:]
        norm = math.sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        if abs(norm - 1.0) > UNIT_ROUND_OFF:
            n = [x / norm for x in n]
        return tuple(v[:3]), tuple(n)


def _dot(a, b) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _triple(a, d, n) -> float:
    """a . (d x n) on floats."""
    return (a[0] * (d[1] * n[2] - d[2] * n[1]) + a[1] * (d[2] * n[0] - d[0] * n[2])
            + a[2] * (d[0] * n[1] - d[1] * n[0]))


class FloatMeshVector:
    """``HypoidGeometry.mesh_vector_at`` on floats: the same rows [0, lambda_p, n.t_p, n.r_p,
    n.a_p, -lambda_g, -n.t_g, -n.r_g, -n.a_g, 0], lambda = a . ((r - c) x n), for the per-step
    rebuild (numpy's cross product on 3-vectors costs ~100 us, as much as a time step); equal
    to it to round-off (a test checks 1e-15)."""

    def __init__(self, geometry: HypoidGeometry) -> None:
        self._frames = [tuple(tuple(float(x) for x in v) for v in (
            f.center, f.axis, f.tangential, f.radial)) for f in (geometry.pinion, geometry.gear)]

    def __call__(self, point, n) -> np.ndarray:
        (cp, ap, tp, rp), (cg, ag, tg, rg) = self._frames
        dp = (point[0] - cp[0], point[1] - cp[1], point[2] - cp[2])
        dg = (point[0] - cg[0], point[1] - cg[1], point[2] - cg[2])
        return np.array([0.0, _triple(ap, dp, n), _dot(n, tp), _dot(n, rp), _dot(n, ap),
                         -_triple(ag, dg, n), -_dot(n, tg), -_dot(n, rg), -_dot(n, ag), 0.0])


def mesh_paths(tables: TorqueTables, geometry: HypoidGeometry, lower: float, upper: float
               ) -> tuple[MeshPath | None, MeshPath | None]:
    """(drive, coast) :class:`MeshPath` of the tables, None for a flank whose tables give
    neither a mesh point nor a line of action (each alone: the other is P, or the flank's n).
    Every tabulated row's vector is checked as the linear model checks it (the flank's sign of
    the lever arms)."""
    t = np.asarray(tables.torques_nm, dtype=float)
    paths = []
    for flank, rows, n0 in (("drive", np.flatnonzero(t > 0.0), geometry.line_of_action),
                            ("coast", np.flatnonzero(t < 0.0), geometry.coast_line_of_action)):
        given = [v is not None and rows.size and not np.isnan(v[rows]).any()
                 for v in (tables.mesh_points, tables.lines_of_action)]
        if not any(given):
            paths.append(None)
            continue
        points = (tables.mesh_points[rows] if given[0]
                  else np.tile(geometry.mean_point, (rows.size, 1)))
        lines = tables.lines_of_action[rows] if given[1] else np.tile(n0, (rows.size, 1))
        for p, n in zip(points, lines, strict=True):
            loaded_mesh_vector(geometry, flank, p, unit_vector(n))
        breaks, cubics = _flank_cubics(t[rows], np.column_stack([points, lines]))
        lo, hi = ((float(t[rows[0]]), float(upper)) if flank == "drive"
                  else (float(lower), float(t[rows[-1]])))
        paths.append(MeshPath(tuple(float(x) for x in breaks), cubics, lo, hi))
    return paths[0], paths[1]


@dataclass(frozen=True)
class MeshLoadTable:
    """Precomputed PCHIP of [Re c_1..H, Im c_1..H, k_bar] over torque, on the torque interval
    [lower, upper] (N m)."""

    torques_nm: tuple[float, ...]  # breakpoints
    cubics: np.ndarray  # (4, segments, 2H + 1): PPoly coefficients, highest power first
    lower: float
    upper: float
    harmonics: int
    source: str

    @classmethod
    def from_tables(cls, tables: TorqueTables, lower: float, upper: float) -> MeshLoadTable:
        """Each flank's tables interpolated on their own, as ``TorqueTables.excitation`` does
        (a drive row's PCHIP slopes never see a coast row), and the gap between the flanks'
        innermost tables held at the flank's innermost row: that is the float band of the
        backlash, where the mesh carries no load and the table is never used for a force."""
        t = np.asarray(tables.torques_nm, dtype=float)
        c = np.asarray(tables.coefficients, dtype=complex)
        y = np.column_stack([c.real, c.imag, np.asarray(tables.mean_stiffness, float)])
        pieces: list[tuple[np.ndarray, np.ndarray]] = []  # (breaks, cubics) in torque order
        for rows in (np.flatnonzero(t < 0.0), np.flatnonzero(t > 0.0)):
            if rows.size:
                pieces.append(_flank_cubics(t[rows], y[rows]))
            if rows.size > 1 and t[rows[-1]] < 0.0:  # the coast side's top row, up to T = 0
                pieces.append((t[rows][-1:], _constant(y[rows[-1]])))
        if (t < 0.0).any() and (t > 0.0).any():  # from T = 0, the drive side's bottom row
            pieces.insert(len(pieces) - 1, (np.array([0.0]), _constant(y[t > 0.0][0])))
        breaks = tuple(float(x) for b, _ in pieces for x in b)
        cubics = np.concatenate([cb for _, cb in pieces], axis=1)
        return cls(breaks, cubics, float(lower), float(upper), c.shape[1],
                   f"LTCA tables at {t[0]:g}..{t[-1]:g} N m")

    def __post_init__(self) -> None:
        object.__setattr__(self, "_segments", _segments(self.cubics))

    def at(self, torque_nm: float) -> list[float]:
        """[Re c_h, Im c_h, k_bar] at ``torque_nm`` (held within [lower, upper])."""
        return _horner(self.torques_nm, self._segments,
                       min(max(torque_nm, self.lower), self.upper))


@dataclass(frozen=True)
class LoadFollowing:
    """What the builder needs for a load-following mesh: the table and the window of the
    running mean (steps per mesh cycle at the set speed)."""

    table: MeshLoadTable
    window_steps: int
    initial_torque_nm: float
    # the flanks' mesh point and line of action over torque (mesh_paths); None: fixed
    drive_path: MeshPath | None = None
    coast_path: MeshPath | None = None

    @property
    def follows_geometry(self) -> bool:
        return self.drive_path is not None or self.coast_path is not None


class LoadFollowingMesh:
    """The mesh force law of a run whose LTE, k_bar and c follow T_hat (module docstring).

    It delegates to ``law`` (the :class:`MeshForceLaw` at the start torque, whose user
    functions run in the model) and retunes them before each step (:meth:`pre_step`, Exudyn's
    PreStepUserFunction). It keeps the per-step history: T_hat and the row [Re c, Im c, k_bar]
    in effect during each step, so :meth:`force` evaluates the recorded states with the
    coefficients that produced them."""

    def __init__(self, law: MeshForceLaw, spec: LoadFollowing,
                 retune: Callable[..., None], mesh_force: Callable, coordinates: list[int],
                 gear_spin: int, retarget: Callable[..., None] | None = None,
                 geometry: HypoidGeometry | None = None,
                 vectors: tuple[np.ndarray, ...] | None = None) -> None:
        """``retarget(h, n, h_c, n_c, q)`` sets the connector's mesh vectors (model DOFs, and
        the lines of action in the global frame) at the mesh object's coordinates q and
        returns the deflection offsets (delta_0, delta_c,0) now in effect (mesh_element);
        ``vectors`` = (h, n, h_c, n_c) it was built with; both needed when ``spec`` follows
        the geometry."""
        self.law = law
        self._retarget = retarget
        self._geometry = geometry
        self._vectors = vectors
        self._offsets = (0.0, 0.0)
        self._aimed: tuple | None = None  # (r, n) of each flank in effect
        self._float_vector = None if geometry is None else FloatMeshVector(geometry)
        # (h, h_c, delta_0, delta_c,0) per step record
        self.mesh_vectors: list[tuple[np.ndarray, np.ndarray, float, float]] = []
        self.spec = spec
        self._retune = retune
        self._force = mesh_force
        self._gear_spin = gear_spin  # index of the gear's spin in the mesh object's q
        self._k0 = float(law.excitation.mean_stiffness)
        self._c0 = float(law.damping)
        n = max(1, int(spec.window_steps))
        self._window = [float(spec.initial_torque_nm)] * n
        self._sum = math.fsum(self._window)
        self._slot = 0
        # the mesh object's coordinates: one slice where they are contiguous (pinion and gear
        # nodes are), else an index list
        first = coordinates[0]
        self._coordinates = (slice(first, first + len(coordinates))
                             if list(coordinates) == list(range(first, first + len(coordinates)))
                             else list(coordinates))
        start = spec.table.at(float(spec.initial_torque_nm))
        self.times: list[float] = [0.0]
        self.torques: list[float] = [min(max(spec.initial_torque_nm, spec.table.lower),
                                         spec.table.upper)]
        self.rows: list[list[float]] = [start]
        self._set(start)
        if spec.follows_geometry:
            if retarget is None or geometry is None or vectors is None:
                raise ValueError("a mesh following the tables' geometry needs retarget, "
                                 "geometry and vectors")
            # the start: the vectors the model was built with (the tables' at the start
            # torque, through TorqueTables); the first step aims at the tables' own
            self.mesh_vectors.append((vectors[0], vectors[2], 0.0, 0.0))

    # the interface of a force law (builder, integration, simulate)
    @property
    def separates(self) -> bool:
        return self.law.separates

    @property
    def linear(self) -> bool:
        """Linear within each step exactly when the fixed law is (module docstring)."""
        return self.law.linear

    def _set(self, row: list[float]) -> None:
        h = self.spec.table.harmonics
        k = row[2 * h]
        self._retune(row[:h], row[h:2 * h], k, self._c0 * math.sqrt(k / self._k0))

    def pre_step(self, mbs, t: float) -> bool:
        """Exudyn's PreStepUserFunction: T_m at the converged state of the step just done
        (the mesh's own force function, with the coefficients that state was computed
        with), the running mean T_hat, and the table's row at T_hat for the next step."""
        data, window, slot, part = mbs.systemData, self._window, self._slot, self._coordinates
        q = data.GetODE2Coordinates(copy=False)[part].tolist()
        q_t = data.GetODE2Coordinates_t(copy=False)[part].tolist()
        newest = self._force(mbs, t, 0, q, q_t)[self._gear_spin]
        # running sum of the window, re-summed exactly once per cycle (no drift)
        self._sum += newest - window[slot]
        window[slot] = newest
        self._slot = slot = (slot + 1) % len(window)
        if slot == 0:
            self._sum = math.fsum(window)
        table = self.spec.table
        torque = min(max(self._sum / len(window), table.lower), table.upper)
        row = table.at(torque)
        self._set(row)
        if self.spec.follows_geometry:
            self._aim(torque, q)
        self.times.append(t)
        self.torques.append(torque)
        self.rows.append(row)
        return True

    def _aim(self, torque: float, q: list[float]) -> None:
        """Each following flank's mesh point and line of action at ``torque``; the mesh
        vectors rebuilt (and the connector retargeted at the state ``q``) only when they
        moved."""
        spec = self.spec
        h, n, h_c, n_c = self._vectors
        aimed = tuple(None if path is None else path.at(torque)
                      for path in (spec.drive_path, spec.coast_path))
        if aimed != self._aimed:
            # the first time by the geometry's own function (tables at P and n give its h bit
            # for bit), then on floats (FloatMeshVector: the same formula, per step)
            vector = (self._float_vector if self._aimed is not None
                      else lambda p, v: self._geometry.mesh_vector_at(np.array(v), np.array(p)))
            if aimed[0] is not None:
                point, n = aimed[0]
                h = vector(point, n)
                n = np.array(n)
            if aimed[1] is not None:
                point, n_c = aimed[1]
                h_c = vector(point, n_c)
                n_c = np.array(n_c)
            if not (np.array_equal(h, self._vectors[0])
                    and np.array_equal(h_c, self._vectors[2])):
                self._offsets = self._retarget(h, n, h_c, n_c, q)
            self._vectors, self._aimed = (h, n, h_c, n_c), aimed
        self.mesh_vectors.append((h, h_c, *self._offsets))

    def _index(self, t: np.ndarray) -> np.ndarray:
        """Index of the step record in effect at each sample ``t`` (module docstring)."""
        times = np.asarray(self.times)
        j = np.clip(np.searchsorted(times, np.asarray(t, float) - 1e-9 * (1 + np.abs(t))),
                    0, len(times) - 1)
        if not np.allclose(times[j], t, rtol=1e-9, atol=1e-12):
            raise RuntimeError("the load-following mesh's history does not match the samples")
        return j

    def history(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """T_hat (N m) and rows (n, 2H + 1) in effect at the samples ``t``: row j is the one
        the step ending at t_j was computed with (row 0: the start torque's)."""
        j = self._index(t)
        return np.asarray(self.torques)[j], np.asarray(self.rows)[j]

    def vectors(self, t: np.ndarray) -> tuple[np.ndarray, ...] | None:
        """(h, h_c) per sample (n, 10) each and the offsets (delta_0, delta_c,0) (n,) each,
        the ones its step ran with (delta = h . X + delta_0); None when the mesh vectors are
        fixed (the model's)."""
        if not self.spec.follows_geometry:
            return None
        records = [self.mesh_vectors[j] for j in self._index(t)]
        return tuple(np.array([r[i] for r in records]) for i in range(4))

    def deflection(self, t: np.ndarray, X: np.ndarray) -> np.ndarray | None:
        """delta = h . X + delta_0 of the samples (t, X) with the vectors they ran with; None
        when the mesh vectors are fixed (then delta = X @ model.mesh_vector)."""
        moving = self.vectors(t)
        return None if moving is None else np.einsum("ij,ij->i", X, moving[0]) + moving[2]

    def mesh_arrays(self, t: np.ndarray, phi: np.ndarray):
        """(e, de/dphi, k, c) per sample from the recorded rows (for :meth:`force`)."""
        _, rows = self.history(t)
        h = self.spec.table.harmonics
        c_h = rows[:, :h] + 1j * rows[:, h:2 * h]
        k = rows[:, 2 * h]
        orders = np.arange(1, h + 1)
        rot = np.exp(1j * np.multiply.outer(np.asarray(phi, float), orders))
        e = np.sum((c_h * rot).real, axis=1)
        de = np.sum((1j * orders * c_h * rot).real, axis=1)
        return e, de, k, self._c0 * np.sqrt(k / self._k0)
