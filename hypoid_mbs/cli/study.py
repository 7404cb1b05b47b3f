"""``hypoid-mbs study FILE``: run a design study (locally on Dask, or on a scheduler)."""

from __future__ import annotations

import sys

import click

from hypoid_mbs.studies.runner import BATCHES_PER_STUDY, MAX_BATCH, MIN_BATCH


def _progress(p) -> None:
    eta = "-" if p.eta_s == float("inf") else f"{p.eta_s:.0f} s"
    click.echo(f"\r  {p.done}/{p.total} variants ({100 * p.done / p.total:.0f} %), "
               f"{p.rate:.0f} variants/s, ETA {eta}   ", nl=False, err=True)


@click.command()
@click.argument("study_file", type=click.Path(dir_okay=False))
@click.option("--scheduler", default=None, metavar="tcp://HOST:PORT",
              help="A running Dask scheduler (default: $DASK_SCHEDULER_ADDRESS, else a local "
                   "cluster of one worker per core); 'serial' runs in this process.")
@click.option("--workers", type=click.IntRange(1, 1024), default=None,
              help="Worker processes of the local cluster (default: the cores).")
@click.option("--batch-size", type=click.IntRange(1, 100000), default=None,
              help="Variants per Dask task (and per Parquet part); default: the study's "
                   f"variants / {BATCHES_PER_STUDY}, from {MIN_BATCH} to {MAX_BATCH}.")
def study(study_file: str, scheduler: str | None, workers: int | None,
          batch_size: int | None) -> None:
    """Run the study's variants; one row per variant in logs/<study>/results.parquet, and a
    summary of each output.

    The summary: each output's min, median, P95 and max over the variants that solved, and
    the inputs most correlated with it. A rerun skips the variants already in the dataset.
    """
    from hypoid_mbs.outputs.paths import logs_directory
    from hypoid_mbs.studies.runner import run_study
    from hypoid_mbs.studies.study_file import load_study

    s = load_study(study_file)
    click.echo(f"Study {s.name}: {len(s.parameters)} parameters, {s.method} design, "
               f"solver {s.solver}")
    logs = logs_directory()
    shown = []

    def progress(p) -> None:
        shown.append(True)
        _progress(p)

    try:
        run = run_study(s, logs, scheduler=scheduler, workers=workers, batch_size=batch_size,
                        on_batch=progress)
    finally:
        if shown:  # end the progress line: a result or an error line follows
            click.echo("", err=True)
    if run.note:
        click.echo(run.note)
    rate = run.computed / run.wall_s if run.wall_s > 0 else 0.0
    click.echo(f"{run.total} variants: {run.skipped} already present, {run.computed} computed "
               f"in {run.wall_s:.1f} s ({rate:.0f}/s), {run.failed} not ok")
    if run.retried:
        click.echo(f"{run.retried} batches were run again after a worker was lost (same rows: "
                   "a variant's result does not depend on where it runs)")
    click.echo(f"results: {run.path}")
    from hypoid_mbs.outputs.reports.study import study_summary
    from hypoid_mbs.studies.dataset import read_results
    from hypoid_mbs.studies.peak_columns import reference_resonances

    click.echo(study_summary(s, read_results(run.path),
                             reference_resonances(s) if s.peaks else None))
    if s.method == "saltelli":
        from hypoid_mbs.outputs.figures.sobol import save_sobol_figures
        from hypoid_mbs.studies.sobol import sobol_indices, sobol_report

        indices, notes = sobol_indices(s, read_results(run.path))
        click.echo(sobol_report(indices, notes))
        from hypoid_mbs.outputs.figures.footnote import scenario_footnote

        paths = save_sobol_figures(indices, logs / s.name, s.name, scenario_footnote(
            s.base, f"Saltelli design, {s.samples} base samples; Sobol' indices of the variance "
                    "over the study's input ranges, 95 % bootstrap intervals"))
        if paths:
            click.echo(f"Sobol' bar charts: {paths[0].parent}/sobol-<output>.png")
    sys.stdout.flush()


@click.command()
@click.argument("scenario", default="seed", required=False)
@click.option("--grades", default="5,7,9", show_default=True,
              help="ISO 17485 accuracy grades, comma-separated (5 to 11).")
@click.option("--variants", type=click.IntRange(1, 100000), default=20, show_default=True,
              help="Seeded pitch-deviation draws per grade.")
@click.option("--seed", type=click.IntRange(0, 2**32 - 1), default=1, show_default=True,
              help="Seed of the draws (variant i of every grade uses the same one).")
@click.option("--from", "lo", type=float, default=500.0, show_default=True,
              help="Lowest pinion speed (rpm).")
@click.option("--to", "hi", type=float, default=6000.0, show_default=True,
              help="Highest pinion speed (rpm).")
@click.option("--points", type=click.IntRange(2, 10000), default=12, show_default=True,
              help="Number of speeds; the speeds that resolve the error-free mesh's "
              "resonance peaks (as kv places them) are added.")
def tolerance(scenario: str, grades: str, variants: int, seed: int, lo: float, hi: float,
              points: int) -> None:
    """Kv distribution (P50, P95, P99) per accuracy grade over drawn pitch deviations that
    meet the grade's ISO 17485 single and cumulative pitch tolerances, against ISO 10300-1:2023
    Method C; figure under logs/."""
    import dataclasses

    from hypoid_mbs.errors import HypoidInputError
    from hypoid_mbs.mesh.tooth_pairs import tooth_pair_mesh
    from hypoid_mbs.outputs.figures.tolerance import save_tolerance_figure
    from hypoid_mbs.outputs.paths import logs_directory
    from hypoid_mbs.outputs.reports.excitation import lte_source_lines
    from hypoid_mbs.parameters.scenario import load_scenario
    from hypoid_mbs.solvers.analytic.kv_curve import speed_range
    from hypoid_mbs.studies.tolerance import tolerance_monte_carlo, tolerance_report

    try:
        grade_list = tuple(int(g) for g in grades.split(","))
    except ValueError:
        raise HypoidInputError("--grades", grades, "whole numbers separated by commas") from None
    s = load_scenario(scenario)
    error_free = tooth_pair_mesh(s.replace(tooth_pairs=dataclasses.replace(
        s.tooth_pairs, pitch_errors="none")))
    click.echo(lte_source_lines(
        error_free, constant_stiffness=True, note="each draw adds its single pitch deviations "
        "(period: the hunting cycle); the amplitudes are the error-free pairs'"))
    result = tolerance_monte_carlo(s, grade_list, variants, seed, speed_range(lo, hi, points))
    click.echo(tolerance_report(result))
    from hypoid_mbs.outputs.naming import figure_name

    name = figure_name(s, "tolerance", {"grades": grade_list, "variants": variants,
                                        "seed": seed, "from": lo, "to": hi, "points": points})
    from hypoid_mbs.outputs.figures.footnote import scenario_footnote
    from hypoid_mbs.outputs.figures.tolerance import FOOTNOTE

    note = scenario_footnote(s, FOOTNOTE, excitation=error_free)
    path = save_tolerance_figure(result, logs_directory() / name, note)
    click.echo(f"figure: {path}")
