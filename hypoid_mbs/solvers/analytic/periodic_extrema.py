"""Maximum and minimum over one period of finite Fourier series, vectorized over many series.

A steady mesh force Fn(phi) = mean + Re sum_h P_h e^{i h phi} (phi: mesh phase) is a
trigonometric polynomial of degree H = max h. Its extrema are found in two stages:

1. Sample on N = max(64, 16 H) equally spaced phases (a real matrix product, cheap for
   thousands of series at once) and take the best sample. Between samples the highest
   harmonic turns by at most 2 pi/16, and the sampled maximum is below the true one by at
   most 1/2 max|f''| (pi/N)^2 <= 1/2 (pi/16)^2 sum |P_h| ~ 0.019 sum |P_h| (h^2/H^2 <= 1).
2. Refine every sampled crest within that bound of the best sample (any of them may hold the
   global maximum): start at the vertex of the parabola through the crest and its
   neighbours, then three Newton steps on f'(phi) = 0 (analytic derivatives, steps clipped to
   one grid spacing). Newton converges quadratically from an O(spacing^3) start, so the
   result is exact to round-off, and it is never below the best sample (the bound of stage
   1 is the worst case). A flat sampled crest may hide two maxima with a minimum between
   them (a degenerate top; the vertex then lands near the minimum, where Newton cannot
   move): such a crest is first searched on a grid 8 times finer over +-2 spacings. The
   tests compare with a 40 000-point grid, a constructed double crest and 40 000 random
   series against an 8 times denser grid.

For a vector-valued series (a bearing force in t, r, a) the same is done on |f|^2.
"""

from __future__ import annotations

import numpy as np

MIN_POINTS = 64
POINTS_PER_HARMONIC = 16
NEWTON_STEPS = 3
STEP_TOLERANCE = 1e-9  # rad
WINDOW = 2  # samples either side of the best one that belong to its own crest
# A sampled crest this flat, -(g[c-1] - 2 g[c] + g[c+1]) < FLAT_CREST spacing^2 max|g''|, may
# hide two maxima between its samples (a degenerate top: max, min, max within ~1.5 spacings);
# it is searched on a grid SUBSAMPLES times finer over +-WINDOW spacings before Newton.
FLAT_CREST = 1.0 / 32.0
SUBSAMPLES = 8


def grid_points(harmonics: np.ndarray) -> int:
    """N = max(64, 16 H) phase samples per period (see module docstring)."""
    return max(MIN_POINTS, POINTS_PER_HARMONIC * int(np.max(harmonics)))


def _rotations(phi: np.ndarray, h: np.ndarray) -> np.ndarray:
    """e^{i h phi} (S, H); for orders 1..H as powers of e^{i phi} (H products, one exp)."""
    if np.array_equal(h, np.arange(1, h.size + 1)):
        # |e^{i phi}| = 1 to round-off, so the product's error grows only like H eps. One
        # column product per order (H vector operations; cumprod over a broadcast view is
        # ~1.6x slower).
        e = np.exp(1j * phi)
        rot = np.empty((phi.size, h.size), dtype=complex)
        rot[:, 0] = e
        for k in range(1, h.size):
            np.multiply(rot[:, k - 1], e, out=rot[:, k])
        return rot
    return np.exp(1j * np.multiply.outer(phi, h))


def derivatives(phasors: np.ndarray, harmonics: np.ndarray,
                phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """f, f', f'' of Re sum_h P_h e^{i h phi} at one phase per series.

    ``phasors`` (S, H, *m), ``phi`` (S,): each result (S, *m). With T_h = P_h e^{i h phi}:
    f = sum Re T, f' = -sum h Im T, f'' = -sum h^2 Re T.
    """
    h = np.asarray(harmonics, dtype=float)
    rot = _rotations(phi, h)  # e^{i h phi}, (S, H)
    if phasors.ndim == 3:
        terms = np.moveaxis(phasors * rot[..., None], 1, -1)  # (S, m, H)
        re, im = terms.real, terms.imag
        return re.sum(axis=-1), -(im @ h), -(re @ h**2)
    # Scalar series: the three sums as one product with the weights [1, h, h^2].
    t = (phasors * rot) @ np.stack([np.ones_like(h), h, h * h], axis=1).astype(complex)
    return t[:, 0].real, -t[:, 1].imag, -t[:, 2].real


def sampled(phasors: np.ndarray, harmonics: np.ndarray, n: int) -> np.ndarray:
    """Re sum_h P_h e^{i h phi_j} on phi_j = 2 pi j/n: shape (S, *m, n).

    One real matrix product: the complex phasors viewed as interleaved (Re, Im) pairs times
    rows (cos h phi, -sin h phi) - several times faster than two products on strided views.
    """
    phi = 2 * np.pi * np.arange(n) / n
    arg = np.multiply.outer(np.asarray(harmonics, dtype=float), phi)  # (H, n)
    basis = np.empty((2 * arg.shape[0], n))
    basis[0::2], basis[1::2] = np.cos(arg), -np.sin(arg)
    p = np.ascontiguousarray(np.moveaxis(phasors, 1, -1), dtype=complex)  # (S, *m, H)
    return p.view(np.float64) @ basis


def _ascend(objective, phi0: np.ndarray, g0: np.ndarray, spacing: float) -> np.ndarray:
    """Newton ascent of a periodic objective from start phases (vectorized).

    ``objective(phi, sub) -> (g, g', g'')`` for the series ``sub`` at phases ``phi``. A step
    is taken only where g'' < 0 (a maximum) and is clipped to one grid spacing; a series
    whose step falls below ``STEP_TOLERANCE`` has converged and is dropped from the next
    evaluations (its value then misses the maximum by < 1/2 |g''| STEP_TOLERANCE^2). The
    best value evaluated (or the sample ``g0``) is returned, so the result never falls below
    the sample it started from.
    """
    phi, best = phi0.astype(float), g0.astype(float)
    active = np.arange(phi.size)
    for step_no in range(NEWTON_STEPS + 1):
        g, g1, g2 = objective(phi[active], active)
        best[active] = np.maximum(best[active], g)
        if step_no == NEWTON_STEPS:
            break
        concave = g2 < 0
        step = np.clip(np.where(concave, -g1 / np.where(concave, g2, -1.0), 0.0),
                       -spacing, spacing)
        phi[active] += step
        active = active[np.abs(step) > STEP_TOLERANCE]
        if active.size == 0:
            break
    return best


def _candidates(g: np.ndarray, bound: np.ndarray, sign: float):
    """Sampled crests of sign*g within ``bound`` of each row's best sample (S, N).

    Any of them may hold the global extremum (the grid error is below ``bound``). Rows whose
    near-best samples all lie within ``WINDOW`` samples of the best one (the usual case) take
    the best one directly; only the others are scanned for further crests (a full
    ``nonzero`` over S x N samples would dominate the run time).
    Returns rows, cols and the values sign*g at col - 1, col, col + 1.
    """
    s, n = g.shape
    if sign > 0:
        j = np.argmax(g, axis=1)
        near = g >= (g[np.arange(s), j] - bound)[:, None]
    else:
        j = np.argmin(g, axis=1)
        near = g <= (g[np.arange(s), j] + bound)[:, None]
    # Near-best samples beyond the best sample's own crest (+-2 samples) mean another crest.
    rows = np.arange(s)
    own = sum(near[rows, (j + d) % n].astype(int) for d in range(-WINDOW, WINDOW + 1))
    several = np.flatnonzero(np.count_nonzero(near, axis=1) > own)
    r2, c2 = np.nonzero(near[several])
    rows = np.concatenate([np.arange(s), several[r2]])
    cols = np.concatenate([j, c2])
    keep = np.ones(rows.size, dtype=bool)
    keep[s:] = c2 != j[several[r2]]  # the best sample is already in the first block
    rows, cols = rows[keep], cols[keep]
    mid, lo, hi = (sign * g[rows, cols], sign * g[rows, (cols - 1) % n],
                   sign * g[rows, (cols + 1) % n])
    crest = (mid >= lo) & (mid >= hi)
    return rows[crest], cols[crest], lo[crest], mid[crest], hi[crest]


def _start(cols, lo, mid, hi, spacing):
    """Vertex of the parabola through a crest and its two neighbours (error O(spacing^3))."""
    curvature = lo - 2 * mid + hi
    offset = np.where(curvature < 0, 0.5 * (lo - hi) / np.where(curvature < 0, curvature, -1.0),
                      0.0)
    return (cols + np.clip(offset, -0.5, 0.5)) * spacing


def _starts(objective, cols, lo, mid, hi, spacing, g2_max):
    """Newton start phases and start values of the crests: the parabola vertex (:func:`_start`)
    and the crest sample; for a flat crest (see FLAT_CREST; ``g2_max`` bounds |g''| per
    crest) the best point of a SUBSAMPLES-times finer grid over +-WINDOW spacings instead.

    Without the fine grid a degenerate top - two maxima 1.5 spacings apart with a minimum
    between them - starts Newton at the minimum, where it cannot move (g'' > 0), and the
    crest's sample is returned: found for random series of 5 harmonics, 1.7e-5 below the
    maximum (5e-6 of sum |P|)."""
    start, value = _start(cols, lo, mid, hi, spacing), mid.copy()
    flat = np.flatnonzero(-(lo - 2 * mid + hi) < FLAT_CREST * spacing**2 * g2_max)
    if flat.size:
        k = WINDOW * SUBSAMPLES
        offsets = spacing * np.arange(-k, k + 1) / SUBSAMPLES
        phi = (cols[flat, None] * spacing + offsets).ravel()
        g = objective(phi, np.repeat(flat, offsets.size))[0].reshape(flat.size, offsets.size)
        j = np.argmax(g, axis=1)
        better = g[np.arange(flat.size), j] > value[flat]
        start[flat] = np.where(better, phi.reshape(flat.size, -1)[np.arange(flat.size), j],
                               start[flat])
        value[flat] = np.maximum(value[flat], g[np.arange(flat.size), j])
    return start, value


def _best_per_row(s: int, rows: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Largest value per row; the first s entries are rows 0..s-1 in order (each row's best
    sample, always a crest), the rest are the extra crests of some rows."""
    best = values[:s].copy()
    np.maximum.at(best, rows[s:], values[s:])
    return best


def _grid_bound(phasors: np.ndarray, harmonics: np.ndarray, n: int) -> np.ndarray:
    """1/2 (pi/n)^2 max|f''| with max|f''| <= sum_h h^2 |P_h|, per row: the most a sampled
    extremum can miss the true one by (samples pi/n or less from it)."""
    h2 = np.asarray(harmonics, dtype=float) ** 2
    return 0.5 * (np.pi / n) ** 2 * (np.abs(phasors) @ h2)


def extrema(mean: float | np.ndarray, phasors: np.ndarray,
            harmonics: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(max, min) over phi of mean + Re sum_h P_h e^{i h phi} for each of S scalar series.

    ``phasors`` (S, H) complex; returns two arrays of shape (S,). Every candidate crest of f
    and of -f (maximizing -f is maximizing Re sum(-P) e^{i h phi}) is refined in one pass.
    """
    n = grid_points(harmonics)
    spacing = 2 * np.pi / n
    s = phasors.shape[0]
    samples = sampled(phasors, harmonics, n)  # (S, n)
    bound = _grid_bound(phasors, harmonics, n)
    r_max, c_max, *v_max = _candidates(samples, bound, 1.0)
    r_min, c_min, *v_min = _candidates(samples, bound, -1.0)
    p_rows = np.concatenate([phasors[r_max], -phasors[r_min]])

    def objective(p, sub):
        return derivatives(p_rows[sub], harmonics, p)

    g2_max = (np.abs(p_rows) @ np.asarray(harmonics, dtype=float) ** 2)
    start, value = _starts(objective, np.concatenate([c_max, c_min]),
                           *(np.concatenate([a, b]) for a, b in zip(v_max, v_min, strict=True)),
                           spacing, g2_max)
    refined = _ascend(objective, start, value, spacing)
    k = r_max.size
    return (mean + _best_per_row(s, r_max, refined[:k]),
            mean - _best_per_row(s, r_min, refined[k:]))


def norm_max(mean: np.ndarray, phasors: np.ndarray, harmonics: np.ndarray) -> np.ndarray:
    """max over phi of |mean + Re sum_h P_h e^{i h phi}| for S vector series.

    ``mean`` (m,) or (S, m), ``phasors`` (S, H, m); returns (S,). Refines g = |f|^2 with
    g' = 2 f.f' and g'' = 2 (f'.f' + f.f''); |g''| <= 2 (|f'|^2 + |f| |f''|) bounds the grid
    error.
    """
    n = grid_points(harmonics)
    mean = np.broadcast_to(np.asarray(mean, dtype=float), (phasors.shape[0], phasors.shape[2]))
    g = np.sum((mean[:, :, None] + sampled(phasors, harmonics, n)) ** 2, axis=1)  # (S, n)
    amp = np.linalg.norm(np.abs(phasors), axis=2)  # (S, H)
    h = np.asarray(harmonics, dtype=float)
    f_max = np.linalg.norm(mean, axis=1) + amp.sum(axis=1)
    g2_max = 2 * ((amp @ h) ** 2 + f_max * (amp @ h**2))
    bound = 0.5 * (np.pi / n) ** 2 * g2_max

    def objective_of(rows):
        p_rows, m_rows = phasors[rows], mean[rows]

        def objective(p, sub):
            f0, f1, f2 = derivatives(p_rows[sub], harmonics, p)
            f0 = f0 + m_rows[sub]
            return (np.sum(f0**2, axis=-1), 2 * np.sum(f0 * f1, axis=-1),
                    2 * np.sum(f1**2 + f0 * f2, axis=-1))
        return objective

    rows, cols, lo, mid, hi = _candidates(g, bound, 1.0)
    spacing = 2 * np.pi / n
    objective = objective_of(rows)
    start, value = _starts(objective, cols, lo, mid, hi, spacing, g2_max[rows])
    refined = _ascend(objective, start, value, spacing)
    return np.sqrt(_best_per_row(g.shape[0], rows, refined))
