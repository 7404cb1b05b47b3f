"""Command line: ``hypoid-mbs COMMAND [SCENARIO] [options]``.

SCENARIO is a built-in name (``seed``, ``seed_table``, ``contact_loss``) or a path to a TOML
file. Errors in the input are printed as one line naming the key, the value and the allowed
range (exit code 2); a failed solver is exit code 3, an output that cannot be written 4.

Every command is registered here and defined in its own module, imported only when the
command runs: the modules load numpy, scipy, rerun, matplotlib or Exudyn, and
``hypoid-mbs --help`` lists the commands from :data:`SHORT_HELP` without them (the eager
imports took ~2.7 s at every start).
"""

from __future__ import annotations

import contextlib
import importlib
import sys
from collections.abc import Iterator, Sequence
from importlib import resources

import click

from hypoid_mbs.errors import HypoidInputError, OutputError, SolverError

# command name -> "module:attribute" of its click command
LAZY_COMMANDS = {
    "geometry": "hypoid_mbs.cli.model:geometry",
    "modes": "hypoid_mbs.cli.model:modes",
    "run": "hypoid_mbs.cli.run:run",
    "review": "hypoid_mbs.cli.review:review",
    "kv": "hypoid_mbs.cli.kv:kv",
    "steady": "hypoid_mbs.cli.multibody:steady",
    "runup": "hypoid_mbs.cli.multibody:runup",
    "coastdown": "hypoid_mbs.cli.multibody:coastdown",
    "pairs": "hypoid_mbs.cli.parametric:pairs",
    "stability": "hypoid_mbs.cli.parametric:stability",
    "hill": "hypoid_mbs.cli.parametric:hill",
    "pairs-exudyn": "hypoid_mbs.cli.parametric:pairs_exudyn",
    "pairs-branch": "hypoid_mbs.cli.parametric:pairs_branch",
    "campbell": "hypoid_mbs.cli.campbell:campbell",
    "bearings": "hypoid_mbs.cli.bearings:bearings",
    "dte": "hypoid_mbs.cli.transmission_error:dte",
    "map": "hypoid_mbs.cli.operating_map:operating_map_command",
    "load": "hypoid_mbs.cli.load_change:load_change",
    "sensitivity": "hypoid_mbs.cli.sensitivity:sensitivity",
    "study": "hypoid_mbs.cli.study:study",
    "tolerance": "hypoid_mbs.cli.study:tolerance",
    "worker": "hypoid_mbs.cli.worker:worker",
    "scheduler": "hypoid_mbs.cli.worker:scheduler",
    "sixdof": "hypoid_mbs.cli.sixdof:sixdof",
}

# The one-line help of each command for ``hypoid-mbs --help``, without importing its module
# (they load numpy, scipy, rerun, matplotlib or Exudyn: 2-3 s). Each is the start of the
# command's own help text (a test checks it).
SHORT_HELP = {
    "geometry": "Derived mean-point geometry beside the table values it replaces.",
    "modes": "Natural frequencies, energy split, labels and resonance speeds.",
    "run": "The main job: geometry report, static state, mode table, Kv curve, short Exudyn "
           "run-up.",
    "review": "Scenario, max Kv (Exudyn, analytic), speed at max, peaks and the largest "
              "Exudyn-vs-analytic deviation stored in a recording FILE.rrd.",
    "kv": "Dynamic load factor Kv against pinion speed, with resonance peaks named by mode "
          "and mesh harmonic, and the empirical ISO 10300-1:2023 / AGMA 2003-D19 curves.",
    "steady": "Exudyn at a fixed speed: Kv and the harmonics of Fn beside the analytic "
              "solution.",
    "runup": "Exudyn run-up: speed ramp, Kv envelope per mesh cycle, all DOFs recorded.",
    "coastdown": "Exudyn coast-down: controlled falling speed ramp under T_L, Kv envelope.",
    "pairs": "Contact ratio, load sharing, LTE(phi) and k(phi) from the tooth pairs.",
    "stability": "Floquet stability of the parametrically excited mesh over a speed range.",
    "hill": "Kv(speed) by Hill's method with the tooth-pair k(phi), beside the LTI "
            "approximation.",
    "pairs-exudyn": "Exudyn steady runs with the tooth-pair mesh connector (teeth separate if "
                    "they must).",
    "pairs-branch": "Run-up and coast-down branches (continued steady states, RK4) with the "
                    "pair connector: shows the jump of a separating mesh, e.g. the built-in "
                    "contact_loss.",
    "campbell": "Campbell diagram: natural frequencies, mesh and shaft orders, crossings sized "
                "by the dynamic mesh force they produce.",
    "bearings": "Bearing-force spectra per member and direction against pinion speed "
                "(analytic).",
    "dte": "Dynamic transmission error per mesh order against pinion speed (analytic).",
    "load": "Exudyn under a changing load torque: ramp, tip-in / tip-out, or reversal "
            "(clunk).",
    "map": "Operating-point map: Kv, DTE per mesh order and bearing factors over speed x "
           "torque.",
    "sensitivity": "Elasticities of every mode frequency and Kv peak (dynamic increment Kv - 1, "
                   "speed) to every stiffness, mass, damping and LTE input.",
    "study": "Run the study's variants; one row per variant in logs/<study>/results.parquet, "
             "and a summary of each output.",
    "tolerance": "Kv distribution (P50, P95, P99) per accuracy grade over drawn pitch "
                 "deviations that meet the grade's ISO 17485 single and cumulative pitch "
                 "tolerances, against ISO 10300-1:2023 Method C.",
    "worker": "Start Dask workers for studies on this machine, connected to SCHEDULER_ADDRESS "
              "(tcp://HOST:PORT): one single-threaded worker process per core, each with one "
              "BLAS thread and without the glibc trim threshold the nanny would set (it costs "
              "the stacked solver 1.8x), the environment of the local cluster.",
    "scheduler": "Start a Dask scheduler for studies (it prints its address, tcp://HOST:8786), "
                 "with the clocked housekeeping of `hypoid-mbs worker` slowed (Dask's 20 ms "
                 "event-loop tick costs a scheduler ~2 % of a core, idle or not).",
    "sixdof": "Six-DOF members on their bearings (a scenario with [layout]): bearing loads, "
              "whirl, Kv, bearing forces per bearing, misalignment at the mesh and DTE, and a "
              "recording.",
}


@contextlib.contextmanager
def one_line_errors() -> Iterator[None]:
    """Input, solver and output errors become one line on stderr and an exit code (2 bad
    input, 3 a solver failed, 4 an output could not be written) instead of a traceback."""
    try:
        yield
    except HypoidInputError as exc:
        click.echo(f"error: {exc}", err=True)
        sys.exit(2)
    except SolverError as exc:
        click.echo(f"solver error: {exc}", err=True)
        sys.exit(3)
    except OutputError as exc:
        click.echo(f"output error: {exc}", err=True)
        sys.exit(4)


class _Group(click.Group):
    """Lazily loaded commands (:data:`LAZY_COMMANDS`); input and solver errors become one
    clear line instead of a traceback."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *LAZY_COMMANDS})

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in LAZY_COMMANDS and name not in self.commands:
            module, attribute = LAZY_COMMANDS[name].split(":")
            command = getattr(importlib.import_module(module), attribute)
            if command.name != name:
                raise RuntimeError(f"LAZY_COMMANDS[{name!r}] is the command {command.name!r}")
            self.add_command(command)
        return super().get_command(ctx, name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        # the listing from SHORT_HELP: no command module is imported for --help
        rows = [(name, SHORT_HELP.get(name) or self.get_command(ctx, name).get_short_help_str())
                for name in self.list_commands(ctx)]
        if rows:  # each description whole, wrapped by click (it was cut at "...")
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def invoke(self, ctx: click.Context):
        with one_line_errors():
            return super().invoke(ctx)


def builtin_scenarios() -> list[str]:
    """The built-in scenario names (package data, as :data:`~hypoid_mbs.parameters.scenario.
    BUILTIN`, listed without importing numpy for ``--help``)."""
    folder = resources.files("hypoid_mbs.parameters").joinpath("builtin")
    return sorted(f.name.removesuffix(".toml") for f in folder.iterdir()
                  if f.name.endswith(".toml"))


EPILOG = (f"SCENARIO is a built-in name ({', '.join(builtin_scenarios())}) or the path of "
          "your own TOML file. First command to try: 'hypoid-mbs kv seed' (the Kv curve of "
          "the document's example drive, its peaks named by mode and harmonic; a PNG and a "
          "recording under logs/, about 10 s). 'hypoid-mbs COMMAND --help' for a command's "
          "options.")


@click.group(cls=_Group, epilog=EPILOG)
@click.version_option(package_name="hypoid_mbs")
def main() -> None:
    """Dynamic mesh load and dynamic load factor Kv of hypoid gear drives."""


def script(command: str, argv: Sequence[str], prog_name: str) -> None:
    """Run one command as a script (``python scenarios/runup.py ...``): its own usage line
    (``Usage: python scenarios/runup.py [OPTIONS] [SCENARIO]``) and the same one-line errors."""
    cmd = main.get_command(click.Context(main), command)
    with one_line_errors():
        try:
            cmd.main(list(argv), prog_name=prog_name, standalone_mode=False)
        except click.ClickException as exc:  # a usage error: click's own message, exit 2
            exc.show()
            sys.exit(exc.exit_code)
        except click.Abort:
            click.echo("Aborted!", err=True)
            sys.exit(1)


if __name__ == "__main__":
    main()
