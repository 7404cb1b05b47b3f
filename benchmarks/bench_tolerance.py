"""Benchmark: tolerance Monte Carlo draws per CPU second, stacked against the per-variant path.

    python benchmarks/bench_tolerance.py [--variants 40] [--reference 3] [--points 900]
                                         [--grade 6] [--repeat 5]

One gear set (the seed), ``--variants`` pitch-deviation draws of one grade, on the user's
``--points`` speeds from 500 to 6000 rpm plus the speeds that resolve the error-free mesh's
resonance peaks (about 1000 in all by default), over the hunting cycle (451 mesh cycles,
1353 orders with 3 harmonics):

1. per-variant path (:func:`hypoid_mbs.studies.tolerance.pitch_error_kv`, what a study with
   ``[tolerance]`` runs per variant): exact load sharing, model, complex modes, phasors at
   all 1353 orders and the maximum from one FFT over the cycle, for each of the first
   ``--reference`` draws (it costs about a second each);
2. stacked path (:func:`hypoid_mbs.studies.tolerance.grade_kv`, what
   ``tolerance_monte_carlo`` runs): model, modes and the mesh gain G at the 153 rotation
   orders once, every draw's load sharing as one weighted sum over phases and draws, P = c G,
   and the maximum from the pinion and gear parts' samples: the best sample's crest refined
   first, the other crests only where their certified ceiling reaches it (all ``--variants``
   draws; the gear set's one-off work is in its time).

Rates are per CPU second of this process (the load average is printed: on a machine
shared with other jobs the CPU time of the same work varies by up to 2x), the best of
``--repeat`` alternated runs of both paths, wall-clock beside them; the two paths' Kv of the
common draws are compared (they must agree to round-off). BLAS single-threaded.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

import hypoid_mbs as hm  # noqa: E402
from hypoid_mbs.solvers.analytic.kv_curve import speed_range  # noqa: E402
from hypoid_mbs.studies.tolerance import (  # noqa: E402
    grade_kv,
    pitch_error_kv,
    resolving_speeds,
    variant_scenario,
    variant_seeds,
)

TARGET = 50.0  # variants per second per core (issue: on 1000 speeds)


def timed(run):
    cpu, wall = time.process_time(), time.perf_counter()
    out = run()
    return out, time.process_time() - cpu, time.perf_counter() - wall


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=40)
    ap.add_argument("--reference", type=int, default=3)
    ap.add_argument("--points", type=int, default=900)
    ap.add_argument("--grade", type=int, default=6)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    s = hm.load_scenario("seed")
    n = resolving_speeds(variant_scenario(s, args.grade, None, 3, 16),
                         speed_range(500.0, 6000.0, args.points))
    seeds = variant_seeds(1, args.variants)
    ref = seeds[:min(args.reference, len(seeds))]
    print(f"seed, grade {args.grade}: {args.variants} draws on {n.size} speeds "
          f"({args.points} + {n.size - args.points} around the resonance peaks); "
          f"load average {os.getloadavg()[0]:.1f} (2 cores)")
    runs = {"per-variant": [], "stacked": []}
    for _ in range(args.repeat):  # alternated: a change of the machine's load hits both
        per, cpu, wall = timed(lambda: np.array([
            pitch_error_kv(variant_scenario(s, args.grade, sd, 3, 16), n)[0] for sd in ref]))
        runs["per-variant"].append((cpu, wall))
        (stacked, _), cpu, wall = timed(lambda: grade_kv(s, args.grade, seeds, n))
        runs["stacked"].append((cpu, wall))
    (cpu_per, wall_per), (cpu_st, wall_st) = (min(runs[k]) for k in ("per-variant", "stacked"))
    diff = float(np.max(np.abs(stacked[:len(ref)] - per) / (per - 1.0)))
    rate_per, rate_st = len(ref) / cpu_per, len(seeds) / cpu_st
    for name, count, cpu, wall in (("per-variant", len(ref), cpu_per, wall_per),
                                   ("stacked", len(seeds), cpu_st, wall_st)):
        print(f"  {name:>11}: {count:3d} draws, {count / cpu:7.2f} variants per CPU second "
              f"({count / wall:.2f} per wall second)")
    print(f"  ratio stacked / per-variant: {rate_st / rate_per:.1f} (per CPU second, same run); "
          f"target {TARGET:g} variants per second per core: "
          f"{'met' if rate_st >= TARGET else 'not met'}")
    print(f"  largest difference of Kv - 1 between the paths: {diff:.1e} (relative)")


if __name__ == "__main__":
    main()
