"""``hypoid-mbs map [SCENARIO] --torques ...``: the operating-point map (Kv, DTE per mesh
order, bearing factors over speed x load torque; torques < 0 on the coast flank), its table,
a contour PNG and the Campbell diagram per torque (``...-campbell.png``) under logs/."""

from __future__ import annotations

from pathlib import Path

import click

from hypoid_mbs.cli.options import option_speeds, speed_options
from hypoid_mbs.cli.torque_tables import loaded_tables, table_entries, table_options
from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.load_dependence import MESH_SOURCES
from hypoid_mbs.model.linear_model import linear_model
from hypoid_mbs.model.modal import modal_analysis
from hypoid_mbs.outputs.figures.footnote import scenario_footnote
from hypoid_mbs.outputs.figures.operating_map import (
    save_map_campbell_plot,
    save_operating_map_plot,
)
from hypoid_mbs.outputs.naming import figure_name
from hypoid_mbs.outputs.paths import logs_directory
from hypoid_mbs.outputs.recording.operating_map import write_operating_map
from hypoid_mbs.outputs.recording.target import (
    RecordingTarget,
    recording_message,
    recording_options,
    run_notes,
)
from hypoid_mbs.outputs.reports.operating_map import (
    MESH_NAMES,
    map_mode_lines,
    operating_map_lines,
)
from hypoid_mbs.parameters.scenario import load_scenario
from hypoid_mbs.solvers.analytic.operating_map import operating_map

DEFAULT_TORQUES = "250,500,1000,1500,2000,2500,3000"
FOOTNOTE = ("linear model rebuilt at each load torque (k_bar, F_n_bar, LTE at that load); "
            "red line: contact loss (min Fn < 0); white dots (Kv panel): resonance-refined "
            "max Kv per torque")


def _numbers(text: str, option: str) -> list[float]:
    try:
        return [float(x) for x in text.split(",") if x.strip()]
    except ValueError:
        raise HypoidInputError(option, text, "comma-separated numbers, e.g. "
                               + DEFAULT_TORQUES) from None


@click.command(name="map")
@recording_options
@click.argument("scenario", default="seed", required=False)
@click.option("--torques", default=DEFAULT_TORQUES, show_default=True,
              help="Load torques on the output (N m, comma-separated, increasing; < 0: the "
                   "coast flank, e.g. -300,-100,100,300).")
@speed_options()
@table_options(MESH_SOURCES, "tooth_pairs", "Mesh at each torque: tooth pairs re-shared, the "
               "scenario's LTE, or LTCA tables (--table).")
@click.option("--plot", "plot_file", type=click.Path(dir_okay=False), default=None,
              help="PNG file (default logs/<scenario>-map-<digest>.png).")
def operating_map_command(scenario: str, torques: str, from_rpm: float, to_rpm: float,
                          points: int, mesh: str, tables: tuple[str, ...], extrapolate: bool,
                          plot_file: str | None, recording: RecordingTarget) -> None:
    """Operating-point map: Kv, DTE per mesh order and bearing factors over speed x torque."""
    speeds = option_speeds(from_rpm, to_rpm, points)
    s = load_scenario(scenario)
    loaded = loaded_tables(s, mesh, tables, extrapolate)
    given = table_entries(tables)
    m = operating_map(s, _numbers(torques, "--torques"), speeds, mesh=mesh, tables=loaded)
    click.echo("\n".join([*operating_map_lines(m), *map_mode_lines(m)]))
    options = {"torques": list(m.torques_nm), "from": from_rpm, "to": to_rpm,
               "points": points, "mesh": mesh,
               "tables": given if isinstance(given, str) else sorted(given.items()),
               "extrapolate": extrapolate}
    path = plot_file or logs_directory() / figure_name(s, "map", options)
    png = save_operating_map_plot(m, path, f"Operating map (analytic), {s.name}: "
                                  f"{MESH_NAMES[mesh]}",
                                  scenario_footnote(s, FOOTNOTE,
                                                    lte=f"mesh at each torque: "
                                                        f"{MESH_NAMES[mesh]}"))
    click.echo(f"  wrote {png}")
    campbell = save_map_campbell_plot(
        m, s.gear_set.teeth_pinion, Path(path).with_name(Path(path).stem + "-campbell.png"),
        f"Modes per load torque (analytic), {s.name}: {MESH_NAMES[mesh]}",
        scenario_footnote(s, "undamped elastic modes of the linear model rebuilt at each load "
                             "torque (k_bar and, on the coast flank, its line of action)",
                          lte=f"mesh at each torque: {MESH_NAMES[mesh]}"))
    click.echo(f"  wrote {campbell}")
    model = linear_model(s)
    recorded = write_operating_map(s, m, model=model, modal=modal_analysis(model),
                                   target=recording, notes=run_notes(recording))
    click.echo(recording_message(recorded, recording))
