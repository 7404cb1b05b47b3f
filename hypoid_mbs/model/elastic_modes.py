"""The elastic modes of the drive on the complement of its known rigid-body mode, checked.

K phi = omega^2 M phi has exactly one zero eigenvalue: the free-floating chain turning rigidly,
theta_m = theta_p, theta_g = theta_L = theta_p lambda_p/lambda_g. It is known from the
kinematics, so it is not found by thresholding eigenvalues against the largest one (which
failed for a gear inertia of 1e-300 kg m^2: 'found 9 rigid-body modes'); the eigenproblem is
solved on its M-orthogonal complement, which has exactly n - 1 elastic modes.

Where the numerics end, inputs are bounded by a physical ratio: the elastic frequencies may
span at most MAX_FREQUENCY_SPAN, else the input error names the keys that set the two extreme
modes: for each, the stiffness key storing most of its strain energy (phi^T K_key phi, the
springs of that key) and the mass key carrying most of its kinetic energy (phi^T M_key phi).
A diagonal ratio K_ii/M_ii does not: a pinion support of 6e-5 N/m on one axis left that DOF's
K_ii dominated by the mesh and named the output shaft.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping

import numpy as np
from numpy.linalg import LinAlgError

from hypoid_mbs.errors import HypoidInputError

# Widest ratio f_max/f_min of the elastic frequencies accepted. The eigen-solver's absolute
# error on omega^2 is ~ eps omega_max^2, so the slowest mode's relative error grows as
# eps (f_max/f_min)^2: 1e-4 at 1e6. No real drive spans six decades (the seed: 242-3003 Hz;
# rigid supports with nearly free shafts, 1 N m/rad, span 5e5); a wider span means a mass,
# inertia or stiffness off by orders of magnitude.
MAX_FREQUENCY_SPAN = 1e6
_PINION = ("mass.pinion_mass_kg", "stiffness.support_stiffness_pinion_n_per_m")
_GEAR = ("mass.gear_mass_kg", "stiffness.support_stiffness_gear_n_per_m")
# The scenario keys behind each DOF (its mass or inertia, the springs on it), in the DOF order
# of the state X (linear_model.DOF_NAMES): theta_m, theta_p, x_p, y_p, z_p, theta_g, x_g, y_g,
# z_g, theta_L.
DOF_KEYS = (
    ("mass.input_inertia_kg_m2", "stiffness.input_shaft_stiffness_nm_per_rad"),
    ("mass.pinion_inertia_kg_m2", "stiffness.mean_mesh_stiffness_n_per_m"),
    _PINION, _PINION, _PINION,
    ("mass.gear_inertia_kg_m2", "stiffness.mean_mesh_stiffness_n_per_m"),
    _GEAR, _GEAR, _GEAR,
    ("mass.output_inertia_kg_m2", "stiffness.output_shaft_stiffness_nm_per_rad"),
)


def elastic_subspace(M: np.ndarray, K: np.ndarray, phi0: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """omega^2 (m,) ascending and mass-normalized shapes (n, m) of the elastic modes: the
    eigenproblem of (K, M) restricted to the M-orthogonal complement of the known rigid-body
    mode phi0 (m = n - 1). With M = L L^T, y0 = L^T phi0 and Y an orthonormal basis of
    y0's complement, B = L^-T Y is M-orthonormal and B^T K B is the reduced stiffness.

    Stacks too: M, K (..., n, n) and phi0 (..., n) give (..., m) and (..., n, m), so the
    single model and the studies' stacked solver find their elastic modes by the same
    kinematic construction (numpy's stacked LAPACK calls)."""
    L = np.linalg.cholesky(M)
    y0 = np.einsum("...ji,...j->...i", L, phi0)  # L^T phi0
    y0 = y0 / np.linalg.norm(y0, axis=-1, keepdims=True)
    q, _ = np.linalg.qr(y0[..., :, None], mode="complete")
    B = np.linalg.solve(np.swapaxes(L, -1, -2), q[..., :, 1:])
    w2, v = np.linalg.eigh(np.swapaxes(B, -1, -2) @ K @ B)
    return w2, B @ v


def resolvable_span(w2: np.ndarray) -> np.ndarray:
    """Per model of a stack (last axis: ascending omega^2): omega^2 > 0 and a frequency span
    of at most MAX_FREQUENCY_SPAN (the bound :func:`checked_elastic_modes` enforces)."""
    return (w2[..., 0] > 0) & (w2[..., -1] <= MAX_FREQUENCY_SPAN**2 * w2[..., 0])


def _value_of(scenario, dotted: str) -> float:
    section, name = dotted.split(".")
    obj = getattr(scenario, section)
    for f in dataclasses.fields(obj):
        if f.metadata.get("key") is not None and f.metadata["key"].name == name:
            return getattr(obj, f.name)
    raise KeyError(dotted)


def _fmt(v) -> str:
    return "[" + ", ".join(f"{x:g}" for x in v) + "]" if isinstance(v, tuple) else f"{v:g}"


def _stiffest_and_softest_dof(M: np.ndarray, K: np.ndarray) -> tuple[int, int]:
    """The DOFs of largest and smallest K_ii/M_ii: the only attribution left when there is
    no eigen-solution to weigh."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        local = np.diag(K) / np.diag(M)
    return int(np.nanargmax(local)), int(np.nanargmin(local))


def energy_shares(M: np.ndarray, stiffness_parts: Mapping[str, np.ndarray], phi: np.ndarray
                  ) -> tuple[dict[str, float], dict[str, float]]:
    """Strain energy per stiffness key and kinetic energy per mass key of the shape phi, as
    fractions of their totals. stiffness_parts: key -> the part of K its springs make
    (summing to K); M is diagonal, its entries keyed by :data:`DOF_KEYS`."""
    strain = {k: float(phi @ part @ phi) for k, part in stiffness_parts.items()}
    kinetic: dict[str, float] = {}
    for i, (mass_key, _) in enumerate(DOF_KEYS):
        kinetic[mass_key] = kinetic.get(mass_key, 0.0) + float(M[i, i] * phi[i] ** 2)

    def fractions(e: dict[str, float]) -> dict[str, float]:
        total = sum(e.values())
        return {k: (v / total if total > 0 else 0.0) for k, v in e.items()}
    return fractions(strain), fractions(kinetic)


def _mode_keys(scenario, M, parts, w2: float, phi: np.ndarray, which: str
               ) -> tuple[tuple[str, str], str]:
    """The stiffness and the mass key that set one extreme mode (by its modal energy), the
    one holding the larger share of its energy first, and a sentence saying so."""
    strain, kinetic = energy_shares(M, parts, phi)
    k_key, m_key = max(strain, key=strain.get), max(kinetic, key=kinetic.get)
    f = math.sqrt(max(w2, 0.0)) / (2 * math.pi)
    text = (f"the {which} mode ({f:.3g} Hz) is set by {k_key} = "
            f"{_fmt(_value_of(scenario, k_key))} ({strain[k_key]:.0%} of its strain energy) "
            f"and {m_key} = {_fmt(_value_of(scenario, m_key))} ({kinetic[m_key]:.0%} of its "
            "kinetic energy)")
    return ((k_key, m_key) if strain[k_key] >= kinetic[m_key] else (m_key, k_key)), text


def span_error(scenario, M: np.ndarray, K: np.ndarray, dof_names, why: str,
               modes: tuple[np.ndarray, np.ndarray] | None = None,
               stiffness_parts: Mapping[str, np.ndarray] | None = None) -> HypoidInputError:
    """The input error for a model whose elastic frequencies cannot be resolved. With the
    eigen-solution (``modes``: omega^2 ascending, shapes) and the stiffness parts per key it
    names the keys that set the softest and the stiffest mode by their modal energy, the mode
    farther from the median frequency first (the likely mistyped value); without them, the
    keys of the stiffest and the softest DOF (K_ii/M_ii)."""
    head = (f"masses, inertias and stiffnesses whose elastic frequencies span at most "
            f"f_max/f_min = {MAX_FREQUENCY_SPAN:g} ({why}")
    tail = "; beyond that span the eigen-solution loses its accuracy)"
    if modes is not None and stiffness_parts is not None and len(modes[0]) >= 2:
        w2, phi = modes
        with np.errstate(all="ignore"):  # extreme inputs: an energy may overflow, not warn
            soft = _mode_keys(scenario, M, stiffness_parts, w2[0], phi[:, 0], "softest")
            stiff = _mode_keys(scenario, M, stiffness_parts, w2[-1], phi[:, -1], "stiffest")
        # The extreme mode farther (in log frequency) from the median mode comes first: a
        # mistyped value moves its modes away from the drive's others (all three pinion
        # supports at 6e-5 N/m: three soft modes, so not the gap to the neighbour).
        median = float(np.median(w2))
        soft_first = w2[0] <= 0 or median / w2[0] >= w2[-1] / median
        first, second = (soft, stiff) if soft_first else (stiff, soft)
        keys = first[0]
        detail = f": {first[1]}; {second[1]}"
    else:
        hi, lo = _stiffest_and_softest_dof(M, K)
        (mass_hi, stiff_hi), (mass_lo, stiff_lo) = DOF_KEYS[hi], DOF_KEYS[lo]
        keys = (mass_hi, mass_lo)
        detail = (f"; the stiffest DOF is {dof_names[hi]} ({mass_hi}, {stiff_hi} = "
                  f"{_fmt(_value_of(scenario, stiff_hi))}), the softest {dof_names[lo]} "
                  f"({mass_lo}, {stiff_lo} = {_fmt(_value_of(scenario, stiff_lo))})")
    return HypoidInputError(
        f"{keys[0]} / {keys[1]}",
        f"{_fmt(_value_of(scenario, keys[0]))} / {_fmt(_value_of(scenario, keys[1]))}",
        head + detail + tail, scenario.source)


def checked_elastic_modes(scenario, M: np.ndarray, K: np.ndarray, phi0: np.ndarray,
                          dof_names, stiffness_parts: Mapping[str, np.ndarray] | None = None
                          ) -> tuple[np.ndarray, np.ndarray]:
    """:func:`elastic_subspace`, checked: finite, omega^2 > 0 and a frequency span of at
    most MAX_FREQUENCY_SPAN, else an input error naming the keys involved (by modal energy
    when ``stiffness_parts``, key -> its springs' part of K, is given)."""
    def error(why: str, modes=None) -> HypoidInputError:
        return span_error(scenario, M, K, dof_names, why, modes, stiffness_parts)

    try:
        with np.errstate(all="ignore"):
            w2, phi = elastic_subspace(M, K, phi0)
    except (LinAlgError, ValueError):
        raise error("the eigen-solver failed") from None
    if not (np.all(np.isfinite(w2)) and np.all(np.isfinite(phi))):
        raise error("the eigen-solution overflowed")
    if not resolvable_span(w2):
        span = math.sqrt(w2[-1] / w2[0]) if w2[0] > 0 else math.inf
        raise error(f"here {span:.3g}" if math.isfinite(span) else "here a second zero "
                    "frequency", (w2, phi))
    return w2, phi
