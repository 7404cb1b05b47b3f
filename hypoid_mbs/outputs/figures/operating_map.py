"""Operating-point map PNGs: one filled contour per quantity over pinion speed x load torque,
and the Campbell diagram per torque (the modes at each load against the mesh orders).

Drive (T_L > 0) and coast (T_L < 0) rows are contoured apart, on one colour scale: the two
flanks are different surfaces, and a contour drawn across the float band between them would
invent values there.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import BoundaryNorm  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from hypoid_mbs.outputs.figures.footnote import place_footnote  # noqa: E402
from hypoid_mbs.outputs.figures.kv_curve import save_figure  # noqa: E402
from hypoid_mbs.results.operating_map import OperatingMap  # noqa: E402

LEVELS = 21
CAMPBELL_ORDERS = 3  # mesh orders drawn on the Campbell diagram


def map_quantities(m: OperatingMap) -> list[tuple[str, np.ndarray]]:
    """(panel title, (T, S) values) of each quantity drawn: Kv, the DTE of each reported
    mesh order (um) and each member's bearing factor."""
    out = [("Kv = max Fn / F_n_bar", m.kv)]
    out += [(f"DTE, mesh order {int(h)} (µm)", 1e6 * m.dte_amplitudes[..., i])
            for i, h in enumerate(m.orders)]
    out += [(f"{member} bearing factor max|F_b| / |F_b_bar|", v)
            for member, v in m.bearing_kv.items()]
    return out


def flank_blocks(m: OperatingMap) -> list[np.ndarray]:
    """Row indices of each flank's torques (coast first, as the torques increase)."""
    coast = m.torques_nm < 0.0
    return [rows for rows in (np.flatnonzero(coast), np.flatnonzero(~coast)) if rows.size]


def _panel(ax, fig, m: OperatingMap, values: np.ndarray) -> None:
    """One quantity: a contour per flank (a line of points for a flank with one torque) on a
    shared scale, the contact-loss boundary in red."""
    levels = np.linspace(np.min(values), np.max(values), LEVELS)
    if levels[-1] <= levels[0]:
        levels = levels[0] + np.linspace(-0.5, 0.5, LEVELS) * max(abs(levels[0]), 1e-12)
    norm = BoundaryNorm(levels, plt.get_cmap("viridis").N)
    mappable = None
    for rows in flank_blocks(m):
        t = m.torques_nm[rows]
        if rows.size > 1:
            mappable = ax.contourf(m.speeds_rpm, t, values[rows], levels=levels,
                                   cmap="viridis", norm=norm)
            lost = m.contact_loss[rows]
            if lost.any() and not lost.all():
                ax.contour(m.speeds_rpm, t, lost.astype(float), levels=[0.5], colors="red",
                           linewidths=1.0)
        else:
            sc = ax.scatter(m.speeds_rpm, np.full(m.speeds_rpm.size, t[0]), c=values[rows[0]],
                            cmap="viridis", norm=norm, s=10, marker="s")
            mappable = mappable or sc
    if len(flank_blocks(m)) == 2:
        ax.axhspan(m.torques_nm[m.torques_nm < 0].max(), m.torques_nm[m.torques_nm > 0].min(),
                   color="0.92", zorder=0)
        ax.axhline(0.0, color="0.4", lw=0.8, ls=":")
        ax.text(m.speeds_rpm[0], 0.0, " float (T_L = 0): not computed; below: coast flank",
                fontsize=7, va="center", color="0.3")
    if mappable is not None:
        fig.colorbar(mappable, ax=ax, pad=0.01)


def operating_map_figure(m: OperatingMap, title: str = "", note: str = "") -> Figure:
    panels = map_quantities(m)
    cols = 3
    rows = -(-len(panels) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(15, 3.9 * rows + 0.6), dpi=100,
                             squeeze=False, sharex=True, sharey=True)
    for ax, (name, values) in zip(axes.flat, panels, strict=False):
        if m.torques_nm.size > 1:
            _panel(ax, fig, m, values)
        else:  # one torque: a line, a contour needs two
            ax.plot(m.speeds_rpm, values[0])
        ax.set_title(name, fontsize=9)
    if m.torques_nm.size > 1:
        axes.flat[0].plot(m.speed_of_max_kv, m.torques_nm, "w.", ms=5)
    for ax in axes.flat[len(panels):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("pinion speed (rpm)")
    for ax in axes[:, 0]:
        ax.set_ylabel("load torque T_L (N m; < 0 coast)" if m.torques_nm.size > 1
                      else "value")
    if title:
        fig.suptitle(title, fontsize=11)
    return place_footnote(fig, note, base=0.06)


def save_operating_map_plot(m: OperatingMap, path: str | Path, title: str = "",
                            note: str = "") -> Path:
    return save_figure(operating_map_figure(m, title, note), path)


def torque_colours(m: OperatingMap) -> list:
    """Per torque (RGBA, 0..1): blues for the coast flank, reds for the drive flank, darker
    with |T_L|, so flank and load read off the colour (figures and recordings alike)."""
    out = []
    for t, flank in zip(m.torques_nm, m.flanks, strict=True):
        same = np.abs(m.torques_nm[np.array(m.flanks) == flank])
        x = 0.35 + 0.6 * (abs(t) - same.min()) / max(same.max() - same.min(), 1e-300)
        out.append(plt.get_cmap("Blues" if flank == "coast" else "Reds")(x))
    return out


def map_campbell_figure(m: OperatingMap, teeth_pinion: int, title: str = "",
                        note: str = "") -> Figure:
    """Left: the Campbell diagram, each torque's natural frequencies (one colour per torque)
    against the mesh-order lines f = h z_p n / 60, the crossings marked; right: each natural
    frequency's change with the load torque, so the modes that move with load read off."""
    fig, (ax, side) = plt.subplots(1, 2, figsize=(15, 6.6), dpi=100,
                                   gridspec_kw={"width_ratios": [2.3, 1]})
    n_hi = float(m.speeds_rpm[-1])
    n = np.array([0.0, n_hi])
    f = m.natural_frequencies_hz
    f_top = 1.08 * min(float(np.max(f)), CAMPBELL_ORDERS * teeth_pinion * n_hi / 60.0)
    colours = torque_colours(m)
    for i, (t, c) in enumerate(zip(m.torques_nm, colours, strict=True)):
        for j, fj in enumerate(f[i]):
            ax.axhline(fj, color=c, lw=1.0, label=f"T_L = {t:g} N m ({m.flanks[i]})"
                       if j == 0 else None)
        for h in range(1, CAMPBELL_ORDERS + 1):
            cross = 60.0 * f[i] / (h * teeth_pinion)
            keep = (cross <= n_hi) & (f[i] <= f_top)
            ax.plot(cross[keep], f[i][keep], "o", ms=4, color=c, mec="k", mew=0.3)
    for h in range(1, CAMPBELL_ORDERS + 1):
        ax.plot(n, h * teeth_pinion * n / 60.0, color="0.2", ls="--", lw=1.1)
        n_end = min(n_hi, 60.0 * 0.97 * f_top / (h * teeth_pinion))
        ax.text(n_end, h * teeth_pinion * n_end / 60.0, f" mesh order {h}", fontsize=8,
                va="bottom", ha="right", color="0.2")
    ax.set_xlim(0.0, n_hi)
    ax.set_ylim(0.0, f_top)
    ax.set_xlabel("pinion speed (rpm)")
    ax.set_ylabel("frequency (Hz)")
    ax.set_title("Campbell diagram per load torque (dots: resonances h f_mesh = f_j)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", ncol=2, framealpha=0.85)
    # Right: each mode's shift against the last (largest) torque, in %: the modes that move
    # with the load (mesh stiffness, line of action) stand out from those that do not.
    blocks = flank_blocks(m)
    shift = 100.0 * (f / f[-1] - 1.0)
    for k, block in enumerate(blocks):
        for j in range(f.shape[1]):
            side.plot(m.torques_nm[block], shift[block, j], "-o", ms=3, color=f"C{j % 10}",
                      label=f"mode {j + 1}: {f[-1, j]:.0f} Hz" if k == 0 else None)
    if len(blocks) == 2:
        side.axvline(0.0, color="0.4", lw=0.8, ls=":")
        side.text(0.0, 0.02, "float ", transform=side.get_xaxis_transform(), ha="right",
                  fontsize=7, color="0.3")
    side.axhline(0.0, color="0.6", lw=0.6)
    side.set_xlabel("load torque T_L (N m; < 0 coast flank)")
    side.set_ylabel(f"natural frequency change against T_L = {m.torques_nm[-1]:g} N m (%)")
    side.set_title("where the modes move with the load", fontsize=9)
    side.legend(fontsize=7, loc="best", ncol=2, framealpha=0.85)
    if title:
        fig.suptitle(title, fontsize=11)
    return place_footnote(fig, note, base=0.1)


def save_map_campbell_plot(m: OperatingMap, teeth_pinion: int, path: str | Path,
                           title: str = "", note: str = "") -> Path:
    return save_figure(map_campbell_figure(m, teeth_pinion, title, note), path)
