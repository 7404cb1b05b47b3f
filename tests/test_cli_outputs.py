"""Results are never lost to an output: the report (or JSON) is complete before any file or
viewer is tried; a recording target that cannot take the recording is one line naming the
problem and what was still saved, a non-zero exit and no traceback; output names are unique
per scenario content and options; stale partial recordings of dead writers are removed.

Unreachable viewers are simulated on loopback ports only; malformed addresses are refused
without any connection (the socket is patched to fail the test if one is tried).
"""

from __future__ import annotations

import functools
import json
import os
import socket
import subprocess
import sys

import pytest
from click.testing import CliRunner

from hypoid_mbs.cli.main import main
from hypoid_mbs.outputs.recording.partials import remove_stale_partials
from hypoid_mbs.outputs.review import review

KV = ["kv", "seed", "--from", "1000", "--to", "3000", "--points", "30"]


def _one_line_error(res, code: int, *words: str) -> str:
    assert res.exit_code == code, res.output
    assert "Traceback" not in res.output and res.exception is None or \
        isinstance(res.exception, SystemExit)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_unwritable_record_dir_keeps_the_report(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a directory")
    res = CliRunner().invoke(main, [*KV, "--record-dir", str(blocker / "rec")])
    line = _one_line_error(res, 4, "--record-dir", "cannot be created", "still saved")
    assert "the report above" in line
    assert "max Kv" in res.stdout  # the whole report came out first


def test_json_is_complete_before_a_failing_recording(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    csv = tmp_path / "kv.csv"
    res = CliRunner().invoke(main, [*KV, "--json", "--csv", str(csv),
                                    "--record-dir", str(blocker / "rec")])
    assert res.exit_code == 4
    assert json.loads(res.stdout)["curve"]["kv"]  # stdout is the whole JSON document
    assert csv.is_file() and str(csv) in res.stderr.splitlines()[-1]  # named as saved


def test_spawn_without_display(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(sys, "platform", "linux")
    res = CliRunner().invoke(main, [*KV, "--spawn"])
    _one_line_error(res, 4, "--spawn", "display", "still saved")


def test_spawn_without_viewer_binary(monkeypatch):
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setenv("PATH", "")
    res = CliRunner().invoke(main, [*KV, "--spawn"])
    _one_line_error(res, 4, "--spawn", "`rerun`", "PATH")


def test_connect_to_a_port_nobody_listens_on(tmp_path):
    port = _free_port()
    res = CliRunner().invoke(main, [*KV, "--connect", f"127.0.0.1:{port}"])
    _one_line_error(res, 4, f"127.0.0.1:{port}", "no rerun viewer", "still saved")
    assert list(tmp_path.glob("**/*.rrd*")) == []


def test_connect_to_a_silent_port_that_is_no_viewer(tmp_path):
    """A loopback port that accepts and never answers: rerun alone would wait for ever when the
    recording is closed; the probe's HTTP/2 preface gets no SETTINGS frame back."""
    import threading

    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    accepted = []
    thread = threading.Thread(target=lambda: accepted.append(server.accept()), daemon=True)
    thread.start()
    try:
        port = server.getsockname()[1]
        res = CliRunner().invoke(main, [*KV, "--connect", f"127.0.0.1:{port}"])
        _one_line_error(res, 4, "not a rerun viewer", "still saved")
    finally:
        for conn, _ in accepted:
            conn.close()
        server.close()


@pytest.mark.parametrize("address", [
    "localhost:99999", "localhost:0", "rerun+http://256.1.1.1:9876/proxy", "rerun://garbage",
    "rerun+http://viewer:9876/other", "not a host:9876", "999.2.3.4:9876", "host:",
])
def test_malformed_connect_is_refused_without_connecting(address, monkeypatch):
    def no_connection(*args, **kwargs):
        raise AssertionError("a malformed address must not be contacted")

    monkeypatch.setattr(socket, "create_connection", no_connection)
    res = CliRunner().invoke(main, [*KV, "--connect", address])
    _one_line_error(res, 2, "--connect", address)
    assert res.stdout == ""  # refused before any work


@pytest.mark.parametrize(("address", "url"), [
    ("127.0.0.1:9876", "rerun+http://127.0.0.1:9876/proxy"),
    ("[::1]:9876", "rerun+http://[::1]:9876/proxy"),
    ("viewer.local:9000", "rerun+http://viewer.local:9000/proxy"),
    ("rerun+https://viewer.example.org:443/proxy", "rerun+https://viewer.example.org:443/proxy"),
    ("rerun://localhost:9876", "rerun://localhost:9876/proxy"),
])
def test_wellformed_addresses(address, url):
    from hypoid_mbs.outputs.recording.target import grpc_url

    assert grpc_url(address) == url


def _unstable_steady(monkeypatch, cli_module: str, name: str, **unstable):
    """Make the command's solver diverge physically: explicit RK4 above its stability limit
    (dt = 0.2 ms > 2.8 / omega_max of the 2981 Hz mesh mode), see test_multibody_failure."""
    import importlib

    from hypoid_mbs.solvers.multibody import integration, simulate

    # the up-front step check would refuse this step as an input error; bypass it so the
    # run's own divergence checks are what stops it (as in test_multibody_failure)
    monkeypatch.setattr(simulate, "check_user_time_step",
                        lambda dt, *args: integration.check_time_step(dt))
    module = importlib.import_module(cli_module)
    real = getattr(module, name)
    monkeypatch.setattr(module, name, functools.partial(
        lambda *a, **k: real(*a, **{**k, "integrator": "rk4", "time_step_s": 2e-4,
                                    **unstable})))


def test_solver_error_with_recording_on_is_one_line(monkeypatch, tmp_path):
    # the run fails before its first evaluated cycle: nothing to record, the solver's line
    _unstable_steady(monkeypatch, "hypoid_mbs.cli.multibody", "simulate_steady",
                     settle_time_s=0.05)
    res = CliRunner().invoke(main, ["steady", "seed", "--speed", "2000", "--cycles", "5",
                                    "--record-dir", str(tmp_path)])
    assert res.exit_code == 3 and "Traceback" not in res.output
    (line,) = res.stderr.strip().splitlines()  # the solver's line, as with --no-record
    assert line.startswith("solver error:") and "smaller time step" in line
    assert list(tmp_path.iterdir()) == []  # no half-written file either


def test_failed_sweep_is_recorded_marked_incomplete(monkeypatch, tmp_path):
    _unstable_steady(monkeypatch, "hypoid_mbs.cli.multibody", "simulate_runup", lead_in_s=0.0)
    res = CliRunner().invoke(main, ["runup", "seed", "--rpm-from", "1000", "--rpm-to", "1500",
                                    "--duration", "0.05", "--record-dir", str(tmp_path)])
    assert res.exit_code == 3 and "Traceback" not in res.output
    assert res.stderr.strip().splitlines()[-1].startswith("solver error:")
    (path,) = tmp_path.glob("*.rrd")
    assert "(incomplete run)" in res.stderr and str(path) in res.stderr
    assert review(path).complete is False


def test_two_scenarios_with_one_name_do_not_overwrite(tmp_path, seed):
    """A copy of the seed with another load but the same name: two recordings, and each
    header describes its own run (static mesh force F_n = T_L / lambda_g scales with the
    load, so the two must differ by the load ratio)."""
    torque = seed.load.load_torque
    toml = _seed_toml().replace(f"load_torque_nm = {torque:g}",
                                f"load_torque_nm = {2 * torque:g}")
    assert toml != _seed_toml()
    heavy = tmp_path / "heavy.toml"
    heavy.write_text(toml, encoding="utf-8")
    rec = tmp_path / "rec"
    for scenario in ("seed", str(heavy)):
        res = CliRunner().invoke(main, ["kv", scenario, "--points", "30", "--record-dir",
                                        str(rec)])
        assert res.exit_code == 0, res.output
    files = sorted(rec.glob("seed-kv-*.rrd"))
    assert len(files) == 2
    forces = sorted(review(f).static_mesh_force_n for f in files)
    assert forces[1] / forces[0] == pytest.approx(2.0, rel=1e-9)
    # the header names its own run: the scenario file, the options and the digest in the name
    for f in files:
        (note,) = [n for n in review(f).notes if n.startswith("run ")]
        digest = f.stem.rsplit("-", 1)[1]
        assert note.startswith(f"run {digest}: hypoid-mbs kv ") and "points = 30" in note
        # in words only what was set: a default beside an option replacing it would mislead
        assert note.endswith("(points = 30; other options at their defaults)")
        heavy_run = review(f).static_mesh_force_n == forces[1]
        assert (str(heavy) in note) == heavy_run and ("builtin:seed" in note) != heavy_run


def test_result_changing_options_give_other_names(tmp_path):
    rec = tmp_path / "rec"
    names = set()
    for points in ("30", "40", "30"):
        res = CliRunner().invoke(main, [*KV[:-1], points, "--record-dir", str(rec)])
        assert res.exit_code == 0, res.output
        names |= {p.name for p in rec.glob("*.rrd")}
    assert len(names) == 2  # the same run twice: the same name (reproducible)


def _seed_toml() -> str:
    from importlib import resources

    return resources.files("hypoid_mbs.parameters").joinpath("builtin", "seed.toml") \
        .read_text(encoding="utf-8")


def test_stale_partials_of_dead_writers_are_removed(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()  # its pid is now free (not reused this quickly on Linux)
    alive = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(30)"])
    try:
        stale = tmp_path / f"seed-kv-x.rrd.{dead.pid}.partial"
        running = tmp_path / f"seed-kv-y.rrd.{alive.pid}.partial"
        mine = tmp_path / f"seed-kv-z.rrd.{os.getpid()}.partial"
        other = tmp_path / "notes.partial"
        for p in (stale, running, mine, other):
            p.write_bytes(b"RRF2")
        assert remove_stale_partials(tmp_path) == [stale]
        assert not stale.exists() and running.exists() and mine.exists() and other.exists()
        # and at the next write in that directory through the command line
        stale.write_bytes(b"RRF2")
        res = CliRunner().invoke(main, [*KV, "--record-dir", str(tmp_path)])
        assert res.exit_code == 0, res.output
        assert not stale.exists() and running.exists()
    finally:
        alive.kill()
        alive.wait()


def test_unwritable_figure_keeps_the_report_and_the_table(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    csv = tmp_path / "kv.csv"
    res = CliRunner().invoke(main, [*KV, "--csv", str(csv), "--plot", str(blocker / "kv.png"),
                                    "--no-record"])
    line = _one_line_error(res, 4, "kv.png not written", "still saved")
    assert f"the report above, {csv}" in line and csv.is_file()


def test_main_job_report_and_files_stand_when_its_recording_fails(tmp_path, monkeypatch):
    from hypoid_mbs.cli import recordings

    monkeypatch.setattr(recordings, "MAIN_JOB_RUNUP",
                        {"rpm_from": 2000.0, "rpm_to": 3000.0, "duration_s": 0.02,
                         "lead_in_s": 0.005})
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    res = CliRunner().invoke(main, ["run", "seed", "--record-dir", str(blocker / "rec")])
    line = _one_line_error(res, 4, "--record-dir", "still saved: the report above")
    assert "Run-up (Exudyn) against the analytic steady Kv" in res.stdout
    pngs = list((tmp_path / "logs").glob("seed-*-kv.png"))
    assert len(pngs) == 1 and str(pngs[0]) in line


def _fake_viewer(folder, body: str) -> None:
    """A ``rerun`` executable on PATH that stands in for the viewer (no display here)."""
    exe = folder / "rerun"
    exe.write_text(f"#!{sys.executable}\n{body}\n", encoding="utf-8")
    exe.chmod(0o755)


def test_spawn_fails_fast_when_the_viewer_dies(tmp_path, monkeypatch):
    _fake_viewer(tmp_path, "import sys\nsys.exit('Error: Failed to open connection to X server')")
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setenv("PATH", str(tmp_path))
    from hypoid_mbs.outputs.recording import viewer

    monkeypatch.setattr(viewer, "PORT", _free_port())
    res = CliRunner().invoke(main, [*KV, "--spawn"])
    _one_line_error(res, 4, "the rerun viewer stopped at start", "X server", "still saved")


def test_spawn_streams_to_the_started_viewer(tmp_path, monkeypatch):
    """The stand-in viewer is rerun's own gRPC server (what a viewer listens with) on the
    port it is given; the run connects and flushes to it, and writes no file."""
    port = _free_port()
    pid_file = tmp_path / "viewer.pid"
    _fake_viewer(tmp_path, "\n".join([
        "import os, sys, time", "import rerun as rr",
        f"open({str(pid_file)!r}, 'w').write(str(os.getpid()))",
        "rec = rr.RecordingStream('viewer_stand_in', recording_id='v', send_properties=False)",
        "rec.serve_grpc(grpc_port=int(sys.argv[sys.argv.index('--port') + 1]))",
        "time.sleep(60)"]))
    monkeypatch.setenv("DISPLAY", ":0")
    monkeypatch.setenv("PATH", f"{tmp_path}{os.pathsep}{os.environ['PATH']}")
    from hypoid_mbs.outputs.recording import viewer

    monkeypatch.setattr(viewer, "PORT", port)
    try:
        res = CliRunner().invoke(main, [*KV, "--spawn", "--record-dir", str(tmp_path / "r")])
        assert res.exit_code == 0, res.output
        assert "recording: streamed to a spawned viewer" in res.stdout
        assert not (tmp_path / "r").exists() or not list((tmp_path / "r").iterdir())
    finally:
        if pid_file.exists():
            os.kill(int(pid_file.read_text()), 9)
