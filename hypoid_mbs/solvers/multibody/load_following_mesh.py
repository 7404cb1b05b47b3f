"""A mesh connector that follows the load: LTE harmonics, k_bar and c read from LTCA tables at
the mesh's own cycle-mean torque, once per time step.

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

The tables give no mesh point or line of action in this version: the mesh vector stays the
scenario's (drive and coast).
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.interpolate import PchipInterpolator

from hypoid_mbs.mesh.load_dependence import TorqueTables
from hypoid_mbs.solvers.multibody.mesh_force import MeshForceLaw


def _constant(row: np.ndarray) -> np.ndarray:
    """One cubic segment (highest power first) that is ``row`` everywhere."""
    cubic = np.zeros((4, 1, row.size))
    cubic[3, 0] = row
    return cubic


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
            if rows.size == 1:  # one table on this flank: constant in torque
                pieces.append((t[rows], _constant(y[rows[0]])))
            elif rows.size:
                pchip = PchipInterpolator(t[rows], y[rows], axis=0, extrapolate=True)
                # segment i starts at its own row; beyond the top row the last cubic goes on
                # (extrapolation, where allowed: lower/upper bound it)
                pieces.append((t[rows][:-1], np.asarray(pchip.c)))
                if t[rows[-1]] < 0.0:  # the coast side's top row, held up to T = 0
                    pieces.append((t[rows][-1:], _constant(y[rows[-1]])))
        if (t < 0.0).any() and (t > 0.0).any():  # from T = 0, the drive side's bottom row
            pieces.insert(len(pieces) - 1, (np.array([0.0]), _constant(y[t > 0.0][0])))
        breaks = tuple(float(x) for b, _ in pieces for x in b)
        cubics = np.concatenate([cb for _, cb in pieces], axis=1)
        return cls(breaks, cubics, float(lower), float(upper), c.shape[1],
                   f"LTCA tables at {t[0]:g}..{t[-1]:g} N m")

    def __post_init__(self) -> None:
        # per segment, the (c3, c2, c1, c0) of each column as plain floats: evaluated once
        # per step in Python (a loop over 2H + 1 floats is ~5x faster than numpy on them)
        object.__setattr__(self, "_segments", [
            [tuple(float(v) for v in self.cubics[:, i, j]) for j in range(self.cubics.shape[2])]
            for i in range(self.cubics.shape[1])])

    def at(self, torque_nm: float) -> list[float]:
        """[Re c_h, Im c_h, k_bar] at ``torque_nm`` (held within [lower, upper])."""
        t = min(max(torque_nm, self.lower), self.upper)
        i = min(max(bisect_right(self.torques_nm, t) - 1, 0), len(self._segments) - 1)
        dx = t - self.torques_nm[i]
        return [((a * dx + b) * dx + c) * dx + d for a, b, c, d in self._segments[i]]


@dataclass(frozen=True)
class LoadFollowing:
    """What the builder needs for a load-following mesh: the table and the window of the
    running mean (steps per mesh cycle at the set speed)."""

    table: MeshLoadTable
    window_steps: int
    initial_torque_nm: float


class LoadFollowingMesh:
    """The mesh force law of a run whose LTE, k_bar and c follow T_hat (module docstring).

    It delegates to ``law`` (the :class:`MeshForceLaw` at the start torque, whose user
    functions run in the model) and retunes them before each step (:meth:`pre_step`, Exudyn's
    PreStepUserFunction). It keeps the per-step history: T_hat and the row [Re c, Im c, k_bar]
    in effect during each step, so :meth:`force` evaluates the recorded states with the
    coefficients that produced them."""

    def __init__(self, law: MeshForceLaw, spec: LoadFollowing,
                 retune: Callable[..., None], mesh_force: Callable, coordinates: list[int],
                 gear_spin: int) -> None:
        self.law = law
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
        self.times.append(t)
        self.torques.append(torque)
        self.rows.append(row)
        return True

    def history(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """T_hat (N m) and rows (n, 2H + 1) in effect at the samples ``t``: row j is the one
        the step ending at t_j was computed with (row 0: the start torque's)."""
        times = np.asarray(self.times)
        j = np.clip(np.searchsorted(times, np.asarray(t, float) - 1e-9 * (1 + np.abs(t))),
                    0, len(times) - 1)
        if not np.allclose(times[j], t, rtol=1e-9, atol=1e-12):
            raise RuntimeError("the load-following mesh's history does not match the samples")
        return np.asarray(self.torques)[j], np.asarray(self.rows)[j]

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
