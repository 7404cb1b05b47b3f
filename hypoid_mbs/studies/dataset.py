"""The study's results as a Parquet dataset: ``logs/<study>/results.parquet/part-*.parquet``.

A directory of Parquet files is one dataset for pyarrow, pandas (``read_parquet(dir)``),
polars (``scan_parquet(dir + "/*.parquet")``) and DuckDB (``read_parquet('dir/*.parquet')``).
Each batch of variants is one part, encoded where the batch ran (:func:`encode_part`), written
to a temporary name and renamed when complete (:func:`write_part`), so an interrupted study
leaves only whole parts; a rerun reads the variant indices present and
skips them. One row per variant: study digest, variant index, seed, inputs (study-file
units), outputs, status, message and the project version.

Rows of another study definition (another digest) are not mixed in: such a dataset is moved
aside to ``results-<digest12>.parquet`` first.
"""

from __future__ import annotations

import functools
import os
from importlib.metadata import version
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from hypoid_mbs.studies.study_file import Study

DATASET = "results.parquet"


@functools.lru_cache(maxsize=1)
def project_version() -> str:
    """The installed package version (read once per process: ~5 ms a call)."""
    try:
        return version("hypoid_mbs")
    except Exception:  # not installed (a source checkout on PYTHONPATH)
        return "unknown"


def schema(study: Study) -> pa.Schema:
    fields = [pa.field("study_digest", pa.string()), pa.field("variant", pa.int64()),
              pa.field("seed", pa.int64())]
    fields += [pa.field(p.column, pa.float64()) for p in study.parameters]
    fields += [pa.field(c, pa.float64()) for c in study.output_columns]
    fields += [pa.field("status", pa.string()), pa.field("message", pa.string()),
               pa.field("version", pa.string())]
    return pa.schema(fields)


def rows_table(study: Study, rows: list[dict]) -> pa.Table:
    digest, ver = study.digest, project_version()
    rows = sorted(rows, key=lambda r: r["variant"])
    cols = {f.name: [] for f in schema(study)}
    for r in rows:
        for name in cols:
            cols[name].append(digest if name == "study_digest" else ver if name == "version"
                              else r[name])
    return pa.table(cols, schema=schema(study))


def dataset_path(study: Study, logs: Path) -> Path:
    return logs / study.name / DATASET


def read_results(path: str | Path) -> pa.Table:
    """All rows of a results dataset, sorted by variant."""
    path = Path(path)
    parts = sorted(path.glob("part-*.parquet")) if path.is_dir() else [path]
    if not parts:
        return pa.table({})
    table = pa.concat_tables([pq.read_table(p) for p in parts])
    return table.sort_by("variant")


def prepare(study: Study, logs: Path) -> tuple[Path, set[int], str | None]:
    """The dataset directory, the variants already present, and a note if an old dataset of
    another definition was moved aside."""
    path = dataset_path(study, logs)
    note = None
    if path.is_dir() and any(path.glob("part-*.parquet")):
        digests = set(read_results(path).column("study_digest").to_pylist())
        if digests != {study.digest}:
            old = next(iter(digests - {study.digest}))
            aside = path.with_name(f"results-{old[:12]}.parquet")
            os.replace(path, aside)
            note = f"the study definition changed: earlier results moved to {aside}"
    path.mkdir(parents=True, exist_ok=True)
    for stale in path.glob("*.partial"):
        stale.unlink()
    done = set()
    if any(path.glob("part-*.parquet")):
        done = set(read_results(path).column("variant").to_pylist())
    return path, done, note


def encode_part(table: pa.Table) -> bytes:
    """A batch's rows as the bytes of its Parquet part file. Encoded where the batch ran: the
    client then only writes bytes (the Parquet encoding was ~1.3 ms of its CPU per part, and
    the client shares the cores with the workers)."""
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return sink.getvalue().to_pybytes()


def write_part(path: Path, first: int, data: bytes) -> Path:
    """One batch's encoded part (:func:`encode_part`) as the file of its first variant
    (temporary name, renamed when complete)."""
    target = path / f"part-{first:09d}.parquet"
    tmp = target.with_name(target.name + f".{os.getpid()}.partial")
    tmp.write_bytes(data)
    os.replace(tmp, target)
    return target


def remove_if_empty(path: Path) -> None:
    """Remove the dataset directory (and the study's) if nothing was written to them."""
    for d in (path, path.parent):
        if d.is_dir() and not any(d.iterdir()):
            d.rmdir()
