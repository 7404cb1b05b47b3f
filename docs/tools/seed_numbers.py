"""The seed scenario's headline numbers, computed from the code: one registry for the text.

The README marks each number it states about the seed with an HTML comment naming the
quantity, ``<!-- seed:max_kv -->1.0970``; the documentation pages take the same quantities as
MyST substitutions (``{{ max_kv }}``, filled in by ``docs/conf.py`` at build time).
``tests/test_readme_numbers.py`` recomputes every tagged quantity and compares it with the
printed figure to the precision printed; ``python -m docs.tools.refresh_numbers`` rewrites
the tagged figures from the code (keeping each one's printed precision). So a change that
moves a seed figure fails CI until the text moves too, and moving the text is one command.

Each quantity is computed exactly as the command that prints it computes it (same scenario,
same speed grid), so the text quotes what a user sees.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from functools import cache

import numpy as np

# The grid of ``hypoid-mbs kv`` and of the main job (its defaults: 2000 speeds, 100-12 000 rpm).
KV_GRID_RPM = (100.0, 12000.0, 2000)

# A tagged figure in the text: the tag, then the number as printed (digits, an optional
# decimal point and fraction; a leading minus sign).
TAG = re.compile(r"<!-- seed:(?P<name>[a-z0-9_]+) -->(?P<number>[-\u2212]?[0-9]+(?:\.[0-9]+)?)")


@cache
def _seed():
    import hypoid_mbs as hm

    return hm.load_scenario("seed")


@cache
def _curve():
    import hypoid_mbs as hm

    lo, hi, n = KV_GRID_RPM
    return hm.dynamic_load_factor(_seed(), np.linspace(lo, hi, n))


@cache
def _model():
    import hypoid_mbs as hm

    return hm.linear_model(_seed())


@cache
def _modes():
    import hypoid_mbs as hm

    return hm.modal_analysis(_model())


@cache
def _cones():
    import hypoid_mbs as hm

    return hm.hypoid_geometry(_seed()).cones


@cache
def _geometry():
    import hypoid_mbs as hm

    return hm.hypoid_geometry(_seed())


@cache
def _ratios():
    import hypoid_mbs as hm

    return hm.tooth_pair_mesh(_seed()).ratios


@cache
def _dte_peak(order: int) -> tuple[float, float]:
    import hypoid_mbs as hm

    lo, hi, n = KV_GRID_RPM
    return hm.transmission_error(_seed(), np.linspace(lo, hi, n)).peak(order)


# The README's map: ``hypoid-mbs map seed --torques -2000,100,2000`` (tooth-pair mesh, the
# command's default speed grid).
MAP_TORQUES_NM = (-2000.0, 100.0, 2000.0)


@cache
def _map():
    from hypoid_mbs.solvers.analytic.operating_map import operating_map

    return operating_map(_seed(), MAP_TORQUES_NM)


def _map_row(torque: float) -> int:
    return MAP_TORQUES_NM.index(torque)


def _map_mode_shift(j: int) -> float:
    """Elastic mode j's frequency on coast against drive at |T_L| = 2000 N m (%)."""
    f = _map().natural_frequencies_hz
    return 100.0 * (f[_map_row(-2000.0), j - 1] / f[_map_row(2000.0), j - 1] - 1.0)


def _mesh_mode_index() -> int:
    # the mesh mode: the highest elastic mode (it stores most of its strain energy in the mesh)
    return len(_modes().frequencies_hz) - 1


def _own_variation() -> float:
    from hypoid_mbs.solvers.analytic.stability_chart import own_variation

    return own_variation(_seed())[0]


@cache
def _campbell():
    import hypoid_mbs as hm

    lo, hi, _ = KV_GRID_RPM
    return hm.campbell(_seed(), lo, hi).excited_crossings()


@cache
def _zetas() -> dict[int, float]:
    from hypoid_mbs.model.complex_modes import modal_damping_by_mode

    m = _model()
    return modal_damping_by_mode(m.M, m.K, m.C)


def _mode_hz(j: int) -> float:
    return float(_modes().frequencies_hz[j])


def _peak(i: int):
    return _curve().peaks[i]


@cache
def _six_dof(lock_tilts: bool = False):
    """final_drive's 14-DOF model, its curve (peaks resolved) and the attributed peak of
    max Kv, as ``hypoid-mbs sixdof final_drive`` computes them (the kv grid); with
    ``lock_tilts`` the same layout with the tilts constrained (what the tilts change)."""
    import hypoid_mbs as hm
    from hypoid_mbs.model.six_dof_model import six_dof_model
    from hypoid_mbs.solvers.analytic.six_dof import attributed_peaks, six_dof_curve

    lo, hi, n = KV_GRID_RPM
    s = hm.load_scenario("final_drive")
    model = six_dof_model(s, lock_tilts=lock_tilts)
    curve = six_dof_curve(s, np.linspace(lo, hi, n), lock_tilts=lock_tilts)
    return model, curve, max(attributed_peaks(model, curve), key=lambda p: p.kv)


def _six_dof_bearing_max(lock_tilts: bool = False) -> float:
    curve = _six_dof(lock_tilts)[1]
    return max(curve.bearing_peak(b)[0] for b in curve.bearing_kv)


def _lowest_bearing_mode_hz() -> float:
    """final_drive's lowest mode whose strain energy is mostly in the bearings (Hz)."""
    from hypoid_mbs.model.six_dof_modes import mode_energies

    model = _six_dof()[0]
    f = np.sqrt(model.elastic_omega2) / (2 * np.pi)
    return float(next(fj for fj, e in zip(f, mode_energies(model), strict=True)
                      if "bearings" in e.label.split("/")[0]))


def _whirl_change_pct() -> float:
    from hypoid_mbs.solvers.analytic.six_dof import whirl_frequencies

    model = _six_dof()[0]
    rest, top = whirl_frequencies(model, [0.0])[0], whirl_frequencies(model, [KV_GRID_RPM[1]])[0]
    return 100 * float(np.max(np.abs(top / rest - 1)))


# The 14-DOF final_drive beside the seed (the README's comparison; not seed figures, but
# checked the same way).
FINAL_DRIVE: dict[str, tuple[str, Callable[[], float]]] = {
    "final_drive_max_kv": ("final_drive 14-DOF max Kv", lambda: _six_dof()[1].kv_max),
    "final_drive_speed_of_max_kv_rpm": ("final_drive 14-DOF speed of max Kv (rpm)",
                                        lambda: _six_dof()[1].speed_at_kv_max),
    "final_drive_peak_mode_hz": ("final_drive: the mode behind max Kv, at that speed (Hz)",
                                 lambda: _six_dof()[2].frequency_hz),
    "final_drive_peak_harmonic": ("final_drive: the mesh harmonic behind max Kv",
                                  lambda: float(_six_dof()[2].harmonic)),
    "final_drive_locked_peak_mode_hz": ("the same, tilts locked (Hz)",
                                        lambda: _six_dof(True)[2].frequency_hz),
    "final_drive_locked_max_kv": ("final_drive max Kv, tilts locked",
                                  lambda: _six_dof(True)[1].kv_max),
    "final_drive_bearing_kv_max": ("final_drive: largest bearing dynamic factor",
                                   _six_dof_bearing_max),
    "final_drive_locked_bearing_kv_max": ("the same, tilts locked",
                                          lambda: _six_dof_bearing_max(True)),
    "final_drive_delta_sigma_mrad": ("final_drive static shaft angle change (mrad)",
                                     lambda: 1e3 * _six_dof()[1].static_misalignment[3]),
    "final_drive_delta_e_um": ("final_drive static offset change (um)",
                               lambda: 1e6 * _six_dof()[1].static_misalignment[0]),
    "final_drive_locked_delta_e_um": ("the same, tilts locked (um)",
                                      lambda: 1e6 * _six_dof(True)[1].static_misalignment[0]),
    "final_drive_bearing_mode_hz": ("final_drive's lowest bearing mode (Hz)",
                                    _lowest_bearing_mode_hz),
    "final_drive_whirl_pct": ("final_drive: largest frequency change from rest to 12 000 rpm "
                              "(gyroscopic, %)", _whirl_change_pct),
}

# name -> (what it is, how it is computed). Names are what the text's tags say.
QUANTITIES: dict[str, tuple[str, Callable[[], float]]] = {
    "max_kv": ("max Kv of the main job's curve", lambda: _curve().max_kv),
    "speed_of_max_kv_rpm": ("pinion speed of max Kv (rpm)", lambda: _curve().speed_of_max_kv),
    "main_peak_mode_hz": ("frequency of the mode behind max Kv (Hz)",
                          lambda: _peak(0).mode_frequency_hz),
    "main_peak_harmonic": ("mesh harmonic behind max Kv", lambda: float(_peak(0).harmonic)),
    "main_peak_zeta": ("modal damping ratio of the mode behind max Kv",
                       lambda: _peak(0).damping_ratio),
    "peak2_speed_rpm": ("speed of the second-highest Kv peak (rpm)", lambda: _peak(1).speed_rpm),
    "peak2_mode_hz": ("mode of the second-highest Kv peak (Hz)",
                      lambda: _peak(1).mode_frequency_hz),
    "peak2_harmonic": ("harmonic of the second-highest Kv peak", lambda: float(_peak(1).harmonic)),
    "peak2_zeta": ("modal damping ratio of the second peak's mode", lambda: _peak(1).damping_ratio),
    "peak3_speed_rpm": ("speed of the third Kv peak (rpm)", lambda: _peak(2).speed_rpm),
    "peak4_speed_rpm": ("speed of the fourth Kv peak (rpm)", lambda: _peak(3).speed_rpm),
    "peak5_speed_rpm": ("speed of the fifth Kv peak (rpm)", lambda: _peak(4).speed_rpm),
    "bearing_kv_pinion": ("max pinion bearing dynamic factor",
                          lambda: float(np.max(_curve().bearing_kv["pinion"]))),
    "bearing_kv_gear": ("max gear bearing dynamic factor",
                        lambda: float(np.max(_curve().bearing_kv["gear"]))),
    "static_mesh_force_kn": ("static mesh force F_n_bar (kN)",
                             lambda: _model().static_mesh_force / 1e3),
    "static_mesh_deflection_um": ("static mesh deflection (um)",
                                  lambda: _model().static_mesh_deflection * 1e6),
    "mesh_mode_hz": ("mesh mode natural frequency (Hz)",
                     lambda: _modes().frequencies_hz[_mesh_mode_index()]),
    "mesh_mode_h2_rpm": ("pinion speed at which mesh harmonic 2 meets the mesh mode (rpm)",
                         lambda: 60.0 * _modes().frequencies_hz[_mesh_mode_index()]
                         / (2 * _seed().gear_set.teeth_pinion)),
    "pitch_angle_pinion_deg": ("pinion pitch angle (deg)",
                               lambda: math.degrees(_cones().pitch_angle_pinion)),
    "pitch_angle_gear_deg": ("gear pitch angle (deg)",
                             lambda: math.degrees(_cones().pitch_angle_gear)),
    "spiral_angle_gear_deg": ("gear mean spiral angle (deg)",
                              lambda: math.degrees(_cones().spiral_angle_gear)),
    "pinion_mean_pitch_diameter_mm": ("pinion mean pitch diameter (mm)",
                                      lambda: 2e3 * _cones().pinion_mean_radius),
    "limit_pressure_angle_deg": ("limit pressure angle alpha_lim (deg)",
                                 lambda: math.degrees(_cones().limit_pressure_angle)),
    "eps_alpha": ("virtual transverse contact ratio eps_v_alpha", lambda: _ratios().transverse),
    "eps_beta": ("virtual face contact ratio eps_v_beta", lambda: _ratios().face),
    "eps_gamma": ("virtual total contact ratio eps_v_gamma", lambda: _ratios().total),
    "dte_h1_um": ("peak DTE of mesh order 1 on the kv grid (um)", lambda: _dte_peak(0)[0]),
    "dte_h1_rpm": ("speed of the peak DTE of mesh order 1 (rpm)", lambda: _dte_peak(0)[1]),
    "campbell1_rpm": ("speed of the strongest Campbell crossing (rpm)",
                      lambda: _campbell()[0].speed_rpm),
    "campbell1_kn": ("dynamic mesh force amplitude of the strongest crossing (kN)",
                     lambda: _campbell()[0].mesh_force_amplitude / 1e3),
    "campbell1_pct": ("the strongest crossing's force in % of F_n_bar",
                      lambda: 100 * _campbell()[0].mesh_force_amplitude
                      / _model().static_mesh_force),
    **{f"mode{j}_hz": (f"elastic natural frequency {j}, ascending (Hz)",
                       lambda j=j: _mode_hz(j)) for j in range(1, 10)},
    **{f"mode{j}_zeta": (f"modal damping ratio of elastic mode {j} (complex modes)",
                         lambda j=j: _zetas()[j]) for j in range(1, 10)},
    "mesh_mode_zeta": ("modal damping ratio of the mesh mode",
                       lambda: _zetas()[_mesh_mode_index()]),
    "coast_pressure_angle_deg": ("the coast flank's generated pressure angle alpha_nC (deg)",
                                 lambda: math.degrees(_geometry().coast_pressure_angle)),
    "drive_pressure_angle_deg": ("the drive flank's generated pressure angle alpha_nD (deg)",
                                 lambda: math.degrees(_geometry().pressure_angle)),
    **{f"map_kv_{name}": (f"max Kv of the map at T_L = {t:g} N m (tooth-pair mesh)",
                          lambda t=t: _map().max_kv[_map_row(t)])
       for name, t in (("drive_2000", 2000.0), ("coast_2000", -2000.0), ("drive_100", 100.0))},
    **{f"map_rpm_{name}": (f"pinion speed of max Kv of the map at T_L = {t:g} N m (rpm)",
                           lambda t=t: _map().speed_of_max_kv[_map_row(t)])
       for name, t in (("drive_2000", 2000.0), ("coast_2000", -2000.0))},
    "map_pairs_100": ("mean loaded tooth pairs at T_L = 100 N m",
                      lambda: _map().loaded_pairs[_map_row(100.0)]),
    "map_kbar_100_pct": ("mean mesh stiffness at 100 N m against 2000 N m (% change)",
                         lambda: 100.0 * (_map().mean_mesh_stiffness[_map_row(100.0)]
                                          / _map().mean_mesh_stiffness[_map_row(2000.0)] - 1)),
    "map_mode2_coast_pct": ("mode 2 on coast against drive at 2000 N m (% change)",
                            lambda: _map_mode_shift(2)),
    "map_mode9_coast_pct": ("mode 9 (the mesh mode) on coast against drive at 2000 N m (%)",
                            lambda: _map_mode_shift(9)),
    "own_stiffness_variation": ("first-harmonic stiffness variation alpha of the tooth pairs",
                                _own_variation),
    **FINAL_DRIVE,
}


def value(name: str) -> float:
    """The quantity ``name`` as the code computes it today."""
    if name not in QUANTITIES:
        raise KeyError(f"unknown seed quantity {name!r}; known: {', '.join(sorted(QUANTITIES))}")
    return float(QUANTITIES[name][1]())


def decimals(printed: str) -> int:
    """Digits after the decimal point of a printed figure (its precision)."""
    return len(printed.split(".", 1)[1]) if "." in printed else 0


def formatted(name: str, places: int) -> str:
    """The quantity printed with ``places`` decimals (a minus sign as ASCII '-')."""
    return f"{value(name):.{places}f}"


def substitutions(places: dict[str, int] | None = None) -> dict[str, str]:
    """Every quantity formatted for the documentation pages (MyST substitutions): speeds and
    harmonics whole, frequencies to 0.1 Hz, ratios and factors to the README's precision."""
    default = {"max_kv": 4, "main_peak_zeta": 3, "peak2_zeta": 3, "bearing_kv_pinion": 3,
               "bearing_kv_gear": 3, "static_mesh_force_kn": 2, "static_mesh_deflection_um": 1,
               "pitch_angle_pinion_deg": 2, "pitch_angle_gear_deg": 2,
               "spiral_angle_gear_deg": 1, "pinion_mean_pitch_diameter_mm": 1,
               "limit_pressure_angle_deg": 2, "eps_alpha": 3, "eps_beta": 3, "eps_gamma": 3,
               "dte_h1_um": 2, "own_stiffness_variation": 4, "campbell1_kn": 2,
               "campbell1_pct": 1,
               **{f"mode{j}_zeta": 3 for j in range(1, 10)}, "mesh_mode_zeta": 3,
               "final_drive_max_kv": 4, "final_drive_locked_max_kv": 4,
               "final_drive_bearing_kv_max": 3, "final_drive_locked_bearing_kv_max": 3,
               "final_drive_delta_sigma_mrad": 3, "final_drive_delta_e_um": 1,
               "final_drive_locked_delta_e_um": 1, "final_drive_whirl_pct": 1}
    default.update(places or {})
    out = {}
    for name in QUANTITIES:
        if name.endswith("_hz"):
            out[name] = formatted(name, default.get(name, 1))
        else:
            out[name] = formatted(name, default.get(name, 0))
    return out
