"""Recording of an Exudyn run under a changing load torque: the time series of every solver
sample (mesh force, speed, DOFs, bearing forces, contact state with the flank in contact),
the load torque itself and the Kv of every mesh cycle against the carrying flank's
quasi-static force; with a mesh that follows LTCA tables also the torque they were read at
and the mean mesh stiffness k_bar there, over time."""

from __future__ import annotations

import numpy as np

from hypoid_mbs.mesh.excitation import MeshExcitation
from hypoid_mbs.model.linear_model import LinearModel
from hypoid_mbs.model.modal import ModalAnalysis
from hypoid_mbs.outputs.recording.blueprint import run_blueprint
from hypoid_mbs.outputs.recording.documents import record_documents, record_summary
from hypoid_mbs.outputs.recording.scene import record_scene
from hypoid_mbs.outputs.recording.stream import Recording, index_columns
from hypoid_mbs.outputs.recording.summary import RunSummary, intervals
from hypoid_mbs.outputs.recording.target import RecordingTarget, speed_detail
from hypoid_mbs.outputs.recording.time_series import contact_codes, record_time_domain
from hypoid_mbs.outputs.reports.load_change import load_change_lines
from hypoid_mbs.parameters.scenario import Scenario
from hypoid_mbs.results.multibody import SEPARATED, MultibodyLoadChange

LOAD_ENTITY = "load_torque/set_nm"  # the load torque T_L(t), in its own tab
# A mesh following LTCA tables: the torque they were read at (beside T_L) and its k_bar
# (beside the mesh stiffness k(phi) of the start torque's mesh, in that tab)
MESH_TORQUE_ENTITY = "load_torque/mesh_table_nm"
MESH_STIFFNESS_ENTITY = "mesh/stiffness_n_per_m/mean_followed"


def write_load_change(s: Scenario, run: MultibodyLoadChange, *, model: LinearModel,
                      modal: ModalAnalysis, excitation: MeshExcitation,
                      target: RecordingTarget | None = None, detail: str | None = None,
                      notes: list[str] | None = None) -> RunSummary:
    """Record ``run`` (``model``: the linear model at the profile's first torque, whose static
    state the run starts from) and return its summary."""
    t = np.asarray(run.t, float)
    fn = np.asarray(run.mesh_force, float)
    detail = detail or speed_detail(run.speed, suffix="load")
    layout = run_blueprint(sweep=False, exudyn=True, load_torque=True,
                           force_title="Mesh force under the changing load (Exudyn; < 0: "
                                       "coast flank)")
    with Recording(s.name, "load", detail, target, layout) as rec:
        record_documents(rec, model, modal)
        record_scene(rec, model.geometry, s)
        record_time_domain(rec, model, excitation, t, np.asarray(run.dofs), fn,
                           run.bearing_forces, run.speed_rpm, "exudyn", False,
                           contact_codes(run, fn))
        rec.scalars(LOAD_ENTITY, run.torque_nm, index_columns(t), "load torque T_L (N m)",
                    (200, 60, 60))
        if run.mesh_table_torque_nm is not None:  # the mesh followed LTCA tables
            rec.scalars(MESH_TORQUE_ENTITY, run.mesh_table_torque_nm, index_columns(t),
                        "torque the LTCA tables were read at: cycle-mean mesh torque (N m)",
                        (60, 160, 60))
            rec.scalars(MESH_STIFFNESS_ENTITY, run.mesh_mean_stiffness, index_columns(t),
                        "mean mesh stiffness k_bar from the tables (N/m)", (120, 60, 160))
        kv = np.asarray(run.kv, float)
        if kv.size:
            rec.scalars("kv/exudyn", kv, index_columns(np.asarray(run.cycle_times_s)),
                        "Kv per mesh cycle (Exudyn, vs |T_L| / |lambda_g| of the flank)",
                        (30, 90, 200))
        out = RunSummary(
            scenario=s.name, description=s.description, source=s.source, command="load",
            detail=detail, static_mesh_force_n=run.static_mesh_force,
            speeds_rpm=[float(run.speed)],
            kv_exudyn=float(np.max(kv)) if kv.size and run.complete else None,
            speed_at_kv_exudyn_rpm=(float(run.cycle_speeds_rpm[int(np.argmax(kv))])
                                    if kv.size and run.complete else None),
            contact_loss={"exudyn": intervals(t, np.asarray(run.contact_state) == SEPARATED),
                          "unit": {"exudyn": "s"}},
            complete=run.complete,
            notes=[*load_change_lines(run), *(notes or [])])
        record_summary(rec, out)
    return out
