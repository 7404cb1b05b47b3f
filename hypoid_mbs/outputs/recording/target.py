"""Where a run's recording goes, its file name and id, and the CLI options that choose them.

Kept apart from the writers (which import rerun) so that the command line can offer the
options and name the file without loading the recorder.
"""

from __future__ import annotations

import dataclasses
import functools
import re
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import click

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.outputs.paths import logs_directory
from hypoid_mbs.outputs.recording.summary import RunSummary

# Fixed namespace: the same scenario, command and detail always give the same recording id.
NAMESPACE = uuid.UUID("6f1d2c1e-8a53-4c57-9d1e-3c2b0d5a7e41")


@dataclass(frozen=True)
class RecordingTarget:
    """Where a run's recording goes: a file under ``directory`` (default), a spawned viewer,
    a running viewer at ``address`` (``connect``), or nowhere (``none``)."""

    kind: str = "file"  # file | spawn | connect | none
    address: str | None = None
    directory: Path | None = None  # None: logs_directory() when the file is written
    # digest of the run (hypoid_mbs.outputs.naming) appended to the file name; the command
    # line always sets it, so runs of other content or options never overwrite each other
    tag: str | None = None
    # the run in words (command, scenario, options, digest) for the recording's header
    run: str | None = None

    @classmethod
    def from_options(cls, no_record: bool = False, spawn: bool = False,
                     connect: str | None = None,
                     directory: str | Path | None = None) -> RecordingTarget:
        chosen = [name for name, on in (("--no-record", no_record), ("--spawn", spawn),
                                        ("--connect", connect is not None)) if on]
        if len(chosen) > 1:
            raise HypoidInputError("recording options", " ".join(chosen),
                                   "at most one of --no-record, --spawn, --connect ADDR")
        folder = None if directory is None else Path(directory)
        if no_record:
            return cls("none", None, folder)
        if spawn:
            return cls("spawn", None, folder)
        if connect is not None:
            return cls("connect", grpc_url(connect), folder)
        return cls("file", None, folder)

    @property
    def enabled(self) -> bool:
        return self.kind != "none"


def grpc_url(address: str) -> str:
    """A viewer address as rerun's ``connect_grpc`` wants it: ``HOST:PORT`` becomes
    ``rerun+http://HOST:PORT/proxy``; a full ``rerun[+http[s]]://HOST:PORT/proxy`` URL is kept.
    Checked here without connecting: a host name or IP address, a port 1-65535."""
    address = address.strip()
    allowed = ("HOST:PORT (port 1-65535) or rerun+http://HOST:PORT/proxy, the address of a "
               "running rerun viewer")
    url = re.fullmatch(r"(rerun(?:\+https?)?)://(.*?)(/proxy)?/?", address)
    hostport = url.group(2) if url else address
    m = re.fullmatch(r"(\[[0-9A-Fa-f:.]+\]|[^:/\[\]]+):(\d{1,5})", hostport)
    if m is None or not _valid_host(m.group(1)) or not 1 <= int(m.group(2)) <= 65535:
        raise HypoidInputError("--connect", address, allowed)
    if url:
        return f"{url.group(1)}://{hostport}/proxy"
    return f"rerun+http://{hostport}/proxy"


def _valid_host(host: str) -> bool:
    """An IP address (IPv6 in brackets) or a DNS host name; a dotted number that is no IPv4
    address (``256.1.1.1``) is neither."""
    import ipaddress

    try:
        ipaddress.ip_address(host[1:-1] if host.startswith("[") else host)
        return True
    except ValueError:
        pass
    labels = host.rstrip(".").split(".")
    return (len(host) <= 253 and not labels[-1].isdigit()
            and all(re.fullmatch(r"[A-Za-z0-9_]([A-Za-z0-9_\-]{0,61}[A-Za-z0-9_])?", p)
                    for p in labels))


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.+\-]+", "_", str(text)).strip("_") or "run"


def recording_name(scenario_name: str, command: str, detail: str,
                   tag: str | None = None) -> str:
    """``<scenario>-<command>-<detail>[-<tag>]``, safe as a file name."""
    parts = (scenario_name, command, detail) + ((tag,) if tag else ())
    return "-".join(_slug(p) for p in parts)


def recording_path(scenario_name: str, command: str, detail: str,
                   directory: str | Path | None = None, tag: str | None = None) -> Path:
    folder = logs_directory() if directory is None else Path(directory)
    return folder / f"{recording_name(scenario_name, command, detail, tag)}.rrd"


def recording_id(scenario_name: str, command: str, detail: str, tag: str | None = None) -> str:
    """Deterministic: the same run always gets the same id (a reproducible file)."""
    return str(uuid.uuid5(NAMESPACE, recording_name(scenario_name, command, detail, tag)))


def speed_detail(*speeds_rpm: float, suffix: str = "") -> str:
    """File-name detail from speeds: ``3000rpm``, ``1000-8000rpm`` (+ ``-1s`` suffix)."""
    body = "-".join(f"{s:g}" for s in speeds_rpm) + "rpm"
    return body + (f"-{suffix}" if suffix else "")


# --------------------------------------------------------------------------- CLI options
def recording_options(fn: Callable) -> Callable:
    """Click decorator: adds ``--no-record``, ``--spawn``, ``--connect ADDR`` and
    ``--record-dir`` and hands the command one ``recording: RecordingTarget`` argument.
    Put it between ``@main.command()`` / ``@click.command()`` and the function."""

    @functools.wraps(fn)
    def wrapper(*args, no_record: bool, spawn: bool, connect: str | None,
                record_dir: str | None,
                **kwargs):
        target = RecordingTarget.from_options(no_record, spawn, connect, record_dir)
        if "scenario" in kwargs:
            target = dataclasses.replace(target, **_run_tag(fn.__name__, kwargs))
        return fn(*args, recording=target, **kwargs)

    options = [
        click.option("--no-record", is_flag=True, help="Write no rerun recording."),
        click.option("--spawn", is_flag=True,
                     help="Stream the recording to a newly spawned rerun viewer (no file)."),
        click.option("--connect", metavar="ADDR", default=None,
                     help="Stream the recording to a running viewer at HOST:PORT or "
                          "rerun+http://HOST:PORT/proxy (no file)."),
        click.option("--record-dir", default=None, type=click.Path(file_okay=False),
                     help="Directory of the .rrd recordings [default: logs, or "
                          "$HYPOID_MBS_LOGS]."),
    ]
    for opt in reversed(options):
        wrapper = opt(wrapper)
    return wrapper


def _given(ctx, name: str) -> bool:
    """Whether option ``name`` was set by the user (command line or environment), not left at
    its default; outside a click context (a direct call) every option counts as given."""
    from click.core import ParameterSource

    if ctx is None:
        return True
    return ctx.get_parameter_source(name) not in (ParameterSource.DEFAULT,
                                                  ParameterSource.DEFAULT_MAP, None)


# options that only choose where results go, not what they are
OUTPUT_ONLY = frozenset({"json_out", "as_json", "csv_file", "csv_path", "plot_file"})


def _run_tag(function_name: str, kwargs: dict) -> dict:
    """The run digest of a command's invocation (its scenario's content, its name and its
    result-changing options: all but :data:`OUTPUT_ONLY`) and the run in words."""
    from hypoid_mbs.outputs.naming import run_digest
    from hypoid_mbs.parameters.scenario import load_scenario

    ctx = click.get_current_context(silent=True)
    command = ctx.info_name if ctx is not None and ctx.info_name else function_name
    options = {k: v for k, v in kwargs.items() if k != "scenario" and k not in OUTPUT_ONLY}
    s = load_scenario(kwargs["scenario"])
    tag = run_digest(s, command, options)
    # in words, the options the user set: a default another option replaces (--kind beside
    # --profile) would read as if it had run; the digest still covers every option
    given = {k: v for k, v in options.items() if _given(ctx, k)}
    words = ", ".join(f"{k} = {v}" for k, v in sorted(given.items()) if v not in (None, False))
    if len(given) < len(options):
        words += ("; " if words else "") + "other options at their defaults"
    run = f"run {tag}: hypoid-mbs {command} {s.source}" + (f" ({words})" if words else "")
    return {"tag": tag, "run": run}


def run_notes(target: RecordingTarget) -> list[str]:
    """The recording's note naming its own run (empty outside the command line)."""
    return [target.run] if target.run else []


def recording_message(summary: RunSummary | None, target: RecordingTarget) -> str:
    """One line for the user: where the recording is and how to open it."""
    if summary is None or target.kind == "none":
        return "recording: off (--no-record)"
    if target.kind == "file":
        path = recording_path(summary.scenario, summary.command, summary.detail,
                              target.directory, target.tag)
        return f"recording: {path}   (open it with: rerun {path})"
    where = "a spawned viewer" if target.kind == "spawn" else target.address
    return f"recording: streamed to {where}"
