"""The mesh of the Exudyn model as user functions of one ObjectGenericODE2 over the pinion and
gear nodes (12 coordinates): delta = h_local . q, the mesh phase phi = z_p (w . q), the force
-Fn h of :mod:`mesh_force` and its analytic Jacobian k h h^T, c h h^T.

They run at every residual evaluation, so they loop only over the non-zero entries (math on
scalars, not numpy), and the common linear case is unrolled (:func:`_fast_linear_mesh`).

Each returned force function carries ``retune(re, im, k_bar, c)`` (None where the law cannot
be retuned): a load-following mesh (:mod:`load_following_mesh`) calls it once per step, before
the step, to set the LTE harmonics, k_bar and c interpolated at the mesh load; it rebinds the
closure's cells, so the per-call code of a fixed mesh is unchanged. Likewise
``retarget(h_local, hc_local, q)`` sets new mesh vectors (the mesh point and line of action
of LTCA tables at the mesh load) at the state q between two steps: force and Jacobian then use
them, the Jacobian's k h h^T with the current h. The deflection stays continuous there: it is
the integral of the contact's relative normal velocity, delta' = h(t) . q', so a new h adds
the offset (h_old - h_new) . q of that instant (delta = h . q + delta_0). Without it, a lever
arm changed by d lambda would jump delta by d lambda times the spin angle (tens of radians into
a run). ``retarget`` returns the offsets (delta_0, delta_c,0) now in effect.
"""


from __future__ import annotations

import math

import numpy as np

from hypoid_mbs.solvers.multibody.mesh_force import MeshForceLaw


def _offset(old: np.ndarray, new: np.ndarray, q) -> float:
    """(h_old - h_new) . q: what keeps h . q + delta_0 continuous when h changes."""
    return float(sum((o - n) * x for o, n, x in zip(old, new, q, strict=True) if o != n))


def mesh_user_functions(law: MeshForceLaw, h_local: np.ndarray, phase_weights: np.ndarray,
                         z_p: int, hc_local: np.ndarray | None = None):
    """Force and Jacobian user functions of the mesh GenericODE2. q, q_t are the displacement
    coordinates of its nodes (6 per node, in order); delta = h_local . q and the mesh phase
    phi = z_p (phase_weights . q). Only the non-zero entries are looped over (math on
    scalars, not numpy). A law with a coast flank (``scalar_coast_force()`` not None) also
    gets delta_c = hc_local . q and acts along its own vector: f = -F_d h - F_c h_c."""
    coast_of = getattr(law, "scalar_coast_force", lambda: None)()
    if coast_of is not None:
        return _two_flank_mesh(law.scalar_force(), coast_of, h_local, hc_local, phase_weights,
                               z_p)
    fast = _fast_linear_mesh(law, h_local, phase_weights, z_p)
    if fast is not None:
        return fast
    force_of = law.scalar_force()
    n = len(h_local)
    h_terms = [(i, float(h_local[i])) for i in range(n) if h_local[i] != 0.0]
    p_terms = [(i, z_p * float(phase_weights[i])) for i in range(n) if phase_weights[i] != 0.0]
    hh = np.outer(h_local, h_local)
    zero = [0.0] * n

    h_now, d0 = np.array(h_local, dtype=float), 0.0

    def retarget(h_new: np.ndarray, hc_new, q) -> tuple[float, float]:
        nonlocal h_terms, hh, h_now, d0
        d0 += _offset(h_now, h_new, q)
        h_now = np.array(h_new, dtype=float)
        h_terms = [(i, float(h_new[i])) for i in range(n) if h_new[i] != 0.0]
        hh = np.outer(h_new, h_new)
        return d0, 0.0

    def state(q, q_t):
        delta_t = phi = phi_t = 0.0
        delta = d0
        for i, hi in h_terms:
            delta += hi * q[i]
            delta_t += hi * q_t[i]
        for i, wi in p_terms:
            phi += wi * q[i]
            phi_t += wi * q_t[i]
        return force_of(delta, delta_t, phi, phi_t)

    def force(mbs, t, item, q, q_t):
        fn = state(q, q_t)[0]
        if fn == 0.0:
            return zero
        f = [0.0] * n
        for i, hi in h_terms:
            f[i] = -fn * hi
        return f

    def jacobian(mbs, t, item, q, q_t, f_ode2, f_ode2_t):
        # LHS = -f_user = Fn h: d/dq = k h h^T, d/dq_t = c h h^T (the phase dependence of e,
        # k z_p de/dphi ~ 1e-3 k lambda_p, is left to the Newton iteration).
        _, k, c = state(q, q_t)
        return (f_ode2 * k + f_ode2_t * c) * hh

    force.retune = getattr(force_of, "retune", None)
    force.retarget = retarget
    return force, jacobian


def _two_flank_mesh(drive_of, coast_of, h_local: np.ndarray, hc_local: np.ndarray,
                    phase_weights: np.ndarray, z_p: int):
    """The mesh user functions with both flanks (backlash): each flank's force acts along its
    own mesh vector, f = -F_d h - F_c h_c; Jacobian k_d h h^T + k_c h_c h_c^T (and c)."""
    n = len(h_local)
    p_terms = [(i, z_p * float(phase_weights[i])) for i in range(n) if phase_weights[i] != 0.0]

    def vectors(h_new: np.ndarray, hc_new: np.ndarray) -> None:
        nonlocal h_terms, hh, hc, h_now, hc_now
        h_now, hc_now = np.array(h_new, dtype=float), np.array(hc_new, dtype=float)
        h_terms = [(i, float(h_new[i]), float(hc_new[i])) for i in range(n)
                   if h_new[i] != 0.0 or hc_new[i] != 0.0]
        hh = np.outer(h_new, h_new)
        hc = np.outer(hc_new, hc_new)
    h_terms, hh, hc, h_now, hc_now, d0, dc0 = [], None, None, None, None, 0.0, 0.0
    vectors(h_local, hc_local)

    def retarget(h_new: np.ndarray, hc_new: np.ndarray, q) -> tuple[float, float]:
        nonlocal d0, dc0
        d0 += _offset(h_now, h_new, q)
        dc0 += _offset(hc_now, hc_new, q)
        vectors(h_new, hc_new)
        return d0, dc0

    def state(q, q_t):
        d_t = dc_t = phi = phi_t = 0.0
        d, dc = d0, dc0
        for i, hi, ci in h_terms:
            d += hi * q[i]
            d_t += hi * q_t[i]
            dc += ci * q[i]
            dc_t += ci * q_t[i]
        for i, wi in p_terms:
            phi += wi * q[i]
            phi_t += wi * q_t[i]
        return drive_of(d, d_t, phi, phi_t), coast_of(dc, dc_t, phi, phi_t)

    def force(mbs, t, item, q, q_t):
        (fd, _, _), (fc, _, _) = state(q, q_t)
        f = [0.0] * n
        for i, hi, ci in h_terms:
            f[i] = -fd * hi - fc * ci
        return f

    def jacobian(mbs, t, item, q, q_t, f_ode2, f_ode2_t):
        (_, kd, cd), (_, kc, cc) = state(q, q_t)
        return (f_ode2 * kd + f_ode2_t * cd) * hh + (f_ode2 * kc + f_ode2_t * cc) * hc

    def retune(re_new, im_new, k_new: float, c_new: float) -> None:
        drive_of.retune(re_new, im_new, k_new, c_new)
        coast_of.retune(re_new, im_new, k_new, c_new)
    force.retune = (retune if getattr(drive_of, "retune", None)
                    and getattr(coast_of, "retune", None) else None)
    force.retarget = retarget
    return force, jacobian


def _fast_linear_mesh(law: MeshForceLaw, h_local: np.ndarray, phase_weights: np.ndarray,
                      z_p: int):
    """The force and Jacobian user functions of :func:`mesh_user_functions` for its common
    case, unrolled: the linear law (Fourier LTE, constant k_bar, no separation) on the 12
    pinion and gear coordinates with the pinion's mesh phase (phi = z_p psi_x of the pinion,
    coordinate 3). The same Fn = k_bar (delta - e) + c (delta' - e' phi') as
    :func:`~hypoid_mbs.solvers.multibody.mesh_force.scalar_force`, in fewer Python operations
    (this function runs at every residual evaluation and was half the run time): delta as one
    expression over the 8 non-zero entries of h, cos/sin of n phi by the angle-addition
    recurrence from one cos/sin pair (orders 1-3 written out, the usual LTE). None for any
    other case (the generic path)."""
    n = len(h_local)
    nonzero = {i for i in range(n) if h_local[i] != 0.0}
    phase = [i for i in range(n) if phase_weights[i] != 0.0]
    if not (type(law) is MeshForceLaw and law.constant_stiffness and not law.separates
            and n == 12 and nonzero <= {0, 1, 2, 3, 6, 7, 8, 11} and phase == [3]):
        return None
    ex = law.excitation
    orders = [int(k) for k in ex.harmonics]
    if not orders or min(orders) < 1:
        return None
    top = max(orders)
    a = [0.0] * (top + 1)  # LTE = sum a_n cos(n phi) - b_n sin(n phi)
    b = [0.0] * (top + 1)
    for order, coef in zip(orders, ex.coefficients, strict=True):
        a[order] += float(coef.real)
        b[order] += float(coef.imag)
    a += [0.0] * (4 - len(a))
    b += [0.0] * (4 - len(b))
    a1, a2, a3, b1, b2, b3 = a[1], a[2], a[3], b[1], b[2], b[3]
    higher = [(order, a[order], b[order]) for order in range(4, top + 1)]
    k, c = float(ex.mean_stiffness), float(law.damping)
    zp = z_p * float(phase_weights[3])
    h0, h1, h2, h3, h6, h7, h8, h11 = (float(h_local[i]) for i in (0, 1, 2, 3, 6, 7, 8, 11))
    cos, sin = math.cos, math.sin
    hh = np.outer(h_local, h_local)

    def force(mbs, t, item, q, q_t):
        phi = zp * q[3]
        c1, s1 = cos(phi), sin(phi)
        c2, s2 = c1 * c1 - s1 * s1, 2.0 * s1 * c1  # cos, sin of 2 phi and 3 phi
        c3, s3 = c2 * c1 - s2 * s1, s2 * c1 + c2 * s1
        e = a1 * c1 - b1 * s1 + a2 * c2 - b2 * s2 + a3 * c3 - b3 * s3
        de = -(a1 * s1 + b1 * c1) - 2.0 * (a2 * s2 + b2 * c2) - 3.0 * (a3 * s3 + b3 * c3)
        if higher:
            cn, sn = c3, s3
            for order, an, bn in higher:
                cn, sn = cn * c1 - sn * s1, sn * c1 + cn * s1  # cos, sin of order * phi
                e += an * cn - bn * sn
                de -= order * (an * sn + bn * cn)
        delta = (d0 + h0 * q[0] + h1 * q[1] + h2 * q[2] + h3 * q[3] + h6 * q[6] + h7 * q[7]
                 + h8 * q[8] + h11 * q[11])
        delta_t = (h0 * q_t[0] + h1 * q_t[1] + h2 * q_t[2] + h3 * q_t[3] + h6 * q_t[6]
                   + h7 * q_t[7] + h8 * q_t[8] + h11 * q_t[11])
        fn = k * (delta - e) + c * (delta_t - de * zp * q_t[3])
        return [-fn * h0, -fn * h1, -fn * h2, -fn * h3, 0.0, 0.0,
                -fn * h6, -fn * h7, -fn * h8, 0.0, 0.0, -fn * h11]

    def jacobian(mbs, t, item, q, q_t, f_ode2, f_ode2_t):
        return (f_ode2 * k + f_ode2_t * c) * hh  # as in _mesh_user_functions

    contiguous = orders == list(range(1, top + 1))

    def retune(re_new, im_new, k_new: float, c_new: float) -> None:
        """New c_h (the same orders, as floats), k_bar and c between steps (a load-following mesh):
        the cells ``force`` and ``jacobian`` read are rebound, so the per-call code (and its
        cost) is that of the fixed mesh."""
        nonlocal a1, a2, a3, b1, b2, b3, higher, k, c
        if contiguous:  # orders 1..H, the excitation's: c_n at index n - 1
            a_new, b_new = [0.0, *re_new, 0.0, 0.0], [0.0, *im_new, 0.0, 0.0]
        else:
            a_new, b_new = [0.0] * len(a), [0.0] * len(b)
            for order, x, y in zip(orders, re_new, im_new, strict=True):
                a_new[order] += x
                b_new[order] += y
        a1, a2, a3, b1, b2, b3 = a_new[1], a_new[2], a_new[3], b_new[1], b_new[2], b_new[3]
        if higher:
            higher = [(order, a_new[order], b_new[order]) for order in range(4, top + 1)]
        k, c = k_new, c_new

    d0 = 0.0  # delta_0 (module docstring); 0.0 + x is x: the fixed mesh's floats

    def retarget(h_new: np.ndarray, hc_new, q) -> tuple[float, float]:
        """A new mesh vector (the same non-zero pattern: n on the translations, the lever
        arms on the spins) between steps; ``force`` and ``jacobian`` read the rebound cells."""
        nonlocal h0, h1, h2, h3, h6, h7, h8, h11, hh, d0
        d0 += _offset(current_h(), h_new, q)
        h0, h1, h2, h3, h6, h7, h8, h11 = (float(h_new[i]) for i in (0, 1, 2, 3, 6, 7, 8, 11))
        hh = np.outer(h_new, h_new)
        return d0, 0.0

    def current_h() -> list[float]:  # the current h over the 12 coordinates
        h = [0.0] * 12
        for i, v in zip((0, 1, 2, 3, 6, 7, 8, 11), (h0, h1, h2, h3, h6, h7, h8, h11),
                        strict=True):
            h[i] = v
        return h
    force.retune = retune
    force.retarget = retarget
    return force, jacobian
