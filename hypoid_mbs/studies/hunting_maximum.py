"""Maximum over the hunting-tooth cycle of a series that lives on the rotation orders.

f(x) = Re sum_m P_m e^{2 pi i m x / L} over x in [0, L) mesh cycles, with P_m nonzero only at
the rotation orders of :func:`hypoid_mbs.mesh.hunting_cycle.rotation_orders` (the dynamic mesh
force of a draw whose engaged pairs all carry load), is the sum of a pinion part a(x) of period
z1 mesh cycles (the multiples of L/z1) and a gear part b(x) of period z2 (the multiples of
L/z2):

    f(x) = a(x mod z1) + b(x mod z2).

Sampled T times per mesh cycle, a needs z1 T samples and b z2 T (two small inverse real FFTs,
exact: the same trigonometric sums) where f over the whole cycle needs L T; sample n of f is
a[n mod z1 T] + b[n mod z2 T]. The best sample is then found without forming all L T of them:
at the phase k in the mesh cycle, max_q f(q + k/T) <= max_i a(i + k/T) + max_j b(j + k/T)
(U_k), with equality for coprime tooth counts (by the Chinese remainder theorem mesh cycle q
takes every pair (q mod z1, q mod z2) once), so only the phases k whose U_k reaches the best
sample less the grid's error bound are looked at, and there only the pairs of pinion and gear
samples that can reach it. As in
:func:`hypoid_mbs.studies.tolerance.series_maximum`, every sampled crest within the error
bound 1/8 spacing^2 max|f''| of the best sample may hold the maximum. A crest is dropped
when its ceiling - the vertex of the parabola through it and its neighbours plus the
Lagrange remainder max|f'''| spacing^3 / (9 sqrt 3) of that parabola - stays below the best
sample, or below the refined maximum of its row's highest crest, which is refined first. The
others are refined by Newton steps on f' = 0 from the vertex (f, f', f'' of each part from
its own few orders), so the result is the same maximum to round-off. T = 32 samples per
mesh cycle (~11 per period of the third mesh harmonic) was the fastest of 16, 24, 32, 40 and
48 for the seed's draws (alternated runs, CPU time): fewer samples leave more crests to
refine, more cost FFT time.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.fft as sp_fft

SAMPLES_PER_CYCLE = 32  # T: > 2 x the harmonics per mesh cycle (each part's Nyquist)
NEWTON_STEPS = 3  # from the parabola vertex, O(spacing^3) off: quadratic convergence
STEP_TOLERANCE = 1e-9  # mesh cycles
CHUNK_ROWS = 512  # series whose samples are held at once
CANDIDATES = 4096  # crests refined together


def _samples(P: np.ndarray, period: int, t: int, spec: np.ndarray) -> np.ndarray:
    """Re sum_k P_k e^{2 pi i k x / period} (orders k = 1..K) on x = n / t, n < period t;
    ``spec`` (>= rows, period t // 2 + 1) is zero outside columns 1..K and is reused."""
    n = period * t
    part = spec[:P.shape[0]]
    np.multiply(P, 0.5 * n, out=part[:, 1:P.shape[1] + 1])
    return sp_fft.irfft(part, n=n, axis=1)


def hunting_maximum(A: np.ndarray, B: np.ndarray, teeth_pinion: int, teeth_gear: int,
                    samples_per_cycle: int = SAMPLES_PER_CYCLE) -> np.ndarray:
    """max over x of a(x mod z1) + b(x mod z2) for each row (module docstring).

    ``A`` (S, Ka): a's phasors at orders k = 1..Ka of its period z1 (hunting order
    k L/z1); ``B`` (S, Kb): b's at orders 1..Kb of its period z2 (hunting order k L/z2; zero
    where that order is one of a's)."""
    z1, z2, t = int(teeth_pinion), int(teeth_gear), int(samples_per_cycle)
    cycles = math.lcm(z1, z2)
    if 2 * max(A.shape[1] / z1, B.shape[1] / z2) >= t:
        raise ValueError("samples_per_cycle must exceed twice the harmonics per mesh cycle")
    s = A.shape[0]
    spacing = 1.0 / t  # in x (mesh cycles)
    wa = 2 * np.pi * np.arange(1, A.shape[1] + 1) / z1  # d/dx of each part's orders
    wb = 2 * np.pi * np.arange(1, B.shape[1] + 1) / z2
    # sample error bound 1/2 max|f''| (spacing/2)^2, and the parabola's: max|f'''| spacing^3
    # / (9 sqrt 3) (Lagrange remainder of the quadratic through a crest and its neighbours)
    quadratic = 0.125 * spacing**2 * (np.abs(A) @ wa**2 + np.abs(B) @ wb**2)
    cubic = spacing**3 / (9.0 * np.sqrt(3.0)) * (np.abs(A) @ wa**3 + np.abs(B) @ wb**3)
    q = np.arange(cycles)
    qa, qb = (q % z1) * t, (q % z2) * t  # each mesh cycle's first sample in a and in b
    total = cycles * t
    coprime = math.gcd(z1, z2) == 1
    crt = np.zeros((z1, z2), dtype=np.int64)
    crt[q % z1, q % z2] = q  # the mesh cycle where pinion cycle i meets gear cycle j
    meets = np.zeros((z1, z2), dtype=bool)
    meets[q % z1, q % z2] = True  # all pairs when z1, z2 are coprime
    best = np.empty(s)
    spec_a = np.zeros((min(s, CHUNK_ROWS), z1 * t // 2 + 1), dtype=complex)
    spec_b = np.zeros((min(s, CHUNK_ROWS), z2 * t // 2 + 1), dtype=complex)
    rows, points, values, ceilings = [], [], [], []
    for i in range(0, s, CHUNK_ROWS):
        a = _samples(A[i:i + CHUNK_ROWS], z1, t, spec_a)
        b = _samples(B[i:i + CHUNK_ROWS], z2, t, spec_b)
        m = a.shape[0]
        bound = quadratic[i:i + m]
        upper = a.reshape(m, z1, t).max(axis=1) + b.reshape(m, z2, t).max(axis=1)  # U_k
        if coprime:  # every (i, j) meets in one mesh cycle (CRT): max_q f at k is U_k
            first = upper.max(axis=1)
        else:
            r, k0 = np.arange(m), np.argmax(upper, axis=1)
            first = (a[r[:, None], qa + k0[:, None]]
                     + b[r[:, None], qb + k0[:, None]]).max(axis=1)
        # the phases k that can hold a sample within the bound of the best one, and at each
        # the pinion samples i and gear samples j that can (a_i + max b or max a + b_j reach
        # it): only their pairs (i, j), mesh cycle crt[i, j], are added up
        pr, pk = np.nonzero(upper >= (first - bound)[:, None])
        col_a = a.reshape(m, z1, t)[pr, :, pk]  # (pairs, z1)
        col_b = b.reshape(m, z2, t)[pr, :, pk]  # (pairs, z2)
        low = (first - bound)[pr]
        near = ((col_a >= (low - col_b.max(axis=1))[:, None])[:, :, None]
                & (col_b >= (low - col_a.max(axis=1))[:, None])[:, None, :] & meets)
        hp, hi, hj = np.nonzero(near)
        here = col_a[hp, hi] + col_b[hp, hj]
        top = first.copy()
        np.maximum.at(top, pr[hp], here)
        best[i:i + m] = top
        hit = here >= (top - bound)[pr[hp]]
        cr, here = pr[hp[hit]], here[hit]
        n = crt[hi[hit], hj[hit]] * t + pk[hp[hit]]  # sample indices n < L t
        prev, nxt = ((a[cr, (n + d) % total % (z1 * t)] + b[cr, (n + d) % total % (z2 * t)])
                     for d in (-1, 1))
        crest = (here >= prev) & (here >= nxt)
        cr, n, here, prev, nxt = cr[crest], n[crest], here[crest], prev[crest], nxt[crest]
        # the parabola's vertex and the bound on f above it in the crest's cell
        curvature = prev - 2.0 * here + nxt
        concave = curvature < 0.0
        shift = np.where(concave, 0.5 * (prev - nxt) / np.where(concave, curvature, -1.0), 0.0)
        vertex = here + 0.25 * (nxt - prev) * shift
        keep = vertex + cubic[cr + i] >= top[cr]
        rows.append(cr[keep] + i)
        points.append((n[keep] + np.clip(shift[keep], -0.5, 0.5)) * spacing)
        values.append(here[keep])
        ceilings.append(vertex[keep] + cubic[cr[keep] + i])
    rows, x = np.concatenate(rows), np.concatenate(points)
    values, ceiling = np.concatenate(values), np.concatenate(ceilings)
    # each row's highest crest first: its refined value then rules out every other crest
    # whose ceiling (vertex + cubic bound) stays below it
    order = np.lexsort((-ceiling, rows))  # by row, highest ceiling first
    lead = np.zeros(rows.size, dtype=bool)
    lead[order[np.diff(rows[order], prepend=-1) != 0]] = True
    for group in (np.flatnonzero(lead), None):
        if group is None:
            group = np.flatnonzero(~lead & (ceiling >= best[rows]))
        for k in range(0, group.size, CANDIDATES):
            g = group[k:k + CANDIDATES]
            values[g] = _ascend(A[rows[g]], B[rows[g]], z1, z2, x[g], values[g], spacing)
        np.maximum.at(best, rows[group], values[group])
    return best


def _powers(phase: np.ndarray, orders: int) -> np.ndarray:
    """e^{i k phase} for k = 1..K (S, K) in two levels, w^k = w^(k mod m) (w^m)^(k div m)
    with m ~ sqrt(K): ~2 sqrt(K) vector products and one broadcast product instead of K
    sequential ones; |w| = 1 to round-off, so the error grows like sqrt(K) eps."""
    m = max(1, math.isqrt(orders))
    w = np.exp(1j * phase)
    low = np.empty((phase.size, m), dtype=complex)  # w^0 .. w^(m-1)
    low[:, 0] = 1.0
    for k in range(1, m):
        np.multiply(low[:, k - 1], w, out=low[:, k])
    high = np.empty((phase.size, orders // m + 1), dtype=complex)  # w^0, w^m, w^2m ...
    high[:, 0] = 1.0
    step = low[:, m - 1] * w
    for k in range(1, high.shape[1]):
        np.multiply(high[:, k - 1], step, out=high[:, k])
    return (high[:, :, None] * low[:, None, :]).reshape(phase.size, -1)[:, 1:orders + 1]


def _part(P: np.ndarray, omega: float, x: np.ndarray) -> tuple[np.ndarray, np.ndarray,
                                                               np.ndarray]:
    """f, f', f'' in x of Re sum_k P_k e^{i k omega x} (orders k = 1..K), one x per row."""
    k = np.arange(1, P.shape[1] + 1, dtype=float)
    t = (P * _powers(omega * x, P.shape[1])) @ np.stack([np.ones_like(k), k, k * k],
                                                         axis=1).astype(complex)
    return t[:, 0].real, -omega * t[:, 1].imag, -omega**2 * t[:, 2].real


def _ascend(A: np.ndarray, B: np.ndarray, z1: int, z2: int, x: np.ndarray, value: np.ndarray,
            spacing: float) -> np.ndarray:
    """The highest value met by at most NEWTON_STEPS Newton steps on f'(x) = 0 from each
    start x (mesh cycles; steps clipped to a sample spacing). A start whose step falls below
    STEP_TOLERANCE has converged (its value then misses the crest by < 1/2 |f''| step^2,
    round-off) and is not evaluated again."""
    wa, wb = 2 * np.pi / z1, 2 * np.pi / z2
    x, value = x.astype(float), value.astype(float)
    active = np.arange(x.size)
    for step_no in range(NEWTON_STEPS + 1):
        parts = (_part(A[active], wa, x[active]), _part(B[active], wb, x[active]))
        g0, g1, g2 = (p + q for p, q in zip(*parts, strict=True))
        value[active] = np.maximum(value[active], g0)
        if step_no == NEWTON_STEPS:
            break
        step = np.clip(np.where(g2 < 0, -g1 / np.where(g2 < 0, g2, -1.0), 0.0),
                       -spacing, spacing)
        x[active] += step
        active = active[np.abs(step) >= STEP_TOLERANCE]
        if active.size == 0:
            break
    return value
