"""Recording of an operating-point map: one series per load torque on the pinion-speed
timeline (Kv, DTE of each reported mesh order, bearing factors), the modes at each torque and
the map's table, so the loads can be compared curve by curve in the viewer."""

from __future__ import annotations

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from hypoid_mbs.model.linear_model import LinearModel
from hypoid_mbs.model.modal import ModalAnalysis
from hypoid_mbs.outputs.figures.operating_map import torque_colours
from hypoid_mbs.outputs.recording.blueprint import TIMELINES, _documents, _plot, _text
from hypoid_mbs.outputs.recording.documents import record_documents, record_summary
from hypoid_mbs.outputs.recording.stream import Recording, index_columns
from hypoid_mbs.outputs.recording.summary import RunSummary, intervals
from hypoid_mbs.outputs.recording.target import RecordingTarget, speed_detail
from hypoid_mbs.outputs.reports.operating_map import map_mode_lines, operating_map_lines
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.operating_map import OperatingMap

TABLE_ENTITY = "docs/map"


def map_series(m: OperatingMap) -> dict[str, tuple[str, np.ndarray]]:
    """entity -> (plot title, (S, T) values): what the recording plots per torque."""
    out = {"map/kv": ("Kv = max Fn / static Fn, per load torque", m.kv.T)}
    for i, h in enumerate(m.orders):
        out[f"map/dte_order_{int(h)}_um"] = (f"DTE mesh order {int(h)} (µm), per load torque",
                                             1e6 * m.dte_amplitudes[..., i].T)
    for member, v in m.bearing_kv.items():
        out[f"map/bearing_{member}"] = (f"{member} bearing factor, per load torque", v.T)
    return out


def map_blueprint(m: OperatingMap) -> rrb.Blueprint:
    plots = [_plot(f"/{entity}", title) for entity, (title, _) in map_series(m).items()]
    left = rrb.Vertical(plots[0], rrb.Tabs(*plots[1:], name="DTE and bearings"),
                        row_shares=[3, 2])
    right = rrb.Vertical(_text(f"/{TABLE_ENTITY}", "Map per torque"), _documents(),
                         row_shares=[3, 2])
    return rrb.Blueprint(rrb.Horizontal(left, right, column_shares=[3, 2]),
                         rrb.TimePanel(timeline=TIMELINES[1], state="expanded"),
                         rrb.SelectionPanel(state="collapsed"), collapse_panels=False)


def write_operating_map(s: Scenario, m: OperatingMap, *, model: LinearModel,
                        modal: ModalAnalysis, target: RecordingTarget | None = None,
                        notes: list[str] | None = None) -> RunSummary:
    """Record the map ``m`` of scenario ``s`` (``model``/``modal``: at the scenario's torque,
    for the documents) and return its summary (the torque of the largest Kv as the headline)."""
    n = m.speeds_rpm
    detail = speed_detail(n.min(), n.max(), suffix=f"{m.torques_nm.size}torques")
    names = [f"T = {t:g} N m ({flank})" for t, flank in zip(m.torques_nm, m.flanks,
                                                             strict=True)]
    colors = [tuple(int(255 * x) for x in c[:3]) for c in torque_colours(m)]
    worst = int(np.argmax(m.max_kv))
    with Recording(s.name, "map", detail, target, map_blueprint(m)) as rec:
        record_documents(rec, model, modal)
        idx = index_columns(None, n)
        for entity, (_, values) in map_series(m).items():
            rec.scalars(entity, values, idx, names, colors)
        text = "\n".join([*operating_map_lines(m), "", *map_mode_lines(m)])
        rec.static(TABLE_ENTITY, rr.TextDocument(f"```\n{text}\n```",
                                                 media_type=rr.MediaType.MARKDOWN))
        out = RunSummary(
            scenario=s.name, description=s.description, source=s.source, command="map",
            detail=detail, static_mesh_force_n=float(m.static_mesh_force[worst]),
            speeds_rpm=[float(n.min()), float(n.max())],
            kv_analytic=float(m.max_kv[worst]),
            speed_at_kv_analytic_rpm=float(m.speed_of_max_kv[worst]),
            contact_loss={"analytic": intervals(n, m.contact_loss.any(axis=0)),
                          "unit": {"analytic": "rpm"}},
            notes=[f"largest Kv at T_L = {m.torques_nm[worst]:g} N m of "
                   f"{', '.join(f'{t:g}' for t in m.torques_nm)} N m", *(notes or [])])
        record_summary(rec, out)
    return out
