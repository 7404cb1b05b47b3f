"""``hypoid-mbs run``, the main job: geometry, static state, modes, the analytic Kv curve and
a short Exudyn run-up against it, recorded. The whole text report is printed before any file
is written (:class:`~hypoid_mbs.cli.saving.Outputs`).

A scenario with a ``[layout]`` (built-in ``final_drive``) runs the 14-DOF chain instead:
geometry, bearings and their static loads, modes with the gyroscopic whirl split, Kv and each
bearing's dynamic factor, the misalignment at the mesh, the DTE, and Exudyn's run-up of the
14-DOF system against the analytic 14-DOF Kv, recorded
(:mod:`hypoid_mbs.outputs.recording.six_dof_runup`)."""

from __future__ import annotations

import click
import numpy as np

from hypoid_mbs.cli.kv import kv_files, kv_results
from hypoid_mbs.cli.progress import SimulationProgress
from hypoid_mbs.cli.recordings import MAIN_JOB_RUNUP, main_job_runup, record_runup
from hypoid_mbs.cli.saving import Outputs
from hypoid_mbs.model.linear_model import linear_model
from hypoid_mbs.model.modal import modal_analysis
from hypoid_mbs.outputs.recording.summary import summary_text
from hypoid_mbs.outputs.recording.target import (
    RecordingTarget,
    recording_message,
    recording_options,
    run_notes,
)
from hypoid_mbs.outputs.reports import model as report
from hypoid_mbs.parameters.scenario import load_scenario

SCENARIO = click.argument("scenario", default="seed", required=False)


@click.command()
@SCENARIO
@recording_options
def run(scenario: str, recording: RecordingTarget) -> None:
    """The main job: geometry report, static state, mode table, Kv curve, short Exudyn run-up."""
    s = load_scenario(scenario)
    if s.layout is not None:
        run_six_dof(s, recording)
        return
    model = linear_model(s)
    modal = modal_analysis(model)
    click.echo(f"Scenario {s.name}: {s.description}")
    click.echo(report.geometry_report(model.geometry))
    click.echo(report.static_report(model))
    from hypoid_mbs.model.complex_modes import modal_damping_by_mode

    click.echo(report.mode_table(modal, modal_damping_by_mode(model.M, model.K, model.C)))
    kv = kv_results(s)
    click.echo(kv.summary)
    ramp = f"run-up {MAIN_JOB_RUNUP['rpm_from']:g}->{MAIN_JOB_RUNUP['rpm_to']:g} rpm"
    speeds = (MAIN_JOB_RUNUP["rpm_from"], MAIN_JOB_RUNUP["rpm_to"], MAIN_JOB_RUNUP["duration_s"])
    with SimulationProgress(ramp, ramp=speeds) as progress:
        # a SolverError: its partial result recorded to the target, then the one-line error
        runup, analytic, notes = main_job_runup(s, recording, progress=progress)

    def record(target: RecordingTarget):
        return record_runup(s, runup, analytic=analytic, target=target, command="run",
                            notes=[*notes, *run_notes(recording)])

    # the run-up's summary is the one its recording stores: made without writing first, so
    # the whole report is out before any file
    click.echo("Run-up (Exudyn) against the analytic steady Kv\n"
               + summary_text(record(RecordingTarget("none"))))
    saved = Outputs()
    stem = f"{s.name}-{recording.tag}" if recording.tag else s.name
    click.echo(kv_files(kv, saved, stem))
    summary = saved.write("the recording", lambda: record(recording)) if recording.enabled \
        else None
    click.echo(recording_message(summary, recording))


def run_six_dof(s, recording: RecordingTarget) -> None:
    """The main job on the 14-DOF model of a scenario with a ``[layout]`` (module docstring):
    the analytic chain, then the main job's short Exudyn run-up of the 14-DOF system against
    the analytic 14-DOF Kv (+ the ramp's inertia load)."""
    from hypoid_mbs.cli.options import option_speeds
    from hypoid_mbs.cli.sixdof import six_dof_analysis
    from hypoid_mbs.model.six_dof_model import six_dof_model
    from hypoid_mbs.outputs.reports.multibody import sweep_report
    from hypoid_mbs.results.comparison import runup_comparison
    from hypoid_mbs.solvers.analytic.six_dof import six_dof_curve
    from hypoid_mbs.solvers.multibody.six_dof_runup import simulate_six_dof_runup

    model = six_dof_model(s)
    p = MAIN_JOB_RUNUP
    _, _, _, text = six_dof_analysis(s, model, option_speeds(p["rpm_from"], p["rpm_to"], 400))
    click.echo(f"Scenario {s.name}: {s.description} (14-DOF model: members on their "
               "bearings)")
    click.echo(report.geometry_report(model.geometry))
    click.echo(text)
    ramp = f"14-DOF run-up {p['rpm_from']:g}->{p['rpm_to']:g} rpm"
    with SimulationProgress(ramp, ramp=(p["rpm_from"], p["rpm_to"], p["duration_s"])) as progress:
        runup = simulate_six_dof_runup(s, p["rpm_from"], p["rpm_to"], p["duration_s"],
                                       progress=progress)
    # the analytic companion: a grid over the run's speeds plus its own Kv speeds exactly
    grid = np.union1d(np.linspace(p["rpm_from"], p["rpm_to"], 400), runup.kv_speeds_rpm)
    comparison = runup_comparison(model, runup, six_dof_curve(s, grid, bearings=False))
    d = comparison.deviation
    lines = [sweep_report(runup).replace("(Exudyn,", "(Exudyn 14-DOF,", 1)]
    if d is not None:
        lines.append(f"  largest deviation of the envelope from the analytic 14-DOF Kv + ramp "
                     f"load: {d.value:+.4f} ({100 * d.relative:+.2f} %) at {d.at:.0f} rpm "
                     "(a fast ramp crosses a lightly damped resonance before it builds up)")
    lines.append(runup_loads_report(runup))
    click.echo("\n".join(lines))
    summary = None
    if recording.enabled:
        from hypoid_mbs.outputs.recording.six_dof_runup import write_six_dof_runup

        saved = Outputs()
        summary = saved.write("the recording", lambda: write_six_dof_runup(
            s, model, runup, comparison=comparison, report=text + "\n" + "\n".join(lines),
            target=recording, notes=run_notes(recording)))
    click.echo(recording_message(summary, recording))


MISALIGNMENT_ROWS = (("delta E", 1e6, "um"), ("delta P", 1e6, "um"), ("delta G", 1e6, "um"),
                     ("delta Sigma", 1e3, "mrad"))


def runup_loads_report(runup) -> str:
    """Each bearing's largest force over the ramp (Exudyn, static part included) beside its
    static value, and the misalignment's range over the ramp."""
    ramp = runup.t >= runup.t[-1] - runup.duration_s
    speed = runup.speed_rpm[ramp]
    lines = ["  bearing forces over the ramp (t, r, a on the housing, Exudyn):",
             f"  {'bearing':<18}{'static |F| (N)':>15}{'max |F| (N)':>13}{'at (rpm)':>10}"]
    for name, force in runup.bearing_forces.items():
        size = np.linalg.norm(force[ramp][:, :3], axis=1)
        k = int(np.argmax(size))
        static = float(np.linalg.norm(runup.static_bearing_forces[name][:3]))
        lines.append(f"  {name:<18}{static:15.0f}{size[k]:13.0f}{speed[k]:10.0f}")
    lines.append("  misalignment at the mesh over the ramp (static at the load, min .. max):")
    mis = runup.misalignment[ramp]
    for (label, scale, unit), static, column in zip(MISALIGNMENT_ROWS,
                                                    runup.static_misalignment, mis.T,
                                                    strict=True):
        lines.append(f"  {label:<12}{scale * static:+10.3f} {unit:<4}  {scale * column.min():+.3f} "
                     f".. {scale * column.max():+.3f} {unit}")
    return "\n".join(lines)
