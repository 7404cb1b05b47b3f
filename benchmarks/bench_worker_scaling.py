"""Benchmark: a study on an external cluster started as a user starts one, 1 worker against 2.

    PYTHONPATH=. python benchmarks/bench_worker_scaling.py [--variants 8192] [--repeats 5]
                                             [--batch N] [--study scenarios/seed_study.toml]

Per repeat and per worker count, a fresh ``hypoid-mbs scheduler`` on 127.0.0.1 and the
README's ``hypoid-mbs worker ADDRESS --nworkers N`` (one single-threaded worker process per
core, one BLAS thread, no glibc trim threshold, Dask's clocked housekeeping slowed); the study
runs from this process with ``--scheduler ADDRESS`` and the default batch size (8192 variants
of 1000 speeds: 32 batches of 256, 16 per worker, ~15 s for one worker), timed after a
warm-up batch per worker (imports and the gear set's geometry are not the steady rate; the
clusters' start-up is not timed). The 1- and 2-worker runs alternate (1, 2, then 2, 1, ...),
so a drift of the machine's speed hits both.

Reported per run: variants per second, and the CPU each process spent per variant (this
client; the scheduler; the nannies, i.e. the ``hypoid-mbs worker`` process; the workers) with
the workers' CPU seconds per wall second. The CPU figures are what the cluster's own
processes cost and hold on a loaded machine too; the wall-clock speed-up does not (this VM's
CPU speed moved up to 1.7x between consecutive runs, and other load takes cores). Then the
spread over the repeats (min, median, max) of the speed-up 2 / 1 workers against the target
>= 1.8x, and of the CPU seconds per second the two workers got against the one: the speed-up
at the same CPU speed, which the wall-clock ratio measures only when the machine's speed held
still (on 2 cores the client, the scheduler and the nannies share the cores with the two
workers, so 2x is not reachable).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 1.8
PROCESSES = ("client", "scheduler", "nannies", "workers")


def _env() -> dict:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    env.pop("MALLOC_TRIM_THRESHOLD_", None)
    return env


def _cli(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "hypoid_mbs.cli.main", *args], env=_env(),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def _cluster(workers: int, d: Path) -> tuple[str, list[subprocess.Popen]]:
    """``hypoid-mbs scheduler`` and ``hypoid-mbs worker`` with ``workers`` processes, ready."""
    from dask.distributed import Client

    info = d / "scheduler.json"
    procs = [_cli("scheduler", "--host", "127.0.0.1", "--port", "0", "--scheduler-file",
                  str(info))]
    deadline = time.monotonic() + 60
    while not info.exists() or not info.read_text().strip():
        if time.monotonic() > deadline:
            _stop(procs)
            raise RuntimeError("the scheduler did not start within 60 s")
        time.sleep(0.1)
    address = json.loads(info.read_text())["address"]
    procs.append(_cli("worker", address, "--nworkers", str(workers)))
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


def _cpu(procs: list[subprocess.Popen]) -> dict[str, float]:
    """CPU seconds (user + system) so far of this process and of the cluster's processes:
    the scheduler, the ``hypoid-mbs worker`` process (its nannies) and its children (the
    workers). psutil comes with Dask distributed."""
    import psutil

    def used(p) -> float:
        t = p.cpu_times()
        return t.user + t.system

    own = resource.getrusage(resource.RUSAGE_SELF)
    nannies = psutil.Process(procs[1].pid)
    return {"client": own.ru_utime + own.ru_stime,
            "scheduler": used(psutil.Process(procs[0].pid)), "nannies": used(nannies),
            "workers": sum(used(c) for c in nannies.children(recursive=True))}


@dataclasses.dataclass(frozen=True)
class Run:
    workers: int
    wall_s: float
    cpu_us: dict[str, float]  # CPU per variant of each process kind
    worker_cores: float  # the workers' CPU seconds per wall second


def timed_run(study, workers: int, batch: int) -> Run:
    from hypoid_mbs.studies.runner import run_study

    with tempfile.TemporaryDirectory() as tmp:
        address, procs = _cluster(workers, Path(tmp))
        try:
            warm = dataclasses.replace(study, samples=batch * workers)
            run_study(warm, Path(tmp) / "warm", scheduler=address, batch_size=batch)
            c0 = _cpu(procs)
            t = time.perf_counter()
            run = run_study(study, Path(tmp) / "run", scheduler=address, batch_size=batch)
            wall = time.perf_counter() - t
            c1 = _cpu(procs)
        finally:
            _stop(procs)
    if run.computed != study.samples or run.failed:
        raise RuntimeError(f"{run.computed} of {study.samples} rows, {run.failed} failed")
    n = study.samples
    return Run(workers, wall, {k: 1e6 * (c1[k] - c0[k]) / n for k in PROCESSES},
               (c1["workers"] - c0["workers"]) / wall)


def _line(r: Run, variants: int) -> str:
    cpu = ", ".join(f"{k} {r.cpu_us[k]:4.0f}" for k in PROCESSES)
    return (f"{r.workers} worker{'s' if r.workers > 1 else ' '}: {variants / r.wall_s:6.1f} /s; "
            f"CPU us per variant: {cpu}; workers {r.worker_cores:.2f} CPU s per s")


def main() -> None:
    from hypoid_mbs.studies.runner import default_batch_size
    from hypoid_mbs.studies.study_file import load_study

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=8192)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--batch", type=int, default=None,
                    help="variants per task (default: the study command's)")
    ap.add_argument("--study", default=str(ROOT / "scenarios" / "seed_study.toml"))
    a = ap.parse_args()
    study = dataclasses.replace(load_study(a.study), samples=a.variants)
    batch = a.batch or default_batch_size(a.variants)
    print(f"{a.variants} variants of {Path(a.study).name}, {study.speeds[2]} speeds each, "
          f"batches of {batch}; load average {os.getloadavg()[0]:.2f} on "
          f"{os.cpu_count()} cores")
    ratios, cores, runs = [], [], []
    for r in range(a.repeats):
        order = (1, 2) if r % 2 == 0 else (2, 1)
        pair = {w: timed_run(study, w, batch) for w in order}
        runs += pair.values()
        ratios.append(pair[1].wall_s / pair[2].wall_s)
        cores.append(pair[2].worker_cores / pair[1].worker_cores)
        print(f"repeat {r + 1}: speed-up {ratios[-1]:.2f}x, worker CPU s per s 2 / 1 "
              f"{cores[-1]:.2f} (load {os.getloadavg()[0]:.2f})")
        for w in (1, 2):
            print("  " + _line(pair[w], a.variants))
    for w in (1, 2):
        mine = [x for x in runs if x.workers == w]
        med = {k: statistics.median(x.cpu_us[k] for x in mine) for k in PROCESSES}
        print(f"median CPU us per variant, {w} worker{'s' if w > 1 else ' '}: "
              + ", ".join(f"{k} {med[k]:.0f}" for k in PROCESSES))
    def spread(x: list[float]) -> str:
        return f"min {min(x):.2f}, median {statistics.median(x):.2f}, max {max(x):.2f}"

    print(f"over {a.repeats} repeats: speed-up 2 / 1 workers {spread(ratios)} (target >= "
          f"{TARGET}x: {'met' if statistics.median(ratios) >= TARGET else 'NOT met'} by the "
          f"median); worker CPU s per s 2 / 1 (the speed-up at equal CPU speed) {spread(cores)}"
          f"; load average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
