"""Benchmark: analytic study variants per second, serial and on Dask (1 vs 2 workers).

    python benchmarks/bench_study.py [--variants 1024] [--api-variants 256] [--batch N]
                                     [--study scenarios/seed_study.toml]

Each variant: its inputs set on the base scenario (range-checked), geometry, model, modes,
the Kv curve on the study's speeds (1000 in the example) with the scenario's harmonics, its
peaks and outputs.

1. Per-variant loop of the public API: ``hm.dynamic_load_factor(scenario, speeds)`` per
   variant in a Python loop (the baseline; with its bearing factors, and without), on the
   first ``--api-variants``.
2. The stacked solver alone (:func:`hypoid_mbs.studies.batch_kv.batch_kv`, stacks of
   ``--batch`` variants, by default the study command's batch size for ``--variants``) and
   the study runner in this process (``scheduler="serial"``: the stacked solves plus the
   rows and the Parquet parts).
3. The study runner on a LocalCluster of 1 and of 2 single-threaded worker processes
   (cluster start-up not timed: the clusters are started first and passed by address; the
   workers' nannies set the BLAS thread counts to 1).

Rates per CPU second of this process are the per-core figures (they hold on a loaded
machine too); wall-clock rates are printed beside them, with the load average before and
after. BLAS is single-threaded here (the variables are set before numpy is imported): the
matrices are 10 x 10 to 18 x 18, for which threads only add overhead.
"""

from __future__ import annotations

import os

# One core means one BLAS thread (as in the Dask workers, whose nanny sets the same).
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

import hypoid_mbs as hm  # noqa: E402
from hypoid_mbs.studies.batch_kv import batch_kv  # noqa: E402
from hypoid_mbs.studies.inputs import set_inputs  # noqa: E402
from hypoid_mbs.studies.runner import (  # noqa: E402
    default_batch_size,
    run_study,
    worker_environment,
)
from hypoid_mbs.studies.sampling import design_values  # noqa: E402
from hypoid_mbs.studies.study_file import load_study  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def scenarios(study, values):
    return [set_inputs(study.base, {t: float(x) * t.to_si for p, x in
                                    zip(study.parameters, v, strict=True) for t in p.targets})
            for v in values]


def api_loop(study, values, bearings: bool = True) -> tuple[float, float]:
    """(wall, CPU) seconds of the per-variant loop."""
    lo, hi, points = study.speeds
    speeds = np.linspace(lo, hi, points)
    t0, c0 = time.perf_counter(), time.process_time()
    for s in scenarios(study, values):
        hm.dynamic_load_factor(s, speeds, bearings=bearings)
    return time.perf_counter() - t0, time.process_time() - c0


def stacked(study, values, batch: int) -> tuple[float, float]:
    lo, hi, points = study.speeds
    speeds = np.linspace(lo, hi, points)
    t0, c0 = time.perf_counter(), time.process_time()
    scen = scenarios(study, values)
    for i in range(0, len(scen), batch):
        batch_kv(scen[i:i + batch], speeds)
    return time.perf_counter() - t0, time.process_time() - c0


def runner(study, logs: Path, scheduler, batch: int) -> tuple[float, float]:
    t0, c0 = time.perf_counter(), time.process_time()
    run = run_study(study, logs, scheduler=scheduler, batch_size=batch)
    assert run.computed == study.samples and run.failed == 0
    return time.perf_counter() - t0, time.process_time() - c0


def workers_cpu(address: str) -> float:
    """CPU seconds the cluster's worker processes have used so far (a client of its own,
    closed before the timed run: a second client open during it halved the run's rate)."""
    from dask.distributed import Client

    with Client(address) as client:
        return sum(client.run(time.process_time).values())


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--variants", type=int, default=1024)
    ap.add_argument("--api-variants", type=int, default=256)
    ap.add_argument("--study", default=str(ROOT / "scenarios" / "seed_study.toml"))
    ap.add_argument("--batch", type=int, default=None, help="default: the study command's")
    args = ap.parse_args()
    args.batch = args.batch or default_batch_size(args.variants)
    import dataclasses

    from dask.distributed import LocalCluster

    study = dataclasses.replace(load_study(args.study), samples=args.variants)
    values = design_values(study)
    n, n_api = values.shape[0], min(args.api_variants, values.shape[0])
    load = os.getloadavg()
    api_loop(study, values[:8])  # warm-up: imports, geometry
    t_api = api_loop(study, values[:n_api])
    t_api_nb = api_loop(study, values[:n_api], bearings=False)
    stacked(study, values[:args.batch], args.batch)
    t_stacked = stacked(study, values, args.batch)
    with tempfile.TemporaryDirectory() as tmp:
        runner(dataclasses.replace(study, samples=args.batch), Path(tmp) / "warm0", "serial",
               args.batch)  # pyarrow's first import and write
        t_serial = runner(study, Path(tmp) / "serial", "serial", args.batch)
        rates = {}
        for workers in (1, 2):
            with worker_environment(), LocalCluster(
                    n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                    dashboard_address=None) as cluster:  # the nannies as run_study's
                warm = dataclasses.replace(study, samples=args.batch * workers)
                runner(warm, Path(tmp) / f"warm{workers}", cluster.scheduler_address,
                       args.batch)  # workers import the package and solve the geometry
                c0 = workers_cpu(cluster.scheduler_address)
                t = runner(study, Path(tmp) / f"dask{workers}", cluster.scheduler_address,
                           args.batch)
                rates[workers] = (*t, workers_cpu(cluster.scheduler_address) - c0)
    load_end = os.getloadavg()

    def rate(t, count):
        return f"{count / t[0]:8.1f} /s wall {count / t[1]:8.1f} /s CPU"

    print(f"{n} variants ({n_api} in the API loops), {study.speeds[2]} speeds each, "
          f"stacks of {args.batch}")
    print(f"load average {load[0]:.2f} at the start, {load_end[0]:.2f} at the end, on "
          f"{os.cpu_count()} cores")
    print(f"public API loop, 1 core:      {rate(t_api, n_api)}")
    print(f"  without bearing factors:    {rate(t_api_nb, n_api)}")
    print(f"stacked solver, 1 core:       {rate(t_stacked, n)} "
          f"({(t_api[1] / n_api) / (t_stacked[1] / n):.1f} x the API "
          f"loop, {(t_api_nb[1] / n_api) / (t_stacked[1] / n):.1f} x without bearings, CPU)")
    print(f"study runner serial, 1 core:  {rate(t_serial, n)} "
          f"({(t_api[0] / n_api) / (t_serial[0] / n):.1f} x the API loop, wall)")
    for w in (1, 2):  # the client, scheduler and Parquet writes share the cores with them
        print(f"Dask, {w} worker{'s' if w > 1 else ' '}:              {n / rates[w][0]:8.1f} /s "
              f"wall {n / rates[w][2]:8.1f} /s per worker CPU s (this process: "
              f"{1e6 * rates[w][1] / n:.0f} us CPU per variant)")
    print(f"Dask, 2 workers / 1 worker:   {rates[1][0] / rates[2][0]:8.2f} x (wall); "
          f"CPU seconds the workers got: {rates[1][2] / rates[1][0]:.2f} and "
          f"{rates[2][2] / rates[2][0]:.2f} per wall second")


if __name__ == "__main__":
    main()
