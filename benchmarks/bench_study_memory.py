"""Benchmark: a large study's client memory stays flat (rows streamed to Parquet batch by batch).

    python benchmarks/bench_study_memory.py [--small 10000] [--large 100000] [--workers 2]
                                            [--points 200] [--batch N]

Each size runs in its own child process (so each peak is its own): the seed study file's
parameters with ``samples`` set to the size and ``points`` speeds, on a LocalCluster of
``--workers`` single-threaded workers. The runner keeps a window of batches in flight
(``runner.IN_FLIGHT_PER_THREAD`` per worker thread) and writes each arrived batch as one
Parquet part, so the client holds a bounded number of tasks and tables whatever the size.
Batches of the study command's default size (the study's variants / 16, within 64..256: 256
for both sizes here) unless ``--batch`` is given. Reported: the client's peak RSS
(``ru_maxrss``) for both sizes, their ratio, and the rates. The client's peak includes the
imports and the LocalCluster's scheduler (same in both); a flat client is a ratio near 1,
where holding every result would grow with the rows.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def child(size: int, workers: int, points: int, batch: int | None) -> None:
    import resource
    import tomllib

    from hypoid_mbs.studies.runner import run_study
    from hypoid_mbs.studies.study_file import study_from_dict

    raw = tomllib.loads((ROOT / "scenarios" / "seed_study.toml").read_text())
    raw["design"]["samples"] = size
    raw["design"]["method"] = "monte_carlo"
    raw["solver"]["points"] = points
    study = study_from_dict(raw, str(ROOT / "scenarios" / "seed_study.toml"), ROOT / "scenarios")
    rss: list[float] = []

    def on_batch(progress) -> None:
        rss.append(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)

    with tempfile.TemporaryDirectory() as logs:
        t = time.perf_counter()
        run = run_study(study, logs, workers=workers, batch_size=batch, on_batch=on_batch)
        wall = time.perf_counter() - t
    quarter = rss[len(rss) // 4] if rss else float("nan")
    print(json.dumps({"size": size, "rows": run.computed, "wall_s": wall,
                      "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
                      "rss_at_quarter_mib": quarter}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--small", type=int, default=10_000)
    ap.add_argument("--large", type=int, default=100_000)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--points", type=int, default=200)
    ap.add_argument("--batch", type=int, default=0, help="0: the study command's default")
    ap.add_argument("--child", type=int, default=None, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.child is not None:
        child(a.child, a.workers, a.points, a.batch or None)
        return
    print(f"load average before: {os.getloadavg()}")
    results = []
    for size in (a.small, a.large):
        out = subprocess.run([sys.executable, __file__, "--child", str(size), "--workers",
                              str(a.workers), "--points", str(a.points), "--batch",
                              str(a.batch)], capture_output=True, text=True, check=True,
                             env={**os.environ, "PYTHONPATH": str(ROOT)})
        r = json.loads(out.stdout.strip().splitlines()[-1])
        results.append(r)
        print(f"{r['size']:>7} variants: {r['rows']} rows in {r['wall_s']:.1f} s "
              f"({r['rows'] / r['wall_s']:.0f}/s), client peak RSS {r['peak_rss_mib']:.0f} MiB "
              f"(at a quarter of the run {r['rss_at_quarter_mib']:.0f} MiB)")
    small, large = results
    print(f"peak RSS large / small: {large['peak_rss_mib'] / small['peak_rss_mib']:.3f} for "
          f"{large['size'] / small['size']:.0f}x the rows")
    print(f"load average after: {os.getloadavg()}")


if __name__ == "__main__":
    main()
