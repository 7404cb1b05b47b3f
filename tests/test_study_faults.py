"""Studies that survive faults, each fault dealt by a signal or by the file system, not by an
exception raised in the test (issue 23 item 5), and the ``hypoid-mbs worker`` and
``hypoid-mbs scheduler`` commands they run on (item 6).

A loopback cluster as a user would run one: ``hypoid-mbs scheduler`` and two ``hypoid-mbs
worker ADDRESS --nworkers 1`` processes (so a single worker process can be killed). The study
runs as ``hypoid-mbs study FILE --scheduler ADDRESS`` in a child process. The reference for every
fault is an uninterrupted serial run of the same study in this process: rows equal row for
row, to the bit (a variant's values and seed depend only on the study and its index, and the
batches are fixed index ranges, so every variant is solved in the same company).

Quick sizes (256 variants of 40 speeds, 32 batches): the faults are dealt after a quarter of
the parts are on disk, while the run still has three quarters to go.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas.testing as pdt
import pytest

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.studies.dataset import read_results
from hypoid_mbs.studies.lock import LOCK, study_lock
from hypoid_mbs.studies.runner import run_study
from hypoid_mbs.studies.study_file import load_study

REPO = Path(__file__).resolve().parents[1]
BATCH = 8
STUDY = """
name = "faults"
base_scenario = "seed"
[design]
method = "monte_carlo"
samples = 256
seed = 3
[solver]
name = "analytic"
from_rpm = 500.0
to_rpm = 9000.0
points = 40
[outputs]
names = ["max_kv", "speed_of_max_kv_rpm"]
peaks = 1
[[parameters]]
key = "stiffness.mean_mesh_stiffness_n_per_m"
distribution = "uniform"
low = 2.0e8
high = 3.0e8
[[parameters]]
key = "mass.gear_mass_kg"
distribution = "uniform"
low = 12.0
high = 18.0
"""
VARIANTS = 256
PARTS = VARIANTS // BATCH


def _env(logs: Path | None = None) -> dict:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    if logs is not None:
        env["HYPOID_MBS_LOGS"] = str(logs)
    return env


def _stop(proc: subprocess.Popen) -> None:
    """End a process this test started (its own session): SIGTERM, then SIGKILL."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(10)


@pytest.fixture(scope="module")
def study_file(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("study") / "faults.toml"
    path.write_text(STUDY)
    return path


@pytest.fixture(scope="module")
def reference(study_file, tmp_path_factory):
    """The uninterrupted serial run's rows."""
    run = run_study(load_study(study_file), tmp_path_factory.mktemp("serial"),
                    scheduler="serial", batch_size=BATCH)
    return read_results(run.path).to_pandas()


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """``hypoid-mbs scheduler`` on 127.0.0.1 and two ``hypoid-mbs worker`` commands of one
    process each."""
    from dask.distributed import Client

    d = tmp_path_factory.mktemp("cluster")
    info = d / "scheduler.json"
    procs = [subprocess.Popen(
        [sys.executable, "-m", "hypoid_mbs.cli.main", "scheduler", "--host", "127.0.0.1",
         "--port", "0", "--scheduler-file", str(info)],
        env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
        start_new_session=True)]
    try:
        deadline = time.monotonic() + 60
        while not info.is_file() or not info.read_text().strip():
            assert time.monotonic() < deadline, "the scheduler did not start"
            time.sleep(0.1)
        address = json.loads(info.read_text())["address"]
        for _ in range(2):
            procs.append(subprocess.Popen(
                [sys.executable, "-m", "hypoid_mbs.cli.main", "worker", address,
                 "--nworkers", "1"], env=_env(), stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL, start_new_session=True))
        client = Client(address, timeout=30)
        client.wait_for_workers(2, timeout=90)
        yield address, client
        client.close()
    finally:
        for p in reversed(procs):
            _stop(p)


def _start(study_file: Path, address: str, logs: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "hypoid_mbs.cli.main", "study", str(study_file),
         "--scheduler", address, "--batch-size", str(BATCH)],
        env=_env(logs), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)


def _parts(logs: Path) -> int:
    return len(list((logs / "faults" / "results.parquet").glob("part-*.parquet")))


def _when_parts(proc: subprocess.Popen, logs: Path, n: int) -> None:
    """Wait until n parts are on disk while proc still runs (else the fault came too late)."""
    deadline = time.monotonic() + 120
    while _parts(logs) < n:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline
        time.sleep(0.01)
    assert proc.poll() is None and _parts(logs) < PARTS  # the run is halfway, not done


def _finish(proc: subprocess.Popen) -> tuple[int, str, str]:
    out, err = proc.communicate(timeout=180)
    return proc.returncode, out, err


def _rows(logs: Path):
    return read_results(logs / "faults" / "results.parquet").to_pandas()


def test_worker_command_sets_up_the_solver_environment(cluster, study_file, reference,
                                                       tmp_path):
    """Item 6: ``hypoid-mbs worker`` processes carry the local cluster's environment (no
    MALLOC_TRIM_THRESHOLD_, one BLAS thread, no profiler, the clocked housekeeping slowed, as
    on ``hypoid-mbs scheduler``) and run a study to the rows of the serial run (which the
    LocalCluster's equal: tests/test_studies.py)."""
    address, client = cluster
    seen = client.run(lambda: (os.environ.get("MALLOC_TRIM_THRESHOLD_"),
                               os.environ.get("OPENBLAS_NUM_THREADS"),
                               os.environ.get("OMP_NUM_THREADS")))
    assert len(seen) == 2 and set(seen.values()) == {(None, "1", "1")}
    import dask
    assert set(client.run(lambda: dask.config.get("distributed.worker.profile.enabled"))
               .values()) == {False}
    assert all(w["nthreads"] == 1 for w in client.scheduler_info()["workers"].values())
    # Dask's clocked housekeeping runs slower than its defaults in the live processes (the
    # nannies' too: the worker processes get their config from them), the scheduler's
    # event-loop tick as well (hypoid-mbs scheduler)
    from dask.utils import parse_timedelta

    from hypoid_mbs.studies.runner import HOUSEKEEPING

    def ms(key: str) -> float:
        return 1000 * parse_timedelta(HOUSEKEEPING[key])

    tick, monitor = "distributed.admin.tick.interval", "distributed.admin.system-monitor.interval"
    memory = "distributed.worker.memory.monitor-interval"
    defaults = {k: 1000 * parse_timedelta(dask.config.get(k)) for k in (tick, monitor, memory)}
    assert all(ms(k) > defaults[k] for k in defaults)  # this test process: Dask's defaults
    clocks = client.run(lambda dask_worker: {
        name: pc.callback_time for name, pc in dask_worker.periodic_callbacks.items()})
    assert all((c["tick"], c["monitor"], c["memory_monitor"]) == (ms(tick), ms(monitor),
                                                                  ms(memory))
               for c in clocks.values()), clocks
    assert client.run_on_scheduler(
        lambda dask_scheduler: dask_scheduler.periodic_callbacks["tick"].callback_time) == ms(tick)
    code, out, err = _finish(_start(study_file, address, tmp_path))
    assert code == 0, err
    pdt.assert_frame_equal(_rows(tmp_path), reference, check_exact=True)


def test_a_killed_worker_loses_nothing(cluster, study_file, reference, tmp_path):
    """A worker process SIGKILLed halfway: Dask runs its batches again (its nanny restarts
    it); the study completes with the serial rows and says how many batches were retried."""
    address, client = cluster
    proc = _start(study_file, address, tmp_path)
    _when_parts(proc, tmp_path, PARTS // 4)
    victim = next(iter(client.run(os.getpid).values()))  # a worker process, not its nanny
    os.kill(victim, signal.SIGKILL)
    code, out, err = _finish(proc)
    assert code == 0, err
    pdt.assert_frame_equal(_rows(tmp_path), reference, check_exact=True)
    # a worker with work queued was lost: at least the batch it was solving ran again
    retried = [line for line in out.splitlines() if "run again after a worker was lost" in line]
    assert len(retried) == 1 and int(retried[0].split()[0]) >= 1, out
    print(retried[0])
    client.wait_for_workers(2, timeout=60)  # the nanny's restarted worker, for the next test


def test_a_killed_client_resumes_to_the_same_rows(cluster, study_file, reference, tmp_path):
    """The study command SIGKILLed halfway: whole parts only on disk, its lock left with its
    dead pid; the rerun takes the lock over and ends with the serial rows, no duplicate, no
    hole (assert_frame_equal compares the variant column too)."""
    address, _ = cluster
    proc = _start(study_file, address, tmp_path)
    _when_parts(proc, tmp_path, PARTS // 4)
    os.kill(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    saved = _rows(tmp_path)
    assert 0 < len(saved) < VARIANTS and saved["variant"].is_unique
    assert json.loads((tmp_path / "faults" / LOCK).read_text())["pid"] == proc.pid
    code, out, err = _finish(_start(study_file, address, tmp_path))
    assert code == 0, err
    assert f"{len(saved)} already present, {VARIANTS - len(saved)} computed" in out
    pdt.assert_frame_equal(_rows(tmp_path), reference, check_exact=True)


def test_a_second_study_on_the_directory_is_refused(cluster, study_file, reference, tmp_path):
    """While a study runs, a second run on its directory is refused in one line naming it
    (in this process against the running child; and the CLI, exit 2, against a lock held
    here), and the first ends with the serial rows: nothing interleaved."""
    address, _ = cluster
    study = load_study(study_file)
    proc = _start(study_file, address, tmp_path)
    _when_parts(proc, tmp_path, 2)
    with pytest.raises(HypoidInputError) as err:
        run_study(study, tmp_path, scheduler="serial", batch_size=BATCH)
    text = str(err.value)
    assert "\n" not in text and "study 'faults'" in text and f"pid {proc.pid}" in text
    code, out, stderr = _finish(proc)
    assert code == 0, stderr
    pdt.assert_frame_equal(_rows(tmp_path), reference, check_exact=True)

    other = tmp_path / "other"
    with study_lock(other / "faults", "faults", str(study_file)):
        res = subprocess.run([sys.executable, "-m", "hypoid_mbs.cli.main", "study",
                              str(study_file), "--scheduler", "serial"], env=_env(other),
                             capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and res.stderr.count("\n") == 1, res.stderr
    assert f"study 'faults' ({study_file}) is running there: pid {os.getpid()}" in res.stderr
    assert not (other / "faults" / "results.parquet").exists()


def _make_unwritable(d: Path):
    """Make directory d refuse new files; returns the undo. chmod does not bind root, so as
    root the immutable attribute is used."""
    if os.geteuid() != 0:
        mode = d.stat().st_mode
        d.chmod(0o500)
        return lambda: d.chmod(mode)
    subprocess.run(["chattr", "+i", str(d)], check=True)
    return lambda: subprocess.run(["chattr", "-i", str(d)], check=True)


def test_an_unwritable_directory_stops_the_study_and_a_rerun_resumes(cluster, study_file,
                                                                      reference, tmp_path):
    """The results directory refuses writes halfway: the study stops with exit 4 and one
    line saying how many rows are saved (the number on disk), and once writable again a
    rerun computes the rest to the serial rows."""
    address, _ = cluster
    proc = _start(study_file, address, tmp_path)
    _when_parts(proc, tmp_path, PARTS // 4)
    undo = _make_unwritable(tmp_path / "faults" / "results.parquet")
    try:
        code, out, err = _finish(proc)
    finally:
        undo()
    last = err.strip().splitlines()[-1]
    saved = len(_rows(tmp_path))
    assert code == 4, err
    assert last.startswith("output error:") and f"{saved} of {VARIANTS} rows are saved" in last
    code, out, err = _finish(_start(study_file, address, tmp_path))
    assert code == 0, err
    assert f"{saved} already present" in out
    pdt.assert_frame_equal(_rows(tmp_path), reference, check_exact=True)
