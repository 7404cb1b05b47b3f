"""Plain-text report of the 14-DOF model and its analytic curve (no printing here: the CLI
prints)."""

from __future__ import annotations

import numpy as np

from hypoid_mbs.model.six_dof_model import SixDofModel
from hypoid_mbs.model.six_dof_modes import ModeEnergy
from hypoid_mbs.results.analytic import KvCurve
from hypoid_mbs.results.six_dof import BearingSensitivity, SixDofCurve

MISALIGNMENT_ROWS = (  # name, what it is, unit factor and unit
    ("delta E", "offset change (pinion from gear, along the common perpendicular)", 1e6, "um"),
    ("delta P", "pinion axial shift relative to the gear", 1e6, "um"),
    ("delta G", "gear axial shift relative to the pinion", 1e6, "um"),
    ("delta Sigma", "shaft angle change", 1e3, "mrad"),
)


def bearing_report(model: SixDofModel) -> str:
    """Each bearing: position and static load on the housing in its member's frame."""
    s = model.scenario
    lines = [f"Bearings: static load on the housing at T_L = {s.load.load_torque:.1f} N m "
             "(member frame t, r, a at the mean point; position along the member axis from "
             "its reference point O, the foot of the perpendicular from the mean point)",
             f"  {'bearing':<20}{'pos (mm)':>9}{'F_t (N)':>10}{'F_r (N)':>10}{'F_a (N)':>10}"
             f"{'|F_radial| (N)':>16}{'|M_tilt| (N m)':>16}"]
    loads = model.static_bearing_forces()
    for member in ("pinion", "gear"):
        for b in model.bearings[member]:
            f = loads[b.name]
            lines.append(f"  {b.name:<20}{1e3 * b.position:9.1f}{f[0]:10.1f}{f[1]:10.1f}"
                         f"{f[2]:10.1f}{np.hypot(f[0], f[1]):16.1f}"
                         f"{np.hypot(f[3], f[4]):16.2f}")
    return "\n".join(lines)


WHIRL_LABEL = 0.1  # |whirl score| above which a mode is called a forward or backward whirl


def whirl_report(f_rest: np.ndarray, f_top: np.ndarray, scores: np.ndarray, top_rpm: float,
                 f_ten: np.ndarray, energies: list[ModeEnergy] | None = None) -> str:
    """Natural frequencies at rest and at the top speed with the whirl score there
    (gyroscopic split), beside the 10-DOF model's of the same scenario."""
    lines = [f"Natural frequencies (Hz, undamped): 14-DOF at rest and at {top_rpm:.0f} rpm "
             "with the whirl there (score +1 circular forward, -1 circular backward, 0 planar; "
             "gyroscopic moments stiffen forward and soften backward whirl), and the 10-DOF "
             "model of the same file",
             f"  {'#':>3}{'14-DOF at rest':>16}{'at top speed':>14}{'change':>9}"
             f"{'whirl':>17}{'10-DOF':>10}   {'mesh':>5}  largest strain / kinetic energy"]
    for i, (a, b, w) in enumerate(zip(f_rest, f_top, scores, strict=True)):
        ten = f"{f_ten[i]:10.1f}" if i < f_ten.size else f"{'':10}"
        label = "forward" if w > WHIRL_LABEL else "backward" if w < -WHIRL_LABEL else ""
        mesh = max(0.0, 100 * energies[i].strain["mesh"]) if energies else 0.0  # no "-0"
        what = "" if energies is None else (f"   {mesh:4.0f}%  "
                                            f"{energies[i].label}")
        lines.append(f"  {i + 1:>3}{a:16.1f}{b:14.1f}{100 * (b / a - 1):+8.2f}%"
                     f"{w:+7.2f} {label:<9}{ten}{what}")
    return "\n".join(lines)


def ten_dof_kv(ten: KvCurve | np.ndarray, speeds: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(speeds, Kv) of the 10-DOF model shown beside a 14-DOF curve: a :class:`KvCurve`'s
    resolved curve (peaks resolved between the speeds), or a plain Kv array at ``speeds``."""
    if isinstance(ten, KvCurve):
        n, kv, _ = ten.resolved()
        return n, kv
    return np.asarray(speeds, float), np.asarray(ten, float)


def curve_report(curve: SixDofCurve, ten: KvCurve | np.ndarray | None = None) -> str:
    """Kv, each bearing's dynamic factor and the misalignment at the mesh over speed; the
    maxima resolved between the speeds (for ``ten``, the 10-DOF curve, likewise if it is a
    :class:`KvCurve`)."""
    n = curve.speeds_rpm
    gyro = "with" if curve.gyroscopic else "without"
    lines = [f"Kv (14-DOF, {gyro} gyroscopic moments; {n.size} speeds "
             f"{n[0]:.0f}-{n[-1]:.0f} rpm, peaks resolved between them): max "
             f"{curve.kv_max:.4f} at {curve.speed_at_kv_max:.0f} rpm"]
    if ten is not None:
        n10, kv10 = ten_dof_kv(ten, n)
        i = int(np.argmax(kv10))
        lines.append(f"  10-DOF model of the same file, same speeds: max {kv10[i]:.4f} at "
                     f"{n10[i]:.0f} rpm")
    fn_min = float(np.min(curve.resolved()[2]))
    lines.append(f"  min Fn = {fn_min / 1e3:.3f} kN: " + (
        "the mesh stays loaded" if fn_min > 0 else
        "the teeth separate there and the linear result is invalid"))
    lines.append("Bearing dynamic factors max_t |F(t)| / |F_bar| (force t, r, a):")
    for name in curve.bearing_kv:
        k, at = curve.bearing_peak(name)
        lines.append(f"  {name:<20}{k:8.4f} at {at:.0f} rpm")
    lines.append("Misalignment at the mesh (pinion relative to gear at the mean point, the "
                 "members' turning excluded): static at the load, dynamic amplitude")
    amp = curve.misalignment_amplitude
    for j, (name, what, scale, unit) in enumerate(MISALIGNMENT_ROWS):
        text = f"  {name:<12}{scale * curve.static_misalignment[j]:+10.3f} {unit:<5}"
        if amp.size:
            i = int(np.argmax(amp[:, j]))
            text += f" max +-{scale * amp[i, j]:.3f} {unit} at {n[i]:.0f} rpm"
        lines.append(f"{text}   {what}")
    return "\n".join(lines)


def sensitivity_report(rows: list[BearingSensitivity], frequencies: np.ndarray) -> str:
    """Per bearing and parameter: the Kv maximum's and the most sensitive frequency's
    derivative (position: per mm; stiffness: elasticity, % per %)."""
    lines = ["Bearing sensitivities (central differences): position per mm along the axis, "
             "stiffness (whole matrix) as elasticity",
             f"  {'bearing':<20}{'parameter':<11}{'Kv max':>11}   most sensitive mode"]
    for r in rows:
        j = int(np.argmax(np.abs(r.frequencies)))
        unit = "Hz/mm" if r.parameter == "position" else "(elasticity)"
        lines.append(f"  {r.bearing:<20}{r.parameter:<11}{r.kv_max:+11.5f}   #{j + 1} "
                     f"({frequencies[j]:.1f} Hz): {r.frequencies[j]:+.4g} {unit}")
    return "\n".join(lines)


def peaks_report(peaks) -> str:
    """The Kv peaks with the resonance (mode x mesh harmonic) nearest each."""
    lines = ["Kv peaks and the resonance nearest each (n = 60 f_j / (h z_p), f_j at that speed)",
             f"  {'speed (rpm)':>12}{'Kv':>8}   mode  h{'f_j (Hz)':>10}{'resonance (rpm)':>17}"
             "   what the mode is"]
    for p in peaks:
        lines.append(f"  {p.speed_rpm:12.0f}{p.kv:8.4f}   #{p.mode:<4}{p.harmonic:>2}"
                     f"{p.frequency_hz:10.1f}{p.resonance_rpm:17.0f}   {p.label}")
    return "\n".join(lines)
