"""Benchmark: an operating-point map of 200 speeds x 20 load torques (seed, drive flank).

    python benchmarks/bench_map.py [--speeds 200] [--torques 20] [--repeat 3]

Times :func:`hypoid_mbs.solvers.analytic.operating_map.operating_map` with the tooth-pair
mesh (load re-shared at each torque, 24 harmonics) and with the scenario's 3-harmonic LTE
against the 2 s target and, in the same run, against a baseline: per torque what the map
would cost computed from the public calls a user has - the mesh at that load, one
``dynamic_load_factor`` and one ``transmission_error`` curve (each building its own model and
resolving the resonance peaks of everything it returns: Kv, the bearing factors, the DTE per
harmonic) and the modes. The map builds the model once per torque and resolves only the
maximum it reports (Kv's); the values it reports are the baseline's (checked here: equal to
1e-12). Best of ``--repeat``, CPU seconds of this process and wall seconds, with the load
average (the machine is shared: the ratio is what carries over). BLAS single-threaded, as
the other benchmarks, unless OPENBLAS_NUM_THREADS is set (on this loaded 2-core machine two
BLAS threads about double the CPU seconds of the same map: they spin in the small products).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import hypoid_mbs as hm  # noqa: E402
from hypoid_mbs.mesh.load_dependence import mesh_at_torque  # noqa: E402
from hypoid_mbs.model.mesh_dynamics import mesh_dynamics  # noqa: E402
from hypoid_mbs.model.modal import modal_analysis  # noqa: E402
from hypoid_mbs.solvers.analytic.operating_map import operating_map  # noqa: E402
from hypoid_mbs.solvers.analytic.transmission_error import transmission_error  # noqa: E402

TARGET_S = 2.0


def best(fn, repeat: int) -> tuple[float, float, object]:
    """(wall s, CPU s of this process, result) of the fastest of ``repeat`` runs (by CPU): on
    a shared machine the CPU seconds are what the map costs, the wall seconds what the user
    waits."""
    runs = []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        out = fn()
        runs.append((time.perf_counter() - t, time.process_time() - c, out))
    return min(runs, key=lambda r: r[1])


def baseline(s, torques, n, mesh):
    """The map's quantities from the public per-curve calls (see the module docstring)."""
    kv, peak = [], []
    for t in torques:
        st, exc = mesh_at_torque(s, t, mesh)
        curve = hm.dynamic_load_factor(st, n, excitation=exc)
        transmission_error(st, n, excitation=exc)
        modal_analysis(mesh_dynamics(st, exc).model)
        kv.append(curve.kv)
        peak.append(curve.max_kv)
    return np.array(kv), np.array(peak)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=int, default=200)
    ap.add_argument("--torques", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    s = hm.load_scenario("seed")
    n = np.linspace(500.0, 12000.0, a.speeds)
    torques = np.linspace(100.0, 4000.0, a.torques)
    operating_map(s, torques[:1], n)  # imports and caches outside the timing
    load = os.getloadavg()
    print(f"operating map, {a.speeds} speeds x {a.torques} torques (best of {a.repeat}; "
          f"load average {load[0]:.2f} on {os.cpu_count()} cores; BLAS threads "
          f"{os.environ['OPENBLAS_NUM_THREADS']})")
    for mesh in ("tooth_pairs", "scenario"):
        t_map, c_map, m = best(lambda mesh=mesh: operating_map(s, torques, n, mesh=mesh),
                               a.repeat)
        t_ref, c_ref, (kv, peak) = best(lambda mesh=mesh: baseline(s, torques, n, mesh),
                                        a.repeat)
        same = bool(np.allclose(m.kv, kv, rtol=1e-12, atol=0)
                    and np.allclose(m.max_kv, peak, rtol=1e-12, atol=0))
        print(f"  {mesh:12s} map {c_map:6.2f} s CPU {t_map:6.2f} s wall "
              f"({1e3 * c_map / a.torques:5.1f} ms CPU per torque)   baseline {c_ref:6.2f} s "
              f"CPU {t_ref:6.2f} s wall   speed-up {c_ref / c_map:4.1f}x CPU   "
              f"target {TARGET_S:g} s: {'met' if c_map < TARGET_S else 'NOT met'} (CPU), "
              f"{'met' if t_map < TARGET_S else 'not met'} (wall)   same values: {same}")
    print(f"load average after: {os.getloadavg()[0]:.2f}")


if __name__ == "__main__":
    main()
