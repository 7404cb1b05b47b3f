"""Maximum over the hunting-tooth cycle of a series that lives on the rotation orders.

f(x) = Re sum_m P_m e^{2 pi i m x / L} over x in [0, L) mesh cycles, with P_m nonzero only at
the rotation orders of :func:`hypoid_mbs.mesh.hunting_cycle.rotation_orders` (the dynamic mesh
force of a draw whose engaged pairs all carry load), is the sum of a pinion part a(x) of period
z1 mesh cycles (the multiples of L/z1) and a gear part b(x) of period z2 (the multiples of
L/z2):

    f(x) = a(x mod z1) + b(x mod z2).

**Samples.** Sampled T times per mesh cycle, a needs z1 T samples and b z2 T (two small
inverse real FFTs, exact: the same trigonometric sums) where f over the whole cycle needs L T;
sample n of f is a[n mod z1 T] + b[n mod z2 T]. At the phase k in the mesh cycle,
max_q f(q + k/T) <= max_i a(i + k/T) + max_j b(j + k/T) (U_k), with equality for coprime tooth
counts (by the Chinese remainder theorem mesh cycle q takes every pair (q mod z1, q mod z2)
once). The best sample is U's maximum (coprime) or the best of the L samples at U's best
phase.

**Bounds** (M_p = sum |P_m| omega_m^p >= max |f^(p)|, omega_m the order's angular frequency
per mesh cycle; h = 1/T):

- between two samples f stays below the higher one plus M_2 h^2/8 (the linear
  interpolant's error), so a sample below the best known value less that bound has no
  higher point beside it;
- around a sampled crest n (f_n >= f_{n+-1}), f on [x_{n-1}, x_{n+1}] stays below the
  maximum of the quartic through f_{n-2} .. f_{n+2} plus its interpolation remainder
  M_5 h^5 max_{|u|<=1} |u (u^2 - 1)(u^2 - 4)| / 5! (the crest's **ceiling**; the quartic's
  maximum is bounded above by its concavity, or by the sum of its coefficients' sizes where
  it is not concave); the parabola through f_{n-1} .. f_{n+1} plus M_3 h^3 / (9 sqrt 3)
  (the quadratic interpolant's remainder) is a looser ceiling, tried first as it is cheaper;
- a refined crest (below) is its local maximum to within ACCURACY sum |P_m|, certified.

**Search.** In each chunk of rows the best sample's crest (the lead) is refined first; its
value then sets the threshold: only the samples within M_2 h^2/8 of it are looked at (the
phases whose U_k reaches it, and there only the pairs of pinion and gear samples that can),
only those that are sampled crests, and of those only the ones whose ceiling reaches the
lead's value. They are refined after all chunks, each row's highest ceiling first, and the
rest only if their ceiling still reaches the row's best refined value. Every pruning compares
an upper bound with a value some point of f reaches, with the margin ACCURACY sum |P_m|; the
result is the same maximum as an exhaustive refinement of every sampled crest, to round-off.

**Refinement** (:func:`_refine`): f .. f'''' of both parts at the quartic's vertex (each part
from its own few orders), the quartic Taylor polynomial q(t) about it and its maximum t_c.
With delta = -f'/f'' and R = 2 |delta|: if 2 M_3 |delta| < -f'', f' is monotone on |t| <= R
and changes sign there (the crest lies within R); if also kappa = -f'' - |f'''| R -
|f''''| R^2/2 > 0, q is concave there with curvature below -kappa, and by Taylor's theorem

    q(t_c) - M_5 |t_c|^5 / 120 <= max f <= q(t_c) + q'(t_c)^2 / (2 kappa) + M_5 R^5 / 120;

the crest is accepted with the value q(t_c) when the bracket is below ACCURACY sum |P_m|,
else the start moves to t_c and the test repeats (at most REFINE_STEPS evaluations; 1.07 per
crest on the seed's grade-6 draws, 1.15 crests per row).

T = 24 samples per mesh cycle (8 per period of the third mesh harmonic) and chunks of 512
rows were the fastest of T = 24, 28, 32, 40 and 256 to 1024 rows for the seed's draws
(alternated runs, CPU time; 28 and 32 within the noise; re-measured with single-precision
samples, where T = 20 and chunks of 4096 rows were slower): fewer samples leave more crests
within the bound, more cost FFT time (the gear part's z2 T points; the prime 41 makes that
transform ~2x slower per point than a power of two).

**Single-precision samples.** The samples only choose where to look: the values the result is
made of come from the refinement, in double precision from the phasors. So the two inverse
FFTs run in single precision (half the time, and half the memory traffic of the maxima over
the cycles that follow), and every test on a sample allows for its rounding: an FFT of
length N computes each sample to within ROUNDING_FACTOR eps (log2 N + 1) sqrt(N) sum |P_m| of
the exact sum (eps = 2^-24; from the FFT's L2 error bound, Higham, *Accuracy and Stability of
Numerical Algorithms*, 2nd ed., Thm 24.2, ~5 eps log2 N of the norm, with a factor of >2 to
spare and the infinity norm bounded by the L2 norm), so a sample is kept when it is within
that rounding of a threshold, and a ceiling built from samples is raised by the rounding
times the interpolant's Lebesgue constant (1.25 for the parabola, 89/64 for the quartic on
|u| <= 1: SPREAD = 1.5 covers both). For the seed's grade-6 draws the rounding is 1.6e-4 of
sum |P_m| (the measured error is ~0.4 % of that), against a sample-spacing bound M_2 h^2/8 of
0.6-0.9 %: 2 % more candidate samples, and 0.23 crests per row refined besides the lead
against 0.18 with exact samples (measured on 8000 rows).
"""

from __future__ import annotations

import math

import numpy as np

from hypoid_mbs.solvers.analytic.periodic_extrema import _weights

SAMPLES_PER_CYCLE = 24  # T: > 2 x the harmonics per mesh cycle (each part's Nyquist)
CHUNK_ROWS = 512  # series whose samples are held at once
REFINE_STEPS = 6  # evaluations per crest at most (one or two in practice)
# Certified error of a refined crest, of sum |P_m|: above the round-off of the ~150-term sums
# (~sqrt(150) eps ~ 1e-15), far below any physical difference.
ACCURACY = 1e-14
_U2 = (15.0 - math.sqrt(145.0)) / 10.0  # u^2 where u (u^2 - 1)(u^2 - 4) is extremal on |u|<1
QUARTIC_REMAINDER = math.sqrt(_U2) * (1.0 - _U2) * (4.0 - _U2) / 120.0  # 1.4187 / 5!
PARABOLA_REMAINDER = 1.0 / (9.0 * math.sqrt(3.0))  # max_{|u|<=1} |u (u^2 - 1)| / 3!
SAMPLE_PRECISION = np.complex64  # the samples' FFTs (module docstring)
ROUNDING_FACTOR = 8.0  # of eps (log2 N + 1) sqrt(N) sum |P_m|: a sample's rounding bound
QUARTIC, PARABOLA = (-2, -1, 0, 1, 2), (-1, 0, 1)  # their samples about a crest
SPREAD = 1.5  # >= the Lebesgue constants of the parabola (1.25) and the quartic (89/64)


def sample_rounding(n: int) -> float:
    """Bound on |computed - exact| of a sample from the single-precision inverse FFT of
    length n, per unit sum |P_m| (module docstring)."""
    eps = float(np.finfo(np.float32).eps) / 2.0  # unit round-off 2^-24
    return ROUNDING_FACTOR * eps * (math.log2(n) + 1.0) * math.sqrt(n)


def _samples(P: np.ndarray, n: int, spec: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Re sum_k P_k e^{2 pi i k j / n} (orders k = 1..K) on j < n for each row; ``spec``
    (>= rows, n // 2 + 1) is zero outside columns 1..K and is reused, as is ``out``."""
    rows = P.shape[0]
    part = spec[:rows]
    np.multiply(P, 0.5 * n, out=part[:, 1:P.shape[1] + 1])
    return np.fft.irfft(part, n=n, axis=1, out=out[:rows])


def _cycle_maximum(x: np.ndarray) -> np.ndarray:
    """max over axis 1 of x (rows, cycles, phases) by halving: numpy's reduction over a middle
    axis loops over the short phase axis row by row, ~3x slower."""
    while x.shape[1] > 1:
        half = x.shape[1] // 2
        y = np.maximum(x[:, :half], x[:, half:2 * half])
        if x.shape[1] % 2:
            np.maximum(y[:, :1], x[:, 2 * half:], out=y[:, :1])
        x = y
    return x[:, 0]


def _moments(P: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """M_p = sum_k |P_k| omega_k^p for p = 0..5 (rows, 6): bounds on |f^(p)|."""
    return np.abs(P) @ (omega[:, None] ** np.arange(6.0))


def part_moments(c: np.ndarray, gain: np.ndarray, teeth: int) -> np.ndarray:
    """The bounds M_0 .. M_5 (V, S, 6) of one part's series with phasors P = c G (c: V
    draws' coefficients at the part's orders 1..K, G: S speeds' gains), from the factors:
    |c_k G_k| = |c_k| |G_k|, so M_p = (|c| omega^p) |G|^T, one product instead of |P| of
    every row. ``teeth``: the part's period in mesh cycles."""
    omega = 2 * np.pi * np.arange(1, c.shape[1] + 1) / teeth
    weighted = np.abs(c)[:, None, :] * (omega ** np.arange(6.0)[:, None])  # (V, 6, K)
    m = (weighted.reshape(-1, c.shape[1]) @ np.abs(gain).T).reshape(c.shape[0], 6, -1)
    return m.transpose(0, 2, 1)


def _parabola_crest(f: np.ndarray, remainder: np.ndarray) -> np.ndarray:
    """A ceiling on f over |u| <= 1 about each sampled crest from the samples f (3, c) at
    u = -1, 0, 1: the vertex of the parabola through them (inside |u| <= 1/2 at a crest)
    plus the quadratic interpolant's remainder M_3 h^3 / (9 sqrt 3) (``remainder``)."""
    curvature = f[0] - 2.0 * f[1] + f[2]  # <= 0 at a crest
    return (f[1] - (f[2] - f[0])**2 / (8.0 * np.where(curvature < 0.0, curvature, -np.inf))
            + remainder)


def _quartic_crest(f: np.ndarray, remainder: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The quartic through the samples f (5, c) at u = -2..2 (sample spacings) about each
    crest: its vertex u* in [-1, 1] and a ceiling on f over |u| <= 1 (module docstring)."""
    fm2, fm1, f0, f1, f2 = f
    d1, d2 = f1 - fm1, f2 - fm2
    s1, s2 = f1 + fm1 - 2.0 * f0, f2 + fm2 - 2.0 * f0
    c1, c3 = (8.0 * d1 - d2) / 12.0, (d2 - 2.0 * d1) / 12.0
    c2, c4 = (16.0 * s1 - s2) / 24.0, (s2 - 4.0 * s1) / 24.0
    kappa = -(2.0 * c2 + 6.0 * np.abs(c3) + 12.0 * np.maximum(c4, 0.0))  # -max p'' on |u|<=1
    concave = kappa > 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.clip(np.where(c2 < 0.0, -0.5 * c1 / np.where(c2 < 0.0, c2, -1.0), 0.0), -1, 1)
        for _ in range(3):  # Newton on p' = 0: from the parabola's vertex, concave p
            p2 = 2.0 * c2 + u * (6.0 * c3 + 12.0 * c4 * u)
            p1 = c1 + u * (2.0 * c2 + u * (3.0 * c3 + 4.0 * c4 * u))
            u = np.clip(np.where(concave, u - p1 / np.where(concave, p2, -1.0), u), -1, 1)
        p = f0 + u * (c1 + u * (c2 + u * (c3 + c4 * u)))
        p1 = c1 + u * (2.0 * c2 + u * (3.0 * c3 + 4.0 * c4 * u))
        # concave: p(v) <= p(u) + p'(u)(v - u) - kappa (v - u)^2 / 2 <= p(u) + p'^2/(2 kappa)
        top = np.where(concave, p + p1**2 / (2.0 * np.where(concave, kappa, 1.0)),
                       f0 + np.abs(c1) + np.maximum(c2, 0.0) + np.abs(c3)
                       + np.maximum(c4, 0.0))
    return u, top + remainder


class _Part:
    """One part's series Re sum_k P_k e^{i k omega x} (orders k = 1..K) and its first four
    derivatives in x (mesh cycles), one x per row.

    e^{i k phi} in two levels, k = q m + r: (w^m)^q w^r with m ~ sqrt(K), ~2 sqrt(K) vector
    products and one broadcast product instead of K sequential ones (|w| = 1 to round-off,
    so the error grows like sqrt(K) eps); the terms P_k e^{i k phi} then give the five sums
    as one real product with the weights of
    :func:`hypoid_mbs.solvers.analytic.periodic_extrema._weights` and sum k^4 Re T. The
    scratch array is kept: a fresh one per evaluation would be mapped and unmapped by the
    allocator each time (the page faults cost as much as the arithmetic)."""

    def __init__(self, orders: int, omega: float, rows: int):
        self.orders, self.omega = orders, omega
        self.low = max(1, math.isqrt(orders + 1))  # m
        self.high = -(-(orders + 1) // self.low)  # q = 0 .. Q - 1 covers k = 0 .. K
        width = self.low * self.high
        k = np.arange(width)
        weights = np.zeros((2 * width, 5))  # f .. f'''' (f'''' = sum k^4 Re T)
        weights[:, :4], weights[0::2, 4] = _weights(k), k.astype(float) ** 4
        weights[:2], weights[2 * (orders + 1):] = 0.0, 0.0  # no order 0, none beyond K
        self.weights = weights * omega ** np.arange(5.0)  # d/dx = omega d/dphi
        self.scratch = np.empty(rows * width, dtype=complex)

    def __call__(self, P: np.ndarray, x: np.ndarray) -> np.ndarray:
        """f, f', f'', f''', f'''' (5, S) at x (S,) of the series with phasors P (S, K)."""
        s, m, q = x.size, self.low, self.high
        phase = self.omega * x
        w = np.empty(s, dtype=complex)
        w.real, w.imag = np.cos(phase), np.sin(phase)
        # w^0 .. w^(m-1), then w^0, w^m, w^2m ...: running products (cumprod, one call)
        low = np.empty((s, m), dtype=complex)
        low[:, 0], low[:, 1:] = 1.0, w[:, None]
        np.cumprod(low, axis=1, out=low)
        high = np.empty((s, q), dtype=complex)
        high[:, 0], high[:, 1:] = 1.0, (low[:, m - 1] * w)[:, None]
        np.cumprod(high, axis=1, out=high)
        if self.scratch.size < s * m * q:  # more crests than rows in a chunk
            self.scratch = np.empty(s * m * q, dtype=complex)
        terms = self.scratch[:s * m * q].reshape(s, q, m)
        np.multiply(high[:, :, None], low[:, None, :], out=terms)
        terms = terms.reshape(s, q * m)
        used = terms[:, 1:self.orders + 1]
        np.multiply(used, P, out=used)
        return (terms.view(np.float64) @ self.weights).T


def _refine(A: np.ndarray, B: np.ndarray, parts: tuple[_Part, _Part], t: int, n: np.ndarray,
            u: np.ndarray, moments: np.ndarray) -> np.ndarray:
    """The local maximum of f = a + b about each crest: sample n (an index into the L t
    samples of the hunting cycle) moved by u samples, each row of A, B (and of the bounds
    ``moments``, M_0 .. M_5) one crest; certified to ACCURACY sum |P| (module docstring).
    A crest not certified within REFINE_STEPS evaluations keeps the highest value met (a
    value f reaches)."""
    part_a, part_b = parts
    z1, z2 = (round(2.0 * np.pi / p.omega) for p in parts)
    # the position in a's and in b's period (samples), kept small for the phases' accuracy
    xa, xb = (n % (z1 * t)) + np.asarray(u, dtype=float), (n % (z2 * t)) + u
    m0, m3, m5 = moments[:, 0], moments[:, 3], moments[:, 5]
    value = np.full(n.size, -np.inf)
    active = np.arange(n.size)  # the crests not certified yet; A, B, ... hold their rows
    for _ in range(REFINE_STEPS):
        g0, g1, g2, g3, g4 = part_a(A, xa / t) + part_b(B, xb / t)
        with np.errstate(divide="ignore", invalid="ignore"):
            concave = g2 < 0.0
            newton = np.where(concave, -g1 / np.where(concave, g2, -1.0), 0.0)
            radius = 2.0 * np.abs(newton)
            # q's curvature on |t| <= R stays below -kappa
            kappa = -g2 - radius * (np.abs(g3) + 0.5 * radius * np.abs(g4))
            ok = concave & (2.0 * m3 * np.abs(newton) < -g2) & (kappa > 0.0)
            # the quartic Taylor polynomial q's maximum on |t| <= R: Newton steps from delta
            tc = newton
            for _ in range(2):
                q1 = g1 + tc * (g2 + tc * (0.5 * g3 + tc * g4 / 6.0))
                q2 = g2 + tc * (g3 + 0.5 * tc * g4)
                tc = np.clip(tc - q1 / np.where(ok, q2, -1.0), -radius, radius)
            q1 = g1 + tc * (g2 + tc * (0.5 * g3 + tc * g4 / 6.0))
            q = g0 + tc * (g1 + tc * (0.5 * g2 + tc * (g3 / 6.0 + tc * g4 / 24.0)))
            spread = (q1**2 / (2.0 * np.where(ok, kappa, 1.0))
                      + m5 * (radius**5 + np.abs(tc)**5) / 120.0)
        # not certified: move to q's maximum (Newton's step where the crest is not bracketed
        # yet), or half a spacing uphill where f'' >= 0
        move = np.where(concave, np.clip(np.where(ok, tc, newton) * t, -1.0, 1.0),
                        0.5 * np.sign(g1))
        ok &= spread <= ACCURACY * m0
        value[active] = np.where(ok, q, np.maximum(value[active], g0))
        if ok.all():
            break
        left = ~ok
        active, A, B, m0, m3, m5 = active[left], A[left], B[left], m0[left], m3[left], m5[left]
        xa, xb = xa[left] + move[left], xb[left] + move[left]
    return value


def _refine_in_batches(A, B, parts, t, rows, n, u, moments) -> np.ndarray:
    out = np.empty(rows.size)
    for k in range(0, rows.size, CHUNK_ROWS):
        g = slice(k, k + CHUNK_ROWS)
        r = rows[g]
        out[g] = _refine(A[r], B[r], parts, t, n[g], u[g], moments[r])
    return out


def hunting_maximum(A: np.ndarray, B: np.ndarray, teeth_pinion: int, teeth_gear: int,
                    samples_per_cycle: int = SAMPLES_PER_CYCLE,
                    moments: np.ndarray | None = None) -> np.ndarray:
    """max over x of a(x mod z1) + b(x mod z2) for each row (module docstring).

    ``A`` (S, Ka): a's phasors at orders k = 1..Ka of its period z1 (hunting order
    k L/z1); ``B`` (S, Kb): b's at orders 1..Kb of its period z2 (hunting order k L/z2; zero
    where that order is one of a's). ``moments`` (S, 6): the bounds M_0 .. M_5 of a + b
    if the caller has them (:func:`part_moments`), else they are computed from A and B."""
    z1, z2, t = int(teeth_pinion), int(teeth_gear), int(samples_per_cycle)
    cycles = math.lcm(z1, z2)
    if 2 * max(A.shape[1] / z1, B.shape[1] / z2) >= t:
        raise ValueError("samples_per_cycle must exceed twice the harmonics per mesh cycle")
    s = A.shape[0]
    h = 1.0 / t  # sample spacing in x (mesh cycles)
    if moments is None:
        moments = (_moments(A, 2 * np.pi * np.arange(1, A.shape[1] + 1) / z1)
                   + _moments(B, 2 * np.pi * np.arange(1, B.shape[1] + 1) / z2))
    margin = ACCURACY * moments[:, 0]
    na, nb = z1 * t, z2 * t
    # a sample's rounding (both parts): every test on samples gives way by it
    rounding = sample_rounding(max(na, nb)) * moments[:, 0]
    cell = 0.125 * h**2 * moments[:, 2] + margin + rounding
    # the ceilings from rounded samples: their remainders plus the rounding times SPREAD
    remainder = QUARTIC_REMAINDER * h**5 * moments[:, 5] + SPREAD * rounding
    parabola = PARABOLA_REMAINDER * h**3 * moments[:, 3] + SPREAD * rounding
    q = np.arange(cycles)
    qa, qb = (q % z1) * t, (q % z2) * t  # each mesh cycle's first sample in a and in b
    coprime = math.gcd(z1, z2) == 1
    crt = np.zeros((z1, z2), dtype=np.int64)
    crt[q % z1, q % z2] = q  # the mesh cycle where pinion cycle i meets gear cycle j
    meets = np.zeros((z1, z2), dtype=bool)
    meets[q % z1, q % z2] = True  # all pairs when z1, z2 are coprime
    best = np.empty(s)
    chunk = min(s, CHUNK_ROWS)
    spec_a = np.zeros((chunk, na // 2 + 1), dtype=SAMPLE_PRECISION)
    spec_b = np.zeros((chunk, nb // 2 + 1), dtype=SAMPLE_PRECISION)
    real = np.finfo(SAMPLE_PRECISION).dtype
    out_a, out_b = np.empty((chunk, na), dtype=real), np.empty((chunk, nb), dtype=real)
    parts = (_Part(A.shape[1], 2 * np.pi / z1, chunk), _Part(B.shape[1], 2 * np.pi / z2, chunk))

    def near(a, b, r, n, offsets):  # f at samples n + offsets of rows r; L t = 0 mod z t
        m = n[None, :] + np.asarray(offsets)[:, None]
        return (a.ravel()[r * na + m % na] + b.ravel()[r * nb + m % nb]).astype(float)

    others = []
    for i in range(0, s, CHUNK_ROWS):
        a = _samples(A[i:i + CHUNK_ROWS], na, spec_a, out_a)
        b = _samples(B[i:i + CHUNK_ROWS], nb, spec_b, out_b)
        m = a.shape[0]
        a3, b3 = a.reshape(m, z1, t), b.reshape(m, z2, t)
        beta = _cycle_maximum(b3)
        upper = _cycle_maximum(a3) + beta  # U_k
        rows = np.arange(m)
        k0 = np.argmax(upper, axis=1)
        if coprime:  # the best sample pairs the best pinion and gear samples at phase k0
            q0 = crt[np.argmax(a3[rows, :, k0], axis=1), np.argmax(b3[rows, :, k0], axis=1)]
        else:
            q0 = np.argmax(a[rows[:, None], qa + k0[:, None]]
                           + b[rows[:, None], qb + k0[:, None]], axis=1)
        n0 = q0 * t + k0
        u0, _ = _quartic_crest(near(a, b, rows, n0, QUARTIC), remainder[i:i + m])
        # the lead: a value f reaches (refined in double precision; a rounded sample is not)
        lead = _refine(A[i:i + m], B[i:i + m], parts, t, n0, u0, moments[i:i + m])
        best[i:i + m] = lead
        low = lead - cell[i:i + m]
        # the phases k that can hold a sample within the bound of the lead, and at each the
        # pinion samples i and gear samples j that can (a_i + max b, then a_i + b_j reach it)
        pr, pk = np.nonzero(upper >= low[:, None])
        col_a, col_b = a3[pr, :, pk], b3[pr, :, pk]  # (phases, z1), (phases, z2)
        pi, ii = np.nonzero(col_a >= (low[pr] - beta[pr, pk])[:, None])
        here_a = col_a[pi, ii]
        pj, jj = np.nonzero(col_b[pi] >= (low[pr[pi]] - here_a)[:, None])
        ph, ii = pi[pj], ii[pj]
        if not coprime:
            hit = meets[ii, jj]
            ph, ii, jj, pj = ph[hit], ii[hit], jj[hit], pj[hit]
        r = pr[ph]
        n = crt[ii, jj] * t + pk[ph]
        f = near(a, b, r, n, PARABOLA)
        # a sampled crest of the rounded samples: where the exact ones peak between two
        # nearly equal samples, one of the two is a crest here, and either's ceiling spans it
        crest = (f[1] >= f[0]) & (f[1] >= f[2]) & (n != n0[r])
        # the parabola's ceiling (its vertex plus the quadratic's remainder) first: cheap, it
        # settles most crests (~6 in 7 on the seed's draws); the quartic's (tighter, two
        # samples more) for the rest
        crest &= _parabola_crest(f, parabola[i + r]) >= lead[r] - margin[i + r]
        r, n, f = r[crest], n[crest], f[:, crest]
        outer = near(a, b, r, n, (-2, 2))
        u, ceiling = _quartic_crest(np.stack([outer[0], *f, outer[1]]), remainder[i + r])
        keep = ceiling >= lead[r] - margin[i + r]
        others.append((r[keep] + i, n[keep], u[keep], ceiling[keep]))
    rows, n, u, ceiling = (np.concatenate(v) for v in zip(*others, strict=True))
    # each row's highest ceiling first: its refined value then rules out every other crest
    # whose ceiling stays below it
    order = np.lexsort((-ceiling, rows))
    first = np.zeros(rows.size, dtype=bool)
    first[order[np.diff(rows[order], prepend=-1) != 0]] = True
    for group in (np.flatnonzero(first), None):
        if group is None:
            group = np.flatnonzero(~first & (ceiling >= best[rows] - margin[rows]))
        values = _refine_in_batches(A, B, parts, t, rows[group], n[group], u[group], moments)
        np.maximum.at(best, rows[group], values)
    return best
