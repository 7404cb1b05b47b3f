"""Text report of an operating-point map: one row per load torque."""

from __future__ import annotations

import numpy as np

from hypoid_mbs.results.operating_map import OperatingMap

MESH_NAMES = {"tooth_pairs": "tooth-pair mesh, load re-shared at each torque",
              "scenario": "the scenario's LTE (the same at every torque)",
              "tables": "LTCA tables, interpolated in torque"}


def operating_map_lines(m: OperatingMap) -> list[str]:
    """Per torque: F_n_bar, k_bar, loaded pairs, LTE p-p, max Kv and its speed, the largest
    DTE of each reported order and each member's largest bearing factor."""
    dte_heads = "".join(f"  DTE{int(h)} max" for h in m.orders)
    members = list(m.bearing_kv)
    lines = [f"Operating map: {m.torques_nm.size} torques x {m.speeds_rpm.size} speeds "
             f"{m.speeds_rpm[0]:g}-{m.speeds_rpm[-1]:g} rpm; mesh: {MESH_NAMES[m.mesh_source]}",
             "  T_L N m  flank  Fn_bar kN  k_bar N/m  pairs  LTE pp um   max Kv   at rpm"
             + dte_heads + "".join(f"  {b[:6]:>6} Kb" for b in members)]
    for i, t in enumerate(m.torques_nm):
        pairs = "    -" if np.isnan(m.loaded_pairs[i]) else f"{m.loaded_pairs[i]:5.2f}"
        dte = "".join(f"  {1e6 * np.max(m.dte_amplitudes[i, :, j]):6.3f}um"
                      for j in range(m.orders.size))
        bear = "".join(f"  {np.max(m.bearing_kv[b][i]):9.4f}" for b in members)
        lines.append(f"  {t:7.1f}  {m.flanks[i]:>5}  {1e-3 * m.static_mesh_force[i]:9.3f}  "
                     f"{m.mean_mesh_stiffness[i]:9.3e}  {pairs}  "
                     f"{1e6 * m.lte_peak_to_peak[i]:9.3f}  {m.max_kv[i]:7.4f}  "
                     f"{m.speed_of_max_kv[i]:7.0f}{dte}{bear}")
    lost = m.contact_loss
    if lost.any():
        lines.append(f"  contact loss (min Fn < 0, linear result invalid) at "
                     f"{int(lost.sum())} of {lost.size} points: torques "
                     f"{m.torques_nm[lost.any(axis=1)].min():g}"
                     f"-{m.torques_nm[lost.any(axis=1)].max():g} N m")
    lines.append("  DTE and bearing factors are maxima over the speed grid; max Kv is "
                 "refined around each predicted resonance.")
    if "coast" in m.flanks:
        lines.append("  T_L < 0: the coast flank carries the load (its own line of action and "
                     "pressure angle; Fn_bar = |T_L| / |lambda_g| of the coast flank).")
    return lines


def map_mode_lines(m: OperatingMap) -> list[str]:
    """The elastic modes at each torque (Hz; a column per torque) and each mode's largest
    shift over the torques against the last one (%): where the modes move with the load."""
    f = m.natural_frequencies_hz
    lines = ["Elastic modes per load torque (Hz; the Campbell diagram per torque):",
             "  mode" + "".join(f"  {t:>9.0f}" for t in m.torques_nm) + "   shift %"]
    for j in range(f.shape[1]):
        shift = 100.0 * (f[:, j] / f[-1, j] - 1.0)
        worst = int(np.argmax(np.abs(shift)))
        lines.append(f"  {j + 1:4d}" + "".join(f"  {x:9.1f}" for x in f[:, j])
                     + f"  {shift[worst]:+8.2f}")
    lines.append(f"  shift: the largest change against T_L = {m.torques_nm[-1]:g} N m over the "
                 "torques (k_bar at that load; on the coast flank its line of action).")
    return lines
