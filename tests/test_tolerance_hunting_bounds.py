"""The certified bounds the hunting maximum prunes with: the quartic ceiling of a sampled crest
and the refined crest's error, each against an independent dense evaluation of the series."""

from __future__ import annotations

import numpy as np

from hypoid_mbs.studies.hunting_maximum import (
    ACCURACY,
    PARABOLA_REMAINDER,
    QUARTIC_REMAINDER,
    SAMPLES_PER_CYCLE,
    _parabola_crest,
    _Part,
    _quartic_crest,
    _refine,
)

T = SAMPLES_PER_CYCLE  # samples per mesh cycle, as the hunting maximum takes them
DENSE = 4001  # points over a crest's two sample spacings: the dense reference


def _series(rng, orders):
    """A random series on a few frequencies up to 3 per mesh cycle (the seed's third mesh
    harmonic), sizes spread over decades so that single high orders dominate some crests."""
    omega = 2 * np.pi * rng.uniform(0.5, 3.0, orders)  # rad per mesh cycle
    P = (rng.normal(size=orders) + 1j * rng.normal(size=orders)) * rng.uniform(0, 1, orders)**3
    return omega, P


def _f(omega, P, x):
    return (P[None, :] * np.exp(1j * np.outer(x, omega))).real.sum(axis=1)


def test_crest_ceilings_bound_the_crest_and_need_their_remainders():
    """Every sampled crest (f_n >= f_n+-1) of 300 random series: the maximum of f over
    [x_n-1, x_n+1] from DENSE points (error below M_2 (2h/DENSE)^2/8 ~ 1e-8 of either
    remainder) stays below both ceilings - the quartic through 5 samples plus
    M_5 h^5 1.4187/5!, and the parabola through 3 plus M_3 h^3/(9 sqrt 3) (the remainders'
    constants are the module's: max |u (u^2-1)(u^2-4)|/5! and max |u (u^2-1)|/3! on
    |u| <= 1, 2 sqrt 3/9 = 0.3849 for the latter, checked here). Neither bound is
    slack: each polynomial alone misses the dense maximum at most crests, and at some crest
    the dense maximum lies within half the remainder of the ceiling, so a remainder half as
    large would fail the first assertion there."""
    rng = np.random.default_rng(3)
    h = 1.0 / T
    slack = {"quartic": [], "parabola": []}
    for _ in range(300):
        omega, P = _series(rng, 6)
        xs = rng.uniform(0, 10) + h * np.arange(-40, 41)
        fs = _f(omega, P, xs)
        remainder = {"quartic": QUARTIC_REMAINDER * h**5 * (np.abs(P) @ omega**5),
                     "parabola": PARABOLA_REMAINDER * h**3 * (np.abs(P) @ omega**3)}
        for c in range(2, xs.size - 2):
            if fs[c] >= fs[c - 1] and fs[c] >= fs[c + 1]:
                dense = _f(omega, P, xs[c] + h * np.linspace(-1.0, 1.0, DENSE)).max()
                ceiling = {
                    "quartic": _quartic_crest(fs[c - 2:c + 3].reshape(5, 1),
                                              np.array([remainder["quartic"]]))[1][0],
                    "parabola": _parabola_crest(fs[c - 1:c + 2].reshape(3, 1),
                                                np.array([remainder["parabola"]]))[0]}
                for k in slack:
                    slack[k].append((ceiling[k] - dense) / remainder[k])
    u = np.linspace(-1.0, 1.0, 200001)
    np.testing.assert_allclose(PARABOLA_REMAINDER, np.abs(u * (u * u - 1)).max() / 6, rtol=1e-9)
    np.testing.assert_allclose(QUARTIC_REMAINDER,
                               np.abs(u * (u * u - 1) * (u * u - 4)).max() / 120, rtol=1e-9)
    for k, v in slack.items():
        v = np.array(v)
        assert v.size > 1000, k
        assert v.min() >= 0.0, k
        assert np.mean(v < 1.0) > 0.3, k  # the polynomial's own maximum is below the truth
        assert v.min() < 0.5, k


def test_refined_crest_is_the_local_maximum_to_the_certified_accuracy():
    """Starts up to half a spacing off the crests of random two-part series (a: period 11
    mesh cycles, 33 orders; b: period 41, 123 orders, as the seed's parts): the refined value
    against the crest found by 60 bisection steps on f' (evaluated independently as a direct
    sum of exponentials) within ACCURACY sum |P| (the certificate's promise), and never above
    it by more than that."""
    rng = np.random.default_rng(11)
    z1, z2, rows = 11, 41, 48
    A = (rng.normal(size=(rows, 3 * z1)) + 1j * rng.normal(size=(rows, 3 * z1))) * 0.2
    A[:, z1 - 1::z1] *= 20.0  # the mesh orders carry most of the energy, as in a draw
    B = (rng.normal(size=(rows, 3 * z2)) + 1j * rng.normal(size=(rows, 3 * z2))) * 0.1
    B[:, z2 - 1::z2] = 0.0
    wa = 2 * np.pi * np.arange(1, 3 * z1 + 1) / z1
    wb = 2 * np.pi * np.arange(1, 3 * z2 + 1) / z2

    def derivative(r, x, p):  # d^p f / dx^p, direct sums (x reduced to each part's period)
        return sum(((1j * w) ** p * P[r] * np.exp(1j * w * (x % z))).real.sum()
                   for P, w, z in ((A, wa, z1), (B, wb, z2)))

    # a crest of each row: its best sample over the hunting cycle (the whole series at its
    # hunting orders 41 k and 11 k, one inverse FFT), bracketed by f' changing sign
    size = 451 * T
    spectrum = np.zeros((rows, size // 2 + 1), dtype=complex)
    spectrum[:, 41 * np.arange(1, 3 * z1 + 1)] += A * (size / 2)
    spectrum[:, 11 * np.arange(1, 3 * z2 + 1)] += B * (size / 2)
    n = np.argmax(np.fft.irfft(spectrum, n=size, axis=1), axis=1)
    truth = np.empty(rows)
    for r in range(rows):
        lo, hi = (n[r] - 1) / T, (n[r] + 1) / T
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if derivative(r, mid, 1) > 0 else (lo, mid)
        truth[r] = derivative(r, 0.5 * (lo + hi), 0)
    absolute = np.abs(np.concatenate([A, B], axis=1))
    omega = np.concatenate([wa, wb])
    moments = absolute @ (omega[:, None] ** np.arange(6.0))
    parts = (_Part(A.shape[1], 2 * np.pi / z1, rows), _Part(B.shape[1], 2 * np.pi / z2, rows))
    u = rng.uniform(-0.5, 0.5, rows)
    got = _refine(A, B, parts, T, n, u, moments)
    # the bisection's own error: round-off of the direct sums, ~1e-15 of sum |P|
    np.testing.assert_allclose(got, truth, rtol=0, atol=ACCURACY * moments[:, 0].min())


def test_tied_crests_of_a_pure_mesh_harmonic():
    """A single row whose only order is the first mesh harmonic P (no rotation orders): all
    451 crests of the hunting cycle tie, each ceiling reaches the lead, so every one is
    refined (more crests than the call has rows); the maximum is |P| exactly (closed form),
    to the certified accuracy."""
    from hypoid_mbs.studies.hunting_maximum import hunting_maximum

    A = np.zeros((1, 33), dtype=complex)
    A[0, 10] = 3.0 - 4.0j  # order 11 of the pinion part's period: the mesh frequency
    got = hunting_maximum(A, np.zeros((1, 123), dtype=complex), 11, 41)
    np.testing.assert_allclose(got, [5.0], rtol=0, atol=ACCURACY * 5.0)


def test_single_precision_samples_stay_within_their_rounding_bound():
    """The samples come from single-precision inverse FFTs; every test on them gives way by
    sample_rounding(N) sum |P| (an a-priori bound from the FFT's L2 error, with a factor to
    spare). Against double-precision FFTs of the same phasors (their own error ~1e-16 of
    sum |P|, nine decades below), for the parts' lengths at T = 24 and a longer one, and for
    spectra that load the rounding differently: random phasors of equal size, decades apart
    (a few dominate, as the mesh orders do in a draw), and a single order (all energy in one
    term). The bound must hold for every sample; it is not many decades loose either (the
    measured error is above 1e-4 of it), so it is a bound on this computation, not a
    placeholder."""
    from hypoid_mbs.studies.hunting_maximum import SAMPLE_PRECISION, _samples, sample_rounding

    rng = np.random.default_rng(5)
    rows = 64
    worst = 0.0
    for n, orders in ((11 * T, 33), (41 * T, 123), (41 * 40, 123)):
        flat = np.exp(2j * np.pi * rng.uniform(size=(rows, orders)))
        spread = flat * 10.0 ** rng.uniform(-4, 0, size=(rows, orders))
        single = np.zeros((rows, orders), dtype=complex)
        single[np.arange(rows), rng.integers(0, orders, rows)] = 1.0 + 1.0j
        for P in (flat, spread, single):
            exact = np.fft.irfft(np.pad(P, ((0, 0), (1, n // 2 - orders))) * (0.5 * n), n=n)
            spec = np.zeros((rows, n // 2 + 1), dtype=SAMPLE_PRECISION)
            out = np.empty((rows, n), dtype=np.float32)
            got = _samples(P, n, spec, out).astype(float)
            error = np.abs(got - exact).max(axis=1) / np.abs(P).sum(axis=1)
            assert np.all(error <= sample_rounding(n)), (n, error.max(), sample_rounding(n))
            worst = max(worst, float(error.max() / sample_rounding(n)))
    assert worst > 1e-4
    # a ceiling from rounded samples is raised by SPREAD x the rounding: SPREAD must cover
    # the Lebesgue constants max sum |l_i(u)| on |u| <= 1 of the parabola (nodes -1..1) and
    # the quartic (nodes -2..2), here from their Lagrange bases on a dense grid
    from hypoid_mbs.studies.hunting_maximum import SPREAD

    u = np.linspace(-1.0, 1.0, 20001)
    for nodes in (np.arange(-1, 2), np.arange(-2, 3)):
        basis = [np.prod([(u - m) / (k - m) for m in nodes if m != k], axis=0) for k in nodes]
        assert np.abs(basis).sum(axis=0).max() <= SPREAD
