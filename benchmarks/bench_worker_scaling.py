"""Benchmark: a study on an external cluster started as a user starts one, 1 worker against 2.

    python benchmarks/bench_worker_scaling.py [--variants 2048] [--repeats 5] [--batch 64]
                                              [--study scenarios/seed_study.toml]

Per repeat and per worker count, a fresh ``dask scheduler`` on 127.0.0.1 and the README's
``hypoid-mbs worker ADDRESS --nworkers N`` (one single-threaded worker process per core,
one BLAS thread, no glibc trim threshold); the study runs from this process with
``--scheduler ADDRESS`` after a warm-up batch per worker (imports and the gear set's geometry
are not the steady rate). Reported: the wall time of each run, the speed-up 2 workers / 1
worker of each repeat, and their spread (min, median, max). The target on a 2-core machine
is >= 1.8x: the client, the scheduler and the Parquet writes share the two cores with the
workers, so 2x is not reachable.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 1.8


def _env() -> dict:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    return env


def _cluster(workers: int, d: Path) -> tuple[str, list[subprocess.Popen]]:
    """A scheduler and ``hypoid-mbs worker`` with ``workers`` processes, ready."""
    from dask.distributed import Client

    info = d / "scheduler.json"
    procs = [subprocess.Popen(
        [sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
         "--port", "0", "--no-dashboard", "--scheduler-file", str(info)],
        env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    deadline = time.monotonic() + 60
    while not info.exists() or not info.read_text().strip():
        if time.monotonic() > deadline:
            raise RuntimeError("the scheduler did not start within 60 s")
        time.sleep(0.1)
    address = json.loads(info.read_text())["address"]
    procs.append(subprocess.Popen(
        [sys.executable, "-m", "hypoid_mbs.cli.main", "worker", address, "--nworkers",
         str(workers)], env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    with Client(address) as client:
        client.wait_for_workers(workers, timeout=120)
    return address, procs


def _stop(procs: list[subprocess.Popen]) -> None:
    for p in reversed(procs):
        p.terminate()
    for p in reversed(procs):
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def timed_run(study, workers: int, batch: int) -> float:
    from hypoid_mbs.studies.runner import run_study

    with tempfile.TemporaryDirectory() as tmp:
        address, procs = _cluster(workers, Path(tmp))
        try:
            warm = dataclasses.replace(study, samples=batch * workers)
            run_study(warm, Path(tmp) / "warm", scheduler=address, batch_size=batch)
            t = time.perf_counter()
            run = run_study(study, Path(tmp) / "run", scheduler=address, batch_size=batch)
            wall = time.perf_counter() - t
        finally:
            _stop(procs)
    if run.computed != study.samples or run.failed:
        raise RuntimeError(f"{run.computed} of {study.samples} rows, {run.failed} failed")
    return wall


def main() -> None:
    from hypoid_mbs.studies.study_file import load_study

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=2048)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--study", default=str(ROOT / "scenarios" / "seed_study.toml"))
    a = ap.parse_args()
    study = dataclasses.replace(load_study(a.study), samples=a.variants)
    print(f"{a.variants} variants of {Path(a.study).name}, {study.speeds[2]} speeds each, "
          f"batches of {a.batch}; load average {os.getloadavg()[0]:.2f} on "
          f"{os.cpu_count()} cores")
    ratios = []
    for r in range(a.repeats):  # 1 and 2 workers interleaved: a load drift hits both
        one = timed_run(study, 1, a.batch)
        two = timed_run(study, 2, a.batch)
        ratios.append(one / two)
        print(f"repeat {r + 1}: 1 worker {a.variants / one:7.1f} /s, 2 workers "
              f"{a.variants / two:7.1f} /s, speed-up {one / two:.2f}x "
              f"(load {os.getloadavg()[0]:.2f})")
    print(f"speed-up 2 / 1 workers over {a.repeats} repeats: min {min(ratios):.2f}, median "
          f"{statistics.median(ratios):.2f}, max {max(ratios):.2f} (target >= {TARGET}x: "
          f"{'met' if statistics.median(ratios) >= TARGET else 'NOT met'} by the median)")


if __name__ == "__main__":
    main()
