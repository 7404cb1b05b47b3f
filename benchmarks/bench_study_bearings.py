"""Benchmark: a study with bearing factors, stacked against the per-variant path, in one run.

    python benchmarks/bench_study_bearings.py [--variants 512] [--single-variants 64]
                                              [--batch 64] [--study scenarios/seed_study.toml]

The example study (1000 speeds, 3 harmonics) with the outputs bearing_factor_pinion and
bearing_factor_gear added to its own. Each variant: its inputs set on the base scenario,
the Kv curve, its peak columns, min Fn and the two bearing factors (the largest
max_t |F_b| / |F_b_bar| on the study's speeds).

1. The per-variant path (``evaluate_variant``: ``dynamic_load_factor`` with bearing factors
   per variant, which is how a study with bearing factors ran before), on the first
   ``--single-variants``.
2. The stacked path (``evaluate_batch``: :func:`hypoid_mbs.studies.batch_kv.batch_kv` with
   ``bearings=True`` on stacks of ``--batch``), the same rows; and the same study without
   the bearing columns, for the cost the bearing factors add.

The rows of the variants both paths computed are compared (largest difference printed).
Rates per CPU second of this process are the per-core figures (they hold on a loaded
machine too); wall-clock rates beside them, with the load average before and after. BLAS
single-threaded, as in the Dask workers (set before numpy is imported).
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import dataclasses  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

from hypoid_mbs.studies.runner import default_batch_size  # noqa: E402
from hypoid_mbs.studies.sampling import design_values  # noqa: E402
from hypoid_mbs.studies.study_file import load_study  # noqa: E402
from hypoid_mbs.studies.variants import evaluate_batch, evaluate_variant  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
BEARINGS = ("bearing_factor_pinion", "bearing_factor_gear")


def with_outputs(study, names):
    """The study with these outputs instead of its own."""
    return dataclasses.replace(study, outputs=tuple(names))


def per_variant(study, values) -> tuple[list[dict], float, float]:
    """Rows, wall and CPU seconds of the per-variant loop."""
    t0, c0 = time.perf_counter(), time.process_time()
    rows = [evaluate_variant(study, i, v, 0) for i, v in enumerate(values)]
    return rows, time.perf_counter() - t0, time.process_time() - c0


def stacked(study, values, batch: int) -> tuple[list[dict], float, float]:
    """Rows, wall and CPU seconds of the stacked path in stacks of ``batch``."""
    t0, c0 = time.perf_counter(), time.process_time()
    rows = []
    for lo in range(0, len(values), batch):
        idx = list(range(lo, min(lo + batch, len(values))))
        rows += evaluate_batch(study, idx, values[idx], [0] * len(idx))
    return rows, time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variants", type=int, default=512)
    ap.add_argument("--single-variants", type=int, default=64)
    ap.add_argument("--study", default=str(ROOT / "scenarios" / "seed_study.toml"))
    ap.add_argument("--batch", type=int, default=None, help="default: the study command's")
    args = ap.parse_args()
    args.batch = args.batch or default_batch_size(args.variants)
    base = dataclasses.replace(load_study(args.study), samples=args.variants)
    study = with_outputs(base, tuple(n for n in base.outputs if n not in BEARINGS) + BEARINGS)
    plain = with_outputs(base, tuple(n for n in base.outputs if n not in BEARINGS))
    assert all(c in study.output_columns for c in BEARINGS)
    values = design_values(study)
    n, n_single = values.shape[0], min(args.single_variants, values.shape[0])
    load = os.getloadavg()
    per_variant(study, values[:4])  # warm-up: imports, geometry
    stacked(study, values[:args.batch], args.batch)
    single = per_variant(study, values[:n_single])
    stack = stacked(study, values, args.batch)
    stack_plain = stacked(plain, values, args.batch)
    load_end = os.getloadavg()

    bad = [r["variant"] for r in single[0] + stack[0] if r["status"] != "ok"]
    assert not bad, f"variants {bad} failed"
    diff = {c: max(abs(a[c] - b[c]) for a, b in zip(single[0], stack[0][:n_single],
                                                     strict=True))
            for c in BEARINGS + ("max_kv",)}

    def rate(t, count):
        return f"{count / t[2]:8.1f} /s CPU {count / t[1]:8.1f} /s wall"

    print(f"study with bearing factors: {n} variants stacked ({n_single} on the per-variant "
          f"path), {study.speeds[2]} speeds each, stacks of {args.batch}")
    print(f"load average {load[0]:.2f} at the start, {load_end[0]:.2f} at the end, on "
          f"{os.cpu_count()} cores")
    print(f"per-variant path, 1 core:            {rate(single, n_single)}")
    print(f"stacked, bearing factors, 1 core:    {rate(stack, n)}")
    print(f"stacked, no bearing factors, 1 core: {rate(stack_plain, n)}")
    speedup = (single[2] / n_single) / (stack[2] / n)
    print(f"stacked with bearing factors / per-variant path: {speedup:.1f} x (CPU; "
          f"{(single[1] / n_single) / (stack[1] / n):.1f} x wall; target >= 5 x); the "
          f"bearing factors cost {(stack[2] - stack_plain[2]) / stack_plain[2]:.0%} on top "
          "of the stacked Kv")
    print("largest |stacked - per-variant| over the shared rows: "
          + ", ".join(f"{c} {d:.1e}" for c, d in diff.items()))


if __name__ == "__main__":
    main()
