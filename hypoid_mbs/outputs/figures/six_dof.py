"""The 14-DOF curve PNG: Kv beside the 10-DOF model's, each bearing's dynamic factor, and the
misalignment amplitudes at the mesh, against pinion speed."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from hypoid_mbs.outputs.figures.footnote import place_footnote  # noqa: E402
from hypoid_mbs.outputs.figures.kv_curve import save_figure  # noqa: E402
from hypoid_mbs.outputs.reports.six_dof import MISALIGNMENT_ROWS, ten_dof_kv  # noqa: E402
from hypoid_mbs.results.analytic import KvCurve  # noqa: E402
from hypoid_mbs.results.six_dof import SixDofCurve  # noqa: E402


def six_dof_figure(curve: SixDofCurve, ten: KvCurve | np.ndarray | None = None,
                   title: str = "",
                   note: str = "") -> Figure:
    """Kv (both models' peaks resolved between the speeds), the bearing factors (likewise)
    and the misalignment amplitudes (at the speeds given)."""
    n = curve.speeds_rpm
    fig, axes = plt.subplots(3, 1, figsize=(10, 9), dpi=110, sharex=True)
    ax = axes[0]
    ax.plot(*curve.resolved()[:2], lw=1.3, label="14-DOF (six-DOF members on their bearings)")
    if ten is not None:
        ax.plot(*ten_dof_kv(ten, n), lw=1.0, ls="--", label="10-DOF model of the same file")
    ax.set_ylabel("dynamic load factor Kv")
    ax.legend(fontsize=8)
    ax = axes[1]
    for name in curve.bearing_kv:
        ax.plot(*curve.bearing_resolved(name), lw=1.1, label=name)
    ax.set_ylabel("bearing dynamic factor\nmax |F(t)| / |F static|")
    ax.legend(fontsize=8)
    ax = axes[2]
    amp = curve.misalignment_amplitude
    for j, (name, _, scale, unit) in enumerate(MISALIGNMENT_ROWS):
        if unit == "um":
            ax.plot(n, scale * amp[:, j], lw=1.1, label=f"{name} ({unit})")
    twin = ax.twinx()
    name, _, scale, unit = MISALIGNMENT_ROWS[3]
    twin.plot(n, scale * amp[:, 3], lw=1.0, ls=":", color="k", label=f"{name} ({unit})")
    twin.set_ylabel(f"{name} amplitude ({unit})")
    ax.set_ylabel("misalignment amplitude at the\nmesh (um)")
    ax.set_xlabel("pinion speed n_p (rpm)")
    lines = ax.get_legend_handles_labels()
    more = twin.get_legend_handles_labels()
    ax.legend(lines[0] + more[0], lines[1] + more[1], fontsize=8)
    for a in axes:
        a.grid(True, alpha=0.3)
    axes[0].set_xlim(n[0], n[-1])
    if title:
        fig.suptitle(title, fontsize=10)
    return place_footnote(fig, note)


def save_six_dof_plot(curve: SixDofCurve, path: str | Path,
                      ten: KvCurve | np.ndarray | None = None,
                      title: str = "", note: str = "") -> Path:
    return save_figure(six_dof_figure(curve, ten, title, note), path)
