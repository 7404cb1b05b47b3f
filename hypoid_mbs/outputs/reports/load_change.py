"""Text report of an Exudyn run under a changing load torque."""

from __future__ import annotations

import numpy as np

from hypoid_mbs.results.multibody import COAST_FLANK, DRIVE_FLANK, MultibodyLoadChange

FLANKS = {DRIVE_FLANK: "drive flank", COAST_FLANK: "coast flank"}


def load_change_lines(run: MultibodyLoadChange) -> list[str]:
    """The torque profile, Kv per mesh cycle (range), the time on each flank, every
    separation and the impact that ends it."""
    t, state = np.asarray(run.t), np.asarray(run.contact_state)
    dt = np.diff(t, append=t[-1])
    points = ", ".join(f"{a:g} s: {q:g} N m" for a, q in zip(run.torque_profile_times,
                                                                  run.torque_profile_torques,
                                                                  strict=True))
    lines = [f"load torque profile at {run.speed:g} rpm: {points}; run to {t[-1]:.3f} s"
             + ("" if run.complete else f" (stopped early: {run.message})")]
    if run.mesh_mean_stiffness is not None:
        k, q = np.asarray(run.mesh_mean_stiffness), np.asarray(run.mesh_table_torque_nm)
        lines.append(f"mesh followed the {run.mesh_source} at its cycle-mean torque "
                     f"({np.min(q):.4g} to {np.max(q):.4g} N m): k_bar {np.min(k):.4g} to "
                     f"{np.max(k):.4g} N/m")
    if np.size(run.kv):
        lines.append(f"Kv per mesh cycle (vs the carrying flank's |T_L| / |lambda_g|): "
                     f"{np.min(run.kv):.4f} to {np.max(run.kv):.4f} over "
                     f"{np.size(run.kv)} cycles")
    on = {name: float(np.sum(dt[state == code])) for code, name in FLANKS.items()}
    lines.append("time in contact: " + ", ".join(f"{k} {v:.4f} s" for k, v in on.items())
                 + f", separated {run.separation_time_s:.4f} s")
    for (a, b), impact in zip(run.separations, [*run.impacts, None], strict=False):
        line = f"separation {a:.4f}-{b:.4f} s ({1e3 * (b - a):.2f} ms)"
        if impact is not None:
            ti, f, flank = impact
            line += (f"; impact on the {FLANKS.get(flank, 'flank')} at {ti:.4f} s, peak "
                     f"{f / 1e3:.2f} kN within {1e3 * run.impact_window_s:g} ms")
        lines.append(line)
    return lines
