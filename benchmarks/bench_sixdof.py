"""Benchmark: the 14-DOF Kv curve (gyroscopics included) against the
10-DOF one (one complex-mode decomposition), measured in one run.

    python benchmarks/bench_sixdof.py [--speeds 10000] [--repeat 3] [--scenario final_drive]

Timed, best of ``--repeat``, model build excluded (done once per scenario):

1. 10-DOF Kv only: the mesh force phasors of all speeds x harmonics in one broadcast
   (``steady_state.output_phasors``) and their exact max/min.
2. 14-DOF Kv only: D(Omega_p, h) X = F on the free DOFs (``six_dof.dof_phasors``: complex
   modes of the spin-free system, the rank-4 gyroscopic part by Woodbury, a stacked 4x4
   solve per speed and harmonic) and the same max/min.
3. 14-DOF whole curve (``six_dof_curve``): Kv, every bearing's dynamic factor and the four
   misalignment amplitudes.

Target (issue 20): 2. under 0.5 s for 10 000 speeds on this machine class; the ratio 2./1.
is what carries over between machines. ``--exudyn`` also times Exudyn's steady run of the
spinning 14-DOF system at 2000 rpm, and the 1-s run-up 500 -> 12 000 rpm of the 14-DOF
system (``simulate_six_dof_runup``) against the 10-DOF one (``simulate_runup``, the seed),
both measured in this run (issue 20's target: the 14-DOF run-up in at most 3 s here, the
10-DOF one taking 1.5 s: a ratio of 2). The 10-DOF
curve is the seed's, the 14-DOF one the scenario's (default final_drive: the seed's gear
set on its layout; both 3 LTE harmonics).
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

import hypoid_mbs as hm
from hypoid_mbs.model.mesh_dynamics import mesh_dynamics
from hypoid_mbs.solvers.analytic.periodic_extrema import extrema
from hypoid_mbs.solvers.analytic.six_dof import dof_phasors, excited_model, six_dof_curve
from hypoid_mbs.solvers.analytic.steady_state import output_phasors


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", type=int, default=10000)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenario", default="final_drive")
    ap.add_argument("--exudyn", action="store_true", help="also time an Exudyn steady run")
    args = ap.parse_args()
    speeds = np.linspace(100.0, 12000.0, args.speeds)
    seed = hm.load_scenario("seed")
    md = mesh_dynamics(seed)

    def ten():
        p, _ = output_phasors(md, speeds, bearings=False)
        extrema(md.model.static_mesh_force, p, md.harmonics)

    scenario = hm.load_scenario(args.scenario)
    model, exc = excited_model(scenario)
    h = np.asarray(exc.harmonics)
    c = np.asarray(exc.coefficients, dtype=complex)

    def six():
        X, z = dof_phasors(model, speeds, h, c)
        extrema(model.static_mesh_force, z * (X @ model.mesh_vector - c), h)

    t10, t14 = best(ten, args.repeat), best(six, args.repeat)
    t_full = best(lambda: six_dof_curve(scenario, speeds), 1)
    load = os.getloadavg()[0]
    print(f"Kv curve, {args.speeds} speeds x {h.size} harmonics; load average {load:.1f} on "
          f"{os.cpu_count()} cores (times grow with it; the ratio much less)")
    print("| curve | wall time | note |")
    print("|---|---|---|")
    print(f"| 10-DOF Kv (seed), complex modes | {1e3 * t10:.0f} ms | best of {args.repeat} |")
    print(f"| 14-DOF Kv ({args.scenario}), complex modes + Woodbury gyroscopics | "
          f"{1e3 * t14:.0f} ms | best of {args.repeat}; {model.free.size} free DOFs |")
    print(f"| 14-DOF whole curve (Kv, {len(model.bearing_outputs)} bearings, misalignment) | "
          f"{1e3 * t_full:.0f} ms | one run, model build included |")
    print(f"14-DOF / 10-DOF Kv time: {t14 / t10:.2f}x; target 14-DOF Kv < 500 ms: "
          f"{'met' if t14 < 0.5 else 'not met'} at this load")
    if args.exudyn:
        from hypoid_mbs.solvers.multibody.six_dof_steady import six_dof_steady

        run = six_dof_steady(scenario, 2000.0)
        print(f"Exudyn 14-DOF steady run at 2000 rpm: {run.steps} steps in "
              f"{run.wall_time_s:.2f} s, {run.steps / run.wall_time_s:.0f} steps/s")
        from hypoid_mbs.solvers.multibody.simulate import simulate_runup
        from hypoid_mbs.solvers.multibody.six_dof_runup import simulate_six_dof_runup

        rows = []
        for label, fn, sc in (("10-DOF (seed)", simulate_runup, seed),
                              (f"14-DOF ({args.scenario})", simulate_six_dof_runup, scenario)):
            cpu = time.process_time()
            r = fn(sc, 500.0, 12000.0, 1.0)
            rows.append((label, r.wall_time_s, time.process_time() - cpu, r.steps))
        print("| 1-s run-up 500 -> 12 000 rpm | wall (s) | CPU (s) | steps | steps/s (wall) |")
        print("|---|---|---|---|---|")
        for label, wall, cpu, steps in rows:
            print(f"| {label} | {wall:.2f} | {cpu:.2f} | {steps} | {steps / wall:.0f} |")
        print(f"14-DOF / 10-DOF run-up time: {rows[1][1] / rows[0][1]:.2f}x wall, "
              f"{rows[1][2] / rows[0][2]:.2f}x CPU (target <= 2x: 3 s against 1.5 s); "
              f"14-DOF run-up <= 3 s: {'met' if rows[1][1] <= 3.0 else 'not met'} at load "
              f"{os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
