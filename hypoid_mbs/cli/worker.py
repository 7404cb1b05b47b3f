"""``hypoid-mbs worker SCHEDULER_ADDRESS`` and ``hypoid-mbs scheduler``: the Dask processes of
a study cluster, set up as the local cluster's are
(:func:`hypoid_mbs.studies.runner.worker_environment`)."""

from __future__ import annotations

import os

import click


@click.command(context_settings={"ignore_unknown_options": True})
@click.argument("scheduler_address", metavar="SCHEDULER_ADDRESS")
@click.option("--nworkers", type=click.IntRange(1, 1024), default=None,
              help="Worker processes on this machine (default: its cores).")
@click.argument("dask_options", nargs=-1, type=click.UNPROCESSED)
def worker(scheduler_address: str, nworkers: int | None, dask_options: tuple[str, ...]) -> None:
    """Start Dask workers for studies on this machine, connected to SCHEDULER_ADDRESS
    (tcp://HOST:PORT): one single-threaded worker process per core, each with one BLAS
    thread and without the glibc trim threshold the nanny would set (it costs the stacked
    solver 1.8x), the environment of the local cluster; Dask's clocked housekeeping (the
    event-loop tick, the system and memory monitors) runs slower, as on `hypoid-mbs
    scheduler`. Runs until stopped (Ctrl-C); further options (after --) go to `dask worker`."""
    from distributed.cli.dask_worker import main as dask_worker

    from hypoid_mbs.studies.runner import worker_environment

    # Inherited from the shell (or a parent that ran a nanny in-process), it would reach the
    # worker processes whatever the nannies' config says: they start from this environment.
    os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    n = nworkers or os.cpu_count() or 1
    args = [scheduler_address, "--nworkers", str(n), "--nthreads", "1", "--no-dashboard",
            *dask_options]
    with worker_environment():
        dask_worker.main(args, prog_name="hypoid-mbs worker")


@click.command(context_settings={"ignore_unknown_options": True})
@click.argument("dask_options", nargs=-1, type=click.UNPROCESSED)
def scheduler(dask_options: tuple[str, ...]) -> None:
    """Start a Dask scheduler for studies (it prints its address, tcp://HOST:8786), with the
    clocked housekeeping of `hypoid-mbs worker` slowed (Dask's 20 ms event-loop tick costs a
    scheduler ~2 % of a core, idle or not). Runs until stopped (Ctrl-C); further options
    (after --) go to `dask scheduler`."""
    import dask
    from distributed.cli.dask_scheduler import main as dask_scheduler

    from hypoid_mbs.studies.runner import HOUSEKEEPING

    with dask.config.set(HOUSEKEEPING):
        dask_scheduler.main(["--no-dashboard", *dask_options], prog_name="hypoid-mbs scheduler")
