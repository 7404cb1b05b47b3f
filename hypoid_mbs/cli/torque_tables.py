"""The LTCA-table options shared by ``map`` and ``load`` (--mesh, --table, --extrapolate) and
the tables they name, read once (:func:`hypoid_mbs.mesh.load_dependence.torque_tables`)."""

from __future__ import annotations

import click

from hypoid_mbs.errors import HypoidInputError
from hypoid_mbs.mesh.load_dependence import TorqueTables, torque_tables
from hypoid_mbs.parameters.scenario import Scenario


def table_options(meshes: tuple[str, ...], default: str, mesh_help: str):
    """--mesh (one of ``meshes``), --table (repeatable) and --extrapolate."""
    options = [
        click.option("--mesh", type=click.Choice(meshes), default=default, show_default=True,
                     help=mesh_help),
        click.option("--table", "tables", multiple=True, metavar="TORQUE_NM=PATH | PATH",
                     help="An LTCA table (CSV as for lte_table_csv) at one torque, repeated "
                          "per torque; or one CSV with a torque_nm column holding them all "
                          "(< 0: coast flank)."),
        click.option("--extrapolate", is_flag=True,
                     help="Allow torques outside the tabulated range (--mesh tables)."),
    ]

    def decorate(fn):
        for opt in reversed(options):
            fn = opt(fn)
        return fn
    return decorate


def _number(text: str, entry: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise HypoidInputError("--table", entry, "TORQUE_NM=PATH.csv with a number before "
                               "'=', e.g. 500=lte_500.csv") from None


def table_entries(entries: tuple[str, ...]) -> dict[float, str] | str:
    """{torque: path} of TORQUE_NM=PATH entries, or the one PATH of a table with a torque_nm
    column."""
    out = {}
    for entry in entries:
        torque, sep, path = entry.partition("=")
        if not sep:
            if len(entries) > 1:
                raise HypoidInputError("--table", entry, "one CSV with a torque_nm column, or "
                                       "TORQUE_NM=PATH.csv entries (not both)")
            return entry
        if not path:
            raise HypoidInputError("--table", entry, "TORQUE_NM=PATH.csv, e.g. 500=lte_500.csv")
        out[_number(torque, entry)] = path
    return out


def loaded_tables(s: Scenario, mesh: str, tables: tuple[str, ...], extrapolate: bool
                  ) -> TorqueTables | None:
    """The tables ``--table`` names, read for ``--mesh tables`` (None for another mesh; a
    table given with another mesh is refused)."""
    given = table_entries(tables)
    if given and mesh != "tables":
        raise HypoidInputError("--table", tables[0], "only with --mesh tables")
    if mesh != "tables":
        return None
    return torque_tables(given, s.gear_set.teeth_pinion, s.stiffness.mesh_mean,
                         extrapolate=extrapolate)
