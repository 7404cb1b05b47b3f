"""The operating map builds the linear model once per torque and hands it to the Kv and DTE
curves; what it reports is what the curves give when they build the model themselves.

- The model build is counted over the whole map: one per torque (it was three).
- ``dynamic_load_factor(dynamics=...)`` and ``transmission_error(dynamics=...)`` against the
  same calls building their own model: the same arithmetic on the same inputs, so equal
  exactly (array_equal), and ``resolve_bearings=False`` / ``resolve=False`` leave the values
  at the user's speeds and Kv's resolved maximum as they are.
"""

from __future__ import annotations

import numpy as np

import hypoid_mbs as hm
from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
from hypoid_mbs.model import mesh_dynamics as md_module
from hypoid_mbs.results.analytic import MEMBERS
from hypoid_mbs.solvers.analytic import kv_curve, operating_map, steady_state
from hypoid_mbs.solvers.analytic import transmission_error as dte_module
from hypoid_mbs.solvers.analytic.transmission_error import transmission_error

SPEEDS = np.linspace(500.0, 12000.0, 40)


def test_one_model_build_per_torque(seed, monkeypatch):
    calls = []
    build = md_module.mesh_dynamics

    def counted(*args, **kwargs):
        calls.append(1)
        return build(*args, **kwargs)
    # every module that builds it by name
    for module in (md_module, kv_curve, operating_map, steady_state, dte_module):
        monkeypatch.setattr(module, "mesh_dynamics", counted)
    operating_map.operating_map(seed, [500.0, 1500.0, 3000.0], SPEEDS, mesh="scenario")
    assert len(calls) == 3


def test_curves_on_a_built_model_equal_their_own(seed):
    exc = tooth_pair_mesh(seed)
    md = md_module.mesh_dynamics(seed, exc)
    own = hm.dynamic_load_factor(seed, SPEEDS, excitation=exc)
    given = hm.dynamic_load_factor(seed, SPEEDS, dynamics=md, resolve_bearings=False)
    for name in ("kv", "fn_min", "resonance_speeds_rpm", "resonance_kv"):
        np.testing.assert_array_equal(getattr(given, name), getattr(own, name))
    assert given.max_kv == own.max_kv and given.speed_of_max_kv == own.speed_of_max_kv
    for m in MEMBERS:
        np.testing.assert_array_equal(given.bearing_kv[m], own.bearing_kv[m])
    assert given.resonance_bearing_speeds_rpm.size == 0 < own.resonance_bearing_speeds_rpm.size
    dte_own = transmission_error(seed, SPEEDS, excitation=exc)
    dte = transmission_error(seed, SPEEDS, dynamics=md, resolve=False)
    np.testing.assert_array_equal(dte.phasors, dte_own.phasors)
    assert dte.resonance_speeds_rpm.size == 0 < dte_own.resonance_speeds_rpm.size
