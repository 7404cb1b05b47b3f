"""Operating-point maps: the analytic solution over pinion speed x load torque.

At each torque T the mesh is taken at that load (:mod:`hypoid_mbs.mesh.load_dependence`:
the tooth pairs re-shared under F_n_bar(T), LTCA tables interpolated, or the scenario's own
torque-independent LTE) and the linear model is rebuilt with its k_bar; Kv (resonance peaks
refined as in :func:`~hypoid_mbs.solvers.analytic.kv_curve.dynamic_load_factor`), the DTE
per mesh order and the bearing factors follow on the common speed grid. The map at the
scenario's own torque is therefore the ``kv`` curve of the same mesh at that torque.
A negative torque is the coast flank: the mesh at that torque says so (its ``flank``), and the
model is built on the coast flank's line of action (``linear_model(..., flank="coast")``).
"""

from __future__ import annotations

import numpy as np

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.load_dependence import TorqueTables, check_torques, mesh_at_torque
from hypoid_mbs.mesh.tooth_pairs import ToothPairMesh
from hypoid_mbs.model.mesh_dynamics import MeshDynamics, mesh_dynamics
from hypoid_mbs.model.modal import modal_analysis
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.analytic import MEMBERS
from hypoid_mbs.results.operating_map import OperatingMap
from hypoid_mbs.solvers.analytic.kv_curve import check_speeds, dynamic_load_factor, speed_range
from hypoid_mbs.solvers.analytic.transmission_error import transmission_error

REPORTED_ORDERS = 3  # whole mesh orders whose DTE the map keeps
LTE_SAMPLES = 720  # per mesh cycle for the peak-to-peak LTE of a Fourier mesh


def _order_columns(harmonics: np.ndarray, orders: np.ndarray) -> np.ndarray:
    """Index of each whole mesh order among the excitation's harmonics (-1: not excited)."""
    out = np.full(orders.size, -1)
    for i, h in enumerate(orders):
        hit = np.flatnonzero(np.isclose(harmonics, h, rtol=0.0, atol=1e-9))
        if hit.size:
            out[i] = int(hit[0])
    return out


def _mesh_state(mesh, md: MeshDynamics) -> tuple[float, float]:
    """(mean loaded pairs, peak-to-peak LTE in m) of the mesh at its load; the loaded pairs
    are nan for a mesh that is not made of tooth pairs."""
    if isinstance(mesh, ToothPairMesh):
        return (float(np.mean(mesh.load_sharing(mesh.phase).loaded_pairs)),
                float(np.ptp(mesh.deflection)))
    phi = np.linspace(0.0, 2.0 * np.pi, LTE_SAMPLES, endpoint=False)
    lte = np.real(np.exp(1j * np.outer(phi, md.harmonics)) @ md.coefficients)
    return float("nan"), float(np.ptp(lte))


def operating_map(scenario: Scenario, torques_nm, speeds_rpm=None, *,
                  mesh: str = "tooth_pairs", tables: TorqueTables | None = None,
                  orders: int = REPORTED_ORDERS) -> OperatingMap:
    """Kv, DTE of mesh orders 1..``orders`` and bearing factors over ``speeds_rpm`` (default
    the Kv curve's range) x ``torques_nm`` (N m on the output; < 0: coast flank), the mesh taken
    at each load from ``mesh`` ("tooth_pairs", "scenario" or "tables" with ``tables``)."""
    t = check_torques(torques_nm)
    n = speed_range() if speeds_rpm is None else check_speeds(speeds_rpm)
    if isinstance(orders, bool) or not isinstance(orders, int) or not 1 <= orders <= 24:
        raise HypoidInputError("orders", orders, "a whole number of mesh orders from 1 to 24")
    h = np.arange(1, orders + 1, dtype=float)
    kv, fn_min = np.empty((t.size, n.size)), np.empty((t.size, n.size))
    dte = np.zeros((t.size, n.size, h.size))
    bearing = {m: np.empty((t.size, n.size)) for m in MEMBERS}
    f_bar, k_bar, pairs, ptp, peak, at_peak, freqs = ([] for _ in range(7))
    for i, torque in enumerate(t):
        s, exc = mesh_at_torque(scenario, torque, mesh, tables)
        md = mesh_dynamics(s, exc)  # the model at this load (its k_bar), built once
        # the map keeps the bearing factors and the DTE on its own grid: their resonance
        # speeds are not computed (Kv's are: max_kv)
        curve = dynamic_load_factor(s, n, dynamics=md, resolve_bearings=False)
        spectrum = transmission_error(s, n, dynamics=md, resolve=False)
        kv[i], fn_min[i] = curve.kv, curve.fn_min
        for m in MEMBERS:
            bearing[m][i] = curve.bearing_kv[m]
        cols = _order_columns(spectrum.harmonics, h)
        dte[i][:, cols >= 0] = np.abs(spectrum.phasors[:, cols[cols >= 0]])
        freqs.append(modal_analysis(md.model).frequencies_hz[1:])
        f_bar.append(curve.static_mesh_force)
        k_bar.append(md.model.mesh_stiffness)
        p, r = _mesh_state(exc, md)
        pairs.append(p)
        ptp.append(r)
        peak.append(curve.max_kv)
        at_peak.append(curve.speed_of_max_kv)
    return OperatingMap(
        mesh_source=mesh, torques_nm=t, speeds_rpm=n, kv=kv, fn_min=fn_min,
        static_mesh_force=np.array(f_bar), mean_mesh_stiffness=np.array(k_bar),
        loaded_pairs=np.array(pairs), lte_peak_to_peak=np.array(ptp), orders=h,
        dte_amplitudes=dte, bearing_kv=bearing, natural_frequencies_hz=np.array(freqs),
        max_kv=np.array(peak), speed_of_max_kv=np.array(at_peak))
