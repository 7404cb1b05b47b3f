"""The viewer layout saved into every recording, so the file opens ready to read.

Left: mesh force (Exudyn and analytic on one plot), Kv, then tabs with speed, DOFs, bearing
forces, mesh (LTE, stiffness, deflection) and the contact state. Right: the 3D view of the
pitch-cone frusta and the line of action, over tabs with the summary, the scenario, the
geometry against the table and the mode table. A sweep (run-up, Kv curve) opens on the
pinion-speed timeline, steady running on ``sim_time``.

Every plot shows the whole recorded range on both timelines (rerun's default for a sequence
timeline is a window around the cursor, which cut a sweep to ~1500 rpm), and the documents
are shown monospaced without word wrap, so their tables stay aligned in a narrow pane. A
steady run's Kv plot gets a y range around 1 (two equal Kv values otherwise auto-scale to a
1e-6 wide axis and look far apart).
"""

from __future__ import annotations

import rerun.blueprint as rrb
import rerun.blueprint.archetypes as rrba
from rerun.encodings import TimeRange

TIMELINES = ("sim_time", "speed (rpm)")  # stream.TIME, stream.SPEED
TRANSLATIONS = ["/dofs/pinion", "/dofs/gear"]  # the DOF groups of recording.DOF_GROUPS
ROTATIONS = ["/dofs/rotations"]


def _whole_range() -> list[rrb.VisibleTimeRange]:
    every = rrb.TimeRangeBoundary.infinite()
    return [rrb.VisibleTimeRange(tl, start=every, end=every) for tl in TIMELINES]


CAMPBELL_TITLE = ("Campbell (Hz): modes grey · mesh h = 1 blue, 2 orange, 3 green · "
                  "crossings red, size ~ |P_h|")


NO_LEGEND = rrb.PlotLegend(visible=False)


def _keyed(title: str | None) -> dict:
    """No legend for a plot whose ``title`` carries its colour key."""
    return {} if title is None else {"plot_legend": NO_LEGEND}


def _plot(origin: str, name: str, corner: rrb.Corner2D = rrb.Corner2D.RightTop,
          **kwargs) -> rrb.TimeSeriesView:
    """A time series view over the whole recorded range of either timeline: the data queried
    (``time_ranges``) and the x axis shown (``axis_x``)."""
    every = rrb.TimeRangeBoundary.infinite()
    axis_x = rrba.TimeAxis(view_range=TimeRange(start=every, end=every))
    # legend top right by default: a sweep's resonances (the tallest features) are at its
    # low speeds
    kwargs.setdefault("plot_legend", rrb.PlotLegend(corner=corner))
    return rrb.TimeSeriesView(origin=origin, name=name, time_ranges=_whole_range(),
                              axis_x=axis_x, **kwargs)


def _text(origin: str, name: str) -> rrb.TextDocumentView:
    return rrb.TextDocumentView(origin=origin, name=name, format_options=rrba.TextDocumentFormat(
        monospace=True, word_wrap=False))


def _documents() -> rrb.Tabs:
    return rrb.Tabs(
        _text("/docs/summary", "Summary"),
        _text("/docs/scenario", "Scenario"),
        _text("/docs/geometry", "Geometry vs table"),
        _text("/docs/modes", "Modes"),
        name="Documents",
    )


def _signals(orders: bool = False, load_torque: bool = False) -> rrb.Tabs:
    extra = [_plot("/order_tracks", "Order tracks (Exudyn)")] if orders else []
    # a run under a changing load: its torque first (N m has no place on the speed's axis)
    first = [_plot("/load_torque", "Load torque (N m)")] if load_torque else []
    return rrb.Tabs(
        *first,
        _plot("/speed", "Speed (rpm)", plot_legend=NO_LEGEND),  # one series, named above
        _plot("/dofs", "DOFs: x, y, z (m)", contents=TRANSLATIONS),
        _plot("/dofs", "DOFs: theta (rad)", contents=ROTATIONS),
        _plot("/bearing_force", "Bearing forces (N)"),
        _plot("/mesh/lte_and_deflection_um", "LTE and deflection (um)"),
        _plot("/mesh/stiffness_n_per_m", "Mesh stiffness (N/m)"),
        rrb.StateTimelineView(origin="/mesh/contact", name="Contact"),
        *extra,
        name="Signals",
    )


def run_blueprint(*, sweep: bool, exudyn: bool, time_domain: bool = True,
                  kv_range: tuple[float, float] | None = None,
                  force_title: str | None = None, campbell: bool = False,
                  orders: bool = False,
                  campbell_range_hz: tuple[float, float] | None = None,
                  kv_title: str | None = None, load_torque: bool = False) -> rrb.Blueprint:
    """Layout of a run's recording. ``time_domain=False``: an analytic Kv curve only.
    ``kv_range``: fixed y range of the Kv plot (else auto); ``force_title`` and
    ``kv_title``: the mesh-force and Kv plots' names, which then carry their colour key in
    place of a legend (a legend covers a sweep's curves in any corner); ``campbell``: a
    Campbell diagram below the Kv curve (same speed axis), its frequency axis over
    ``campbell_range_hz`` (just above the highest mode: the order lines would stretch it to
    h z_p n_max / 60); ``orders``: a tab with a sweep's order tracks; ``load_torque``: a
    first tab with the load torque of a run under a changing load."""
    axis = None if kv_range is None else rrba.ScalarAxis(range=kv_range, zoom_lock=False)
    kv = _plot("/kv", kv_title or "Kv = max Fn / static Fn", axis_y=axis, **_keyed(kv_title))
    if time_domain or exudyn:
        title = force_title or ("Mesh force: Exudyn vs analytic" if exudyn
                                else "Mesh force (analytic)")
        left = rrb.Vertical(_plot("/mesh_force", title, **_keyed(force_title)), kv,
                            _signals(orders, load_torque), row_shares=[3, 2, 3])
    else:
        below = [_plot("/fn_min", "min Fn (N), analytic", plot_legend=NO_LEGEND)]
        if campbell:
            # Its 9 modes, 5 orders and 3 crossing classes would need a legend over a third
            # of the plot, on data wherever it sits: no legend, the colour key in the name
            # (each line's name shows on hover; the modes are in the Modes tab; the shaft
            # orders, without a source, are light grey).
            axis_y = None if campbell_range_hz is None else rrba.ScalarAxis(
                range=campbell_range_hz, zoom_lock=False)
            below.append(_plot("/campbell", CAMPBELL_TITLE, axis_y=axis_y,
                               plot_legend=NO_LEGEND))
        left = rrb.Vertical(kv, *below, row_shares=[2, 1, 3][:1 + len(below)])
    right = rrb.Vertical(rrb.Spatial3DView(origin="/world", name="Pitch cones and mesh force"),
                         _documents(), row_shares=[3, 2])
    return rrb.Blueprint(
        rrb.Horizontal(left, right, column_shares=[3, 2]),
        rrb.TimePanel(timeline=TIMELINES[1] if sweep else TIMELINES[0], state="expanded"),
        rrb.SelectionPanel(state="collapsed"),
        collapse_panels=False,
    )
