"""Maximum and minimum over one period of finite Fourier series, vectorized over many series.

(One idea, kept whole although over 400 lines: the certified fast path and the general path
share the sampling, the error bound and the Newton refinement, and each is proved against
the other in this file's terms.)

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

For a vector-valued series (a bearing force in t, r, a) the same is done on |f|^2; the
largest norm over many series (a study variant's speeds, :func:`largest_norm`) refines only
the series whose upper bound |mean| + sum |P_h| reaches a value another one is seen to reach.

:func:`extrema` of series of orders <= FAST_MAX_ORDER (a Kv curve's LTE harmonics) first
takes a cheaper exact path (:func:`_certified`, ~3x faster): it refines only the best sample
(and a second crest where one comes close) with one Halley step and one evaluation, without
active sets, and keeps the result where a certificate - a converged step, no higher point in
the crest's window (Taylor's theorem), every other sample below the result by more than the
grid error bound - proves it global. The few series it cannot prove (three crests of nearly
equal height; ~0.3 % of a study's waveforms) go to the general routine above
(:func:`general_extrema`). Both are exact to round-off and agree to ~1e-15 of sum |P_h|.
"""

from __future__ import annotations

import functools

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
# The certified fast path (:func:`_certified`) for series of orders up to FAST_MAX_ORDER.
# Its certificate holds for any order; measured on the seed's tooth-pair mesh (orders 1..24)
# it proves ~90 % of a map's refinement waveforms and halves their cost (the rest go to the
# general routine as before).
FAST_MAX_ORDER = 32
FAST_WINDOW = 2  # samples either side of a crest's sample covered by the window test
FAST_NEWTON_STEPS = 2  # evaluations of f..f''' (the last gives the Taylor value)
FAST_STEP_TOLERANCE = 1e-5  # rad: the value's error is O(step^4) (see _certified)
CHUNK = 2048  # series per piece of extrema
# largest_norm: phases of the lower bound that selects the series norm_max refines, and the
# relative margin of the pruning, far above the bounds' round-off (~1e-15)
PROBE_PHASES = 8
PRUNE_MARGIN = 1e-9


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


@functools.lru_cache(maxsize=32)
def _basis(harmonics: tuple[float, ...], n: int) -> np.ndarray:
    """(2H, n) rows cos h phi_j, -sin h phi_j on phi_j = 2 pi j/n (read-only, cached)."""
    arg = np.multiply.outer(np.asarray(harmonics, dtype=float), 2 * np.pi * np.arange(n) / n)
    basis = np.empty((2 * arg.shape[0], n))
    basis[0::2], basis[1::2] = np.cos(arg), -np.sin(arg)
    basis.flags.writeable = False
    return basis


def sampled(phasors: np.ndarray, harmonics: np.ndarray, n: int) -> np.ndarray:
    """Re sum_h P_h e^{i h phi_j} on phi_j = 2 pi j/n: shape (S, *m, n).

    One real matrix product: the complex phasors viewed as interleaved (Re, Im) pairs times
    rows (cos h phi, -sin h phi) - several times faster than two products on strided views.
    """
    basis = _basis(tuple(float(x) for x in np.asarray(harmonics).ravel()), n)
    p = phasors if phasors.ndim == 2 else np.moveaxis(phasors, 1, -1)  # (S, *m, H)
    return np.ascontiguousarray(p, dtype=complex).view(np.float64) @ basis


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


def general_extrema(mean: float | np.ndarray, phasors: np.ndarray,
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


def _powers(e: np.ndarray, h: np.ndarray) -> np.ndarray:
    """e^h for the orders h (S, H) by repeated products of e = e^{i phi} (h = 1..H) or
    else through the phase."""
    if np.array_equal(h, np.arange(1, h.size + 1)):
        rot = np.empty((e.size, h.size), dtype=complex)
        rot[:, 0] = e
        for k in range(1, h.size):
            np.multiply(rot[:, k - 1], e, out=rot[:, k])
        return rot
    return np.exp(1j * np.multiply.outer(np.angle(e), h))


def _weights(harmonics: np.ndarray) -> np.ndarray:
    """(2H, 4): f = sum Re T, f' = -sum h Im T, f'' = -sum h^2 Re T, f''' = sum h^3 Im T
    for the terms T_h = P_h e^{i h phi} viewed as (Re, Im) pairs."""
    h = np.asarray(harmonics, dtype=float)
    w = np.zeros((2 * h.size, 4))
    w[0::2, 0], w[1::2, 1], w[0::2, 2], w[1::2, 3] = 1.0, -h, -h**2, h**3
    return w


def _refine(p: np.ndarray, h: np.ndarray, j: np.ndarray, lo: np.ndarray, top: np.ndarray,
            hi: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """The crest of each series p (R, H) at its sample j (samples lo, top, hi at j - 1, j,
    j + 1): (value, certified) - the value exact, and the crest the only one within
    FAST_WINDOW spacings of sample j, where certified (tests 1 and 2 of :func:`_certified`).
    """
    weights_t = np.ascontiguousarray(_weights(h).T)  # (4, 2H)
    curvature = lo - 2 * top + hi  # vertex of the parabola through the three samples
    with np.errstate(divide="ignore", invalid="ignore"):
        offset = np.clip(0.5 * (lo - hi) / curvature, -0.5, 0.5)
    phi = (j + np.where(curvature < 0, offset, 0.0)) * spacing
    for step_no in range(FAST_NEWTON_STEPS):
        e = np.empty(phi.size, dtype=complex)
        e.real, e.imag = np.cos(phi), np.sin(phi)  # ~1.6x faster than np.exp(1j phi)
        # f, f', f'', f''' as contiguous rows (4, R): strided columns cost as much again
        f0, f1, f2, f3 = weights_t @ (p * _powers(e, h)).view(np.float64).T
        concave = f2 < 0
        f2_neg = np.where(concave, f2, -1.0)
        newton = np.where(concave, -f1 / f2_neg, 0.0)
        if step_no < FAST_NEWTON_STEPS - 1:
            # Halley's step (cubic convergence; f''' comes with the same product):
            # -f'/(f'' - f' f'''/(2 f'')) = newton / (1 + newton f'''/(2 f''))
            with np.errstate(divide="ignore", invalid="ignore"):
                halley = newton / (1.0 + 0.5 * newton * f3 / f2_neg)
            phi += np.clip(np.where(np.isfinite(halley), halley, 0.0), -spacing, spacing)
    m4 = np.abs(p) @ h**4
    radius = np.abs(phi - j * spacing) + FAST_WINDOW * spacing
    small = concave & (np.abs(newton) <= FAST_STEP_TOLERANCE)
    dl = np.where(small, newton, 0.0)
    value = np.maximum(f0 + dl * (f1 + dl * (f2 / 2 + dl * f3 / 6)), top)
    ok = (small & np.isfinite(lo) & np.isfinite(hi)
          & (0.5 * f2 + np.abs(f3) * radius / 6 + m4 * radius**2 / 24 < 0))
    return value, ok


def _certified(phasors: np.ndarray, harmonics: np.ndarray
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Bound-and-refine of the best sample (and, if needed, the second crest), certified.

    (max, min, certified) of Re sum_h P_h e^{i h phi} (no mean) for S series; f and -f (the
    minimum) of all series as one vectorized set of 2 S, no active set. Sample on N points
    (spacing 2 pi/N), take the best sample j, start at the vertex of its parabola, take
    FAST_NEWTON_STEPS - 1 Halley steps on f' = 0 to phi_1 and evaluate f..f''' there; with
    delta = -f'/f'' the value is the Taylor polynomial f + f' delta + f'' delta^2/2 +
    f''' delta^3/6 at phi_1 + delta. That is the maximum, exact to round-off, when

    1. |delta| <= FAST_STEP_TOLERANCE with f''(phi_1) < 0: the distance of phi_1 + delta from
       the crest is O(delta^2), the value's error O(delta^4) (~1e-19 of sum h^4 |P_h|);
    2. the window |phi - phi_j| <= FAST_WINDOW spacings, which lies within
       R = |phi_1 - phi_j| + FAST_WINDOW spacings of phi_1, holds no higher point: by
       Taylor's theorem about the crest (f' = 0 there) f(crest + t) <= f(crest) -
       t^2 (|f''|/2 - |f'''| |t|/6 - M4 t^2/24), M4 = sum h^4 |P_h| >= max|f''''|, and the
       bracket is > 0 for all |t| <= R when it is at R;
    3. every sample outside the open window (|k - j| >= FAST_WINDOW, mod N) is below the
       value by more than 1/2 (pi/N)^2 M2, M2 = sum h^2 |P_h|: on a grid interval
       f <= max(f_k, f_k+1) + M2 spacing^2/8 (linear interpolation error), so nothing
       outside the window reaches it.

    A series failing only test 3 - a second crest of nearly the same height, common at low
    speeds where the three LTE orders are alike - has that crest (the best sample outside
    the window) refined and certified the same way, and test 3 repeated outside both
    windows against the higher of the two. What fails still is left to
    :func:`general_extrema`.
    """
    h = np.asarray(harmonics, dtype=float)
    s = phasors.shape[0]
    n = grid_points(harmonics)
    spacing = 2 * np.pi / n
    g = sampled(phasors, harmonics, n)  # (S, n)
    rows = np.arange(s)
    wrap = np.arange(-FAST_WINDOW, n + FAST_WINDOW) % n  # (j + d) mod n by a look-up
    j_max, j_min = np.argmax(g, axis=1), np.argmin(g, axis=1)
    cols = [[wrap[j_max + (d + FAST_WINDOW)], wrap[j_min + (d + FAST_WINDOW)]]
            for d in range(1 - FAST_WINDOW, FAST_WINDOW)]
    vals = [[g[rows, c_max], g[rows, c_min]] for c_max, c_min in cols]
    # The best sample outside each window: the window masked, arg-reduced and gathered (a
    # plain max over short rows is ~5x slower than argmax).
    for c_max, _ in cols:
        g[rows, c_max] = -np.inf
    k_max = np.argmax(g, axis=1)
    outside_max = g[rows, k_max]
    for (c_max, _), (v_max, _) in zip(cols, vals, strict=True):
        g[rows, c_max] = v_max
    for _, c_min in cols:
        g[rows, c_min] = np.inf
    k_min = np.argmin(g, axis=1)
    outside = np.concatenate([outside_max, -g[rows, k_min]])
    for (_, c_min), (_, v_min) in zip(cols, vals, strict=True):
        g[rows, c_min] = v_min
    mid = FAST_WINDOW - 1
    lo, top, hi = (np.concatenate([v[0], -v[1]]) for v in (vals[mid - 1], vals[mid],
                                                          vals[mid + 1]))
    j = np.concatenate([j_max, j_min])
    p2 = np.concatenate([phasors, -phasors])
    value, ok = _refine(p2, h, j, lo, top, hi, spacing)
    m2 = np.abs(phasors) @ h**2
    bound = 0.5 * (np.pi / n) ** 2 * np.concatenate([m2, m2])
    clear = outside + bound < value
    second = np.flatnonzero(ok & ~clear)
    if second.size:
        # sign * samples of those series, both windows masked in turn
        r = second % s
        sign = np.where(second < s, 1.0, -1.0)
        gs = sign[:, None] * g[r]
        sub = np.arange(second.size)
        for dd in range(1 - FAST_WINDOW, FAST_WINDOW):
            gs[sub, wrap[j[second] + (dd + FAST_WINDOW)]] = -np.inf
        k = np.concatenate([k_max, k_min])[second]
        with np.errstate(invalid="ignore"):  # a neighbour in the first window is -inf
            v2, ok2 = _refine(p2[second], h, k, gs[sub, wrap[k + FAST_WINDOW - 1]],
                              gs[sub, k], gs[sub, wrap[k + FAST_WINDOW + 1]], spacing)
        for dd in range(1 - FAST_WINDOW, FAST_WINDOW):
            gs[sub, wrap[k + (dd + FAST_WINDOW)]] = -np.inf
        best = np.maximum(value[second], v2)
        clear[second] = ok2 & (gs[sub, np.argmax(gs, axis=1)] + bound[second] < best)
        value[second] = best
    ok &= clear
    return value[:s], -value[s:], ok[:s] & ok[s:]


def extrema(mean: float | np.ndarray, phasors: np.ndarray,
            harmonics: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(max, min) over phi of mean + Re sum_h P_h e^{i h phi} for each of S scalar series.

    ``phasors`` (S, H) complex; returns two arrays of shape (S,). In pieces of CHUNK series
    (their temporaries then stay in cache: several times faster than one call over 1e5
    series). Each piece: for orders up to FAST_MAX_ORDER the certified refinement of the
    best sample (:func:`_certified`; nearly every series of a Kv curve passes), and for the
    series it cannot certify - and all series of higher orders - :func:`general_extrema`,
    which refines every sampled crest within the grid's error bound.
    """
    phasors = np.asarray(phasors)
    s = phasors.shape[0]
    mean = np.broadcast_to(np.asarray(mean, dtype=float), (s,))
    f_max, f_min = np.empty(s), np.empty(s)
    if s and np.max(harmonics) <= FAST_MAX_ORDER:
        bad = []
        for lo in range(0, s, CHUNK):
            sl = slice(lo, min(lo + CHUNK, s))
            f_max[sl], f_min[sl], ok = _certified(
                np.ascontiguousarray(phasors[sl], dtype=complex), harmonics)
            bad.append(lo + np.flatnonzero(~ok))
        bad = np.concatenate(bad)
    else:
        bad = np.arange(s)
    for lo in range(0, bad.size, CHUNK):  # all uncertified series together, in pieces
        rows = bad[lo:lo + CHUNK]
        f_max[rows], f_min[rows] = general_extrema(0.0, phasors[rows], harmonics)
    return mean + f_max, mean + f_min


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


def largest_norm(mean: np.ndarray, phasors: np.ndarray, harmonics: np.ndarray) -> np.ndarray:
    """max over series and phases of |mean_g + Re sum_h P_gsh e^{i h phi}| per group g:
    ``mean`` (G, m), ``phasors`` (G, S, H, m) -> (G,): the largest of :func:`norm_max` over
    each group's S series (a study variant's speeds), without refining most of them.

    Only the series that can hold the maximum go to :func:`norm_max`: a series whose upper
    bound |mean| + sum_h |P_h| (triangle inequality; |Re v| <= |v| for a complex vector v)
    is below the largest lower bound of its group - the norm at PROBE_PHASES phases of any
    of its series, values the waveforms do reach - cannot hold it (away from resonances
    that is nearly all of them). The maximum is the same as over all series: what is left
    out is below a value the kept series reach.
    """
    g, s, h, _ = phasors.shape
    flat = phasors.reshape(g * s, h, -1)
    lower, upper = _norm_bounds(mean, phasors, harmonics)
    # the margin: the bounds' own round-off (a few eps of |mean| + sum |P|) never drops a
    # series within it of the maximum; a NaN bound drops nothing (norm_max then gives the
    # NaN an unpruned evaluation gives)
    keep = np.flatnonzero(~(upper < lower[:, None] * (1.0 - PRUNE_MARGIN)).ravel())
    top = np.concatenate([norm_max(mean[k // s], flat[k], harmonics)
                          for k in np.array_split(keep, max(1, -(-keep.size // CHUNK)))])
    out = np.full(g, -np.inf)
    np.maximum.at(out, keep // s, top)
    return out


def _norm_bounds(mean: np.ndarray, phasors: np.ndarray, harmonics: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Of :func:`largest_norm`'s groups: the largest norm at PROBE_PHASES phases over each
    group's series (G,), a value reached, and each series' upper bound |mean| + sum_h |P_h|
    (G, S)."""
    g, s, h, m = phasors.shape
    # squared norms as sums of the components (a reduction over the short middle axis
    # costs several times more)
    f = sampled(phasors.reshape(g * s, h, m), harmonics, PROBE_PHASES).reshape(
        g, s, m, PROBE_PHASES) + mean[:, None, :, None]
    lower = np.sqrt(np.max(sum(f[:, :, j] ** 2 for j in range(m)), axis=(1, 2)))
    comp = np.swapaxes(phasors, 2, 3)  # (G, S, m, H)
    size = np.sqrt(sum(comp[:, :, j].real ** 2 + comp[:, :, j].imag ** 2 for j in range(m)))
    return lower, np.linalg.norm(mean, axis=1)[:, None] + size @ np.ones(h)
