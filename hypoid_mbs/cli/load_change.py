"""``hypoid-mbs load [SCENARIO]``: Exudyn at a set speed under a load torque that changes in
time: a slow ramp, a tip-in / tip-out, or a drive -> coast reversal through the backlash
(the clunk), with its report and recording."""

from __future__ import annotations

import click

from hypoid_mbs.cli.multibody import _finish
from hypoid_mbs.cli.option_names import as_options
from hypoid_mbs.cli.progress import SimulationProgress
from hypoid_mbs.cli.recordings import run_model
from hypoid_mbs.cli.torque_tables import loaded_tables, table_options
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.excitation import mesh_excitation
from hypoid_mbs.mesh.load_dependence import scenario_at_torque
from hypoid_mbs.outputs.recording.load_change import write_load_change
from hypoid_mbs.outputs.recording.target import RecordingTarget, recording_options, run_notes
from hypoid_mbs.outputs.reports.load_change import load_change_lines
from hypoid_mbs.parameters.scenario import load_scenario
from hypoid_mbs.solvers.multibody.drive import TorqueProfile
from hypoid_mbs.solvers.multibody.simulate import simulate_load_change

# Typical normal backlash of an automotive hypoid set is 0.08-0.2 mm: the reversal preset
# assumes 0.1 mm when none is given (and says so).
REVERSAL_BACKLASH_UM = 100.0
KINDS = ("ramp", "tip-in", "reversal")
MESHES = ("scenario", "tables")


def preset(kind: str, torque: float) -> TorqueProfile:
    """The three load changes on the scenario's torque T: a ramp T/2 -> 3T/2 over 0.5 s; a
    tip-in T/4 -> T in 5 ms and a tip-out back after 90 ms; a reversal T/4 -> -T/4 in 20 ms."""
    if kind == "ramp":
        return TorqueProfile.ramp(0.5 * torque, 1.5 * torque, 0.5, t_start=0.05)
    if kind == "tip-in":
        return TorqueProfile((0.03, 0.035, 0.125, 0.13),
                             (0.25 * torque, torque, torque, 0.25 * torque))
    return TorqueProfile.ramp(0.25 * torque, -0.25 * torque, 0.02, t_start=0.03)


def _profile(text: str) -> TorqueProfile:
    try:
        pairs = [[float(x) for x in p.split(":")] for p in text.split(",") if p.strip()]
        times, torques = zip(*pairs, strict=True)
    except ValueError:
        raise HypoidInputError("--profile", text, "TIME_S:TORQUE_NM pairs, comma-separated, "
                               "e.g. 0.03:500,0.05:-500") from None
    return TorqueProfile(tuple(times), tuple(torques))


@click.command(name="load")
@click.argument("scenario", default="seed", required=False)
@click.option("--speed", "speed_rpm", type=float, default=1000.0, show_default=True,
              help="Set pinion speed (rpm).")
@click.option("--kind", type=click.Choice(KINDS), default="reversal", show_default=True,
              help="Load change on the scenario's T_L: ramp T/2 -> 3T/2 in 0.5 s, tip-in "
                   "T/4 -> T -> T/4, reversal T/4 -> -T/4 in 20 ms.")
@click.option("--profile", default=None, metavar="T_S:TORQUE_NM,...",
              help="Own piecewise-linear load torque instead of --kind.")
@click.option("--backlash-um", type=float, default=None,
              help=f"Normal backlash at the coast flank (µm); a reversal assumes "
                   f"{REVERSAL_BACKLASH_UM:g} µm if not given.")
@click.option("--settle", "settle_time_s", type=float, default=None,
              help="Time run after the profile's last point (s); default: the start "
                   "transient's decay to 1 %.")
@table_options(MESHES, "scenario", "The scenario's LTE throughout, or LTCA tables (--table) "
               "followed at the mesh's cycle-mean torque every step.")
@recording_options
def load_change(scenario: str, speed_rpm: float, kind: str, profile: str | None,
                backlash_um: float | None, settle_time_s: float | None, mesh: str,
                tables: tuple[str, ...], extrapolate: bool,
                recording: RecordingTarget) -> None:
    """Exudyn under a changing load torque: ramp, tip-in / tip-out, or reversal (clunk)."""
    s = load_scenario(scenario)
    load = _profile(profile) if profile else preset(kind, s.load.load_torque)
    loaded = loaded_tables(s, mesh, tables, extrapolate)
    notes = []
    if min(load.torques_nm) <= 0.0 and backlash_um is None:
        backlash_um = REVERSAL_BACKLASH_UM
        notes.append(f"backlash {backlash_um:g} µm assumed (typical normal backlash of an "
                     "automotive hypoid set: 80-200 µm)")
    with SimulationProgress(f"load change at {speed_rpm:g} rpm") as progress, as_options():
        run = simulate_load_change(s, speed_rpm, load, backlash_um=backlash_um,
                                   settle_time_s=settle_time_s, progress=progress,
                                   raise_on_failure=False, mesh=mesh, tables=loaded)
    start = scenario_at_torque(s, load.initial)

    def record(target: RecordingTarget):
        excitation = (mesh_excitation(start) if loaded is None
                      else loaded.excitation(load.initial))
        model, modal = run_model(start, excitation)
        return write_load_change(start, run, model=model, modal=modal, excitation=excitation,
                                 target=target, notes=[*notes, *run_notes(recording)])

    _finish(run, "\n".join([*notes, *load_change_lines(run)]), record, recording)
