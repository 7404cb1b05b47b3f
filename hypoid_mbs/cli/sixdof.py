"""``hypoid-mbs sixdof [SCENARIO]``: the 14-DOF model of a scenario with a ``[layout]``
(built-in ``final_drive``): bearings and their static loads, natural frequencies with the
gyroscopic whirl split, Kv beside the 10-DOF model's, each bearing's dynamic factor, the
misalignment at the mesh, the DTE per mesh order, and Exudyn's linearization of the same
system cross-checked; a rerun recording of it all (:mod:`hypoid_mbs.outputs.recording.six_dof`)."""

from __future__ import annotations

import click
import numpy as np

from hypoid_mbs.cli.options import option_speeds, speed_options
from hypoid_mbs.model.linear_model import linear_model
from hypoid_mbs.model.mesh_dynamics import check_speed
from hypoid_mbs.model.six_dof_model import six_dof_model
from hypoid_mbs.model.six_dof_modes import mode_energies
from hypoid_mbs.outputs.figures.footnote import scenario_footnote
from hypoid_mbs.outputs.figures.six_dof import save_six_dof_plot
from hypoid_mbs.outputs.naming import figure_name
from hypoid_mbs.outputs.paths import logs_directory
from hypoid_mbs.outputs.recording.target import (
    RecordingTarget,
    recording_message,
    recording_options,
    run_notes,
)
from hypoid_mbs.outputs.reports.kv_curve import dte_lines
from hypoid_mbs.outputs.reports.six_dof import (
    bearing_report,
    curve_report,
    peaks_report,
    sensitivity_report,
    whirl_report,
)
from hypoid_mbs.parameters.scenario import load_scenario
from hypoid_mbs.solvers.analytic.kv_curve import dynamic_load_factor
from hypoid_mbs.solvers.analytic.six_dof import (
    attributed_peaks,
    six_dof_curve,
    whirl_frequencies,
    whirl_scores,
)
from hypoid_mbs.solvers.analytic.six_dof_sensitivity import bearing_sensitivities

FOOTNOTE = ("bearing factor: max of the force (t, r, a) on the housing over its static value; "
            "misalignment: pinion relative to gear at the mean point, spins excluded")


def dte_report(curve) -> str:
    """The largest DTE per mesh order on the 14-DOF curve, its peaks resolved between the
    speeds (line of action and as an angle at the gear), beside the LTE amplitude."""
    return "\n".join(["Peak dynamic transmission error per mesh order (delta_dyn = h^T dX, "
                      "h with its rotational part; peaks resolved between the speeds)",
                      *(line[2:] for line in dte_lines(curve.dte)[1:])])


def exudyn_check(model) -> str:
    """Exudyn's eigenfrequencies of the same 14-DOF system against the analytic ones."""
    from hypoid_mbs.solvers.multibody.six_dof_system import build_six_dof_multibody

    system = build_six_dof_multibody(model)
    f, _ = system.mbs.ComputeODE2Eigenvalues(constrainedCoordinates=system.locked,
                                             ignoreAlgebraicEquations=True,
                                             convert2Frequencies=True)
    f = np.sort(np.asarray(f))[1:]
    ref = np.sqrt(model.elastic_omega2) / (2 * np.pi)
    dev = float(np.max(np.abs(f / ref - 1)))
    return (f"Exudyn (members on one RigidBodySpringDamper per bearing): its {f.size} "
            f"linearized elastic frequencies equal the analytic ones within {dev:.1e} "
            "(relative)")


def steady_check(s, speed_rpm: float) -> str:
    """Exudyn's steady mesh-force harmonics at ``speed_rpm`` beside the analytic ones."""
    from hypoid_mbs.solvers.multibody.six_dof_steady import six_dof_steady

    check_speed(speed_rpm, "--steady")
    run = six_dof_steady(s, speed_rpm)
    harmonics, p_exu, wall = run.harmonics, run.mesh_force_phasors, run.wall_time_s
    p_ref = six_dof_curve(s, [speed_rpm]).mesh_force_phasors[0]
    lines = [f"Exudyn steady run at {speed_rpm:.0f} rpm ({wall:.1f} s; spinning members, "
             "gyroscopics from the rigid bodies): mesh force harmonics",
             f"  {'h':>3}{'|P_h| Exudyn (N)':>18}{'analytic (N)':>14}{'|difference|':>14}"]
    for h, a, b in zip(harmonics, p_exu, p_ref, strict=True):
        lines.append(f"  {h:>3}{abs(a):18.2f}{abs(b):14.2f}{100 * abs(a - b) / abs(b):13.2f}%")
    return "\n".join(lines)


def six_dof_analysis(s, model, speeds: np.ndarray, gyroscopic: bool = True):
    """The analytic 14-DOF chain over ``speeds``: the curve, the 10-DOF Kv beside it, the
    attributed peaks and the report (bearings, whirl, Kv and bearing factors, misalignment,
    DTE, peaks)."""
    top = float(np.max(speeds))
    curve = six_dof_curve(s, speeds, gyroscopic=gyroscopic, refine_dte=True)
    ten = dynamic_load_factor(s, speeds, bearings=False)
    f_rest = whirl_frequencies(model, [0.0])[0]
    f_top, scores = whirl_scores(model, top if gyroscopic else 0.0)
    f_ten = np.sqrt(linear_model(s).elastic_omega2) / (2 * np.pi)
    peaks = attributed_peaks(model, curve)
    report = "\n".join([
        bearing_report(model),
        whirl_report(f_rest, f_top, scores, top, f_ten, mode_energies(model)),
        curve_report(curve, ten), dte_report(curve), peaks_report(peaks)])
    return curve, ten, peaks, report


@click.command()
@click.argument("scenario", default="final_drive", required=False)
@speed_options()
@click.option("--gyroscopic/--no-gyroscopic", default=True, show_default=True,
              help="Gyroscopic moments of the spinning members (off: to see what they do).")
@click.option("--exudyn/--no-exudyn", "check_exudyn", default=True, show_default=True,
              help="Cross-check the modes with Exudyn's linearization of the same system.")
@click.option("--plot", "plot_file", type=click.Path(dir_okay=False), default=None,
              help="PNG file (default logs/<scenario>-sixdof-<digest>.png).")
@click.option("--sensitivity/--no-sensitivity", default=False, show_default=True,
              help="Also the sensitivities to each bearing's position and stiffness.")
@click.option("--steady", "steady_rpm", type=float, default=None,
              help="Also integrate the spinning system in Exudyn at this pinion speed (rpm) "
                   "and compare its mesh-force harmonics (a few seconds).")
@recording_options
def sixdof(scenario: str, from_rpm: float, to_rpm: float, points: int, gyroscopic: bool,
           check_exudyn: bool, plot_file: str | None, sensitivity: bool,
           steady_rpm: float | None, recording: RecordingTarget) -> None:
    """Six-DOF members on their bearings (a scenario with [layout]): bearing loads, whirl,
    Kv, bearing forces per bearing, misalignment at the mesh and DTE, and a recording."""
    speeds = option_speeds(from_rpm, to_rpm, points)
    s = load_scenario(scenario)
    model = six_dof_model(s)
    curve, ten, peaks, report = six_dof_analysis(s, model, speeds, gyroscopic)
    f_rest = whirl_frequencies(model, [0.0])[0]
    report = f"Scenario {s.name}: {s.description}\n{report}"
    click.echo(report)
    # the layout is part of this output's name (the 10-DOF names leave it out)
    path = plot_file or logs_directory() / figure_name(s, "sixdof", {
        "from": from_rpm, "to": to_rpm, "points": points, "gyroscopic": gyroscopic,
        "layout": repr(s.layout)})
    png = save_six_dof_plot(curve, path, ten, f"Six-DOF members on their bearings, {s.name}",
                            scenario_footnote(s, FOOTNOTE))
    click.echo(f"  wrote {png}")
    if sensitivity:
        click.echo(sensitivity_report(bearing_sensitivities(s, speeds), f_rest))
    if check_exudyn:
        click.echo(exudyn_check(model))
    if steady_rpm is not None:
        click.echo(steady_check(s, steady_rpm))
    recorded = None
    if recording.enabled:
        # the recorder (rerun) loads when used, not for --help
        from hypoid_mbs.outputs.recording.six_dof import write_six_dof

        recorded = write_six_dof(
            s, model, curve, ten, report=report, target=recording,
            peaks=[{"speed_rpm": p.speed_rpm, "kv": p.kv, "harmonic": p.harmonic,
                    "mode": p.mode, "mode_label": p.label,
                    "mode_frequency_hz": p.frequency_hz} for p in peaks],
            notes=run_notes(recording))
    click.echo(recording_message(recorded, recording))
