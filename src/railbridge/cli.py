"""The ``railbridge`` command line: a thin layer over the Python API.

This module holds only the top-level group and the registry of its commands. Each command
lives in the ``cli.py`` of the package it fronts (``solver/cli.py``: ``run`` and ``modes``,
``params/cli.py``: ``scenario``, ...) and is imported when it is run, so that
``railbridge --help`` imports none of them.

Bad input (scenario or options) prints one line naming the file or option, the key, the value
and what is allowed, and exits with status 2. Numerical failures exit with status 1.
"""

from __future__ import annotations

import importlib
import typing

import click

from railbridge import __version__
from railbridge.cli_errors import RailbridgeGroup

__all__ = ["COMMANDS", "main"]

#: name -> (module, attribute, one-line help) of every command; the help is each command's
#: own first line, checked by tests/unit/cli/test_cli.py.
COMMANDS: dict[str, tuple[str, str, str]] = {
    "assess": (
        "railbridge.assess.cli",
        "assess",
        "EN 1991-2 dynamic analysis of SCENARIO's bridge (default: the built-in case).",
    ),
    "bearing": (
        "railbridge.bearing.cli",
        "bearing",
        "Bearing-model studies of the seed paper, §2-3.",
    ),
    "identify": (
        "railbridge.identify.cli",
        "identify",
        "Identify a bearing damage from MEASUREMENT (a NetCDF file of result variables).",
    ),
    "modes": (
        "railbridge.solver.cli",
        "modes",
        "Natural frequencies and mode descriptions of the track-bridge structure.",
    ),
    "plot": (
        "railbridge.plot.cli",
        "plot",
        "PNG figures (mid-span histories and spectra, wheel-rail forces, carbody) of RESULT.",
    ),
    "run": (
        "railbridge.solver.cli",
        "run",
        "Run the coupled train-track-bridge simulation of SCENARIO (default: built-in case).",
    ),
    "scenario": (
        "railbridge.params.cli",
        "scenario",
        "Scenario files: print the default, check a file.",
    ),
    "study": (
        "railbridge.study.cli",
        "study",
        "Parameter studies: single- and multi-point bearing damage sweeps (seed §5).",
    ),
    "vehicle": (
        "railbridge.vehicle.cli",
        "vehicle",
        "Vehicles: the library, vehicle files, natural frequencies on rigid track.",
    ),
}


class _LazyGroup(RailbridgeGroup):
    """The top-level group: every command is imported when it is run, not when the command
    line starts, so that ``railbridge --help`` and the light commands answer at once. Their
    one-line help is given in :data:`COMMANDS`."""

    lazy: typing.ClassVar[dict[str, tuple[str, str, str]]] = COMMANDS

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted({*super().list_commands(ctx), *self.lazy})

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in self.lazy and name not in self.commands:
            module, attribute, _ = self.lazy[name]
            self.add_command(getattr(importlib.import_module(module), attribute), name)
        return super().get_command(ctx, name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = []
        for name in self.list_commands(ctx):
            limit = formatter.width - 6 - len(name)  # as click's own help listing
            if name in self.lazy and name not in self.commands:
                stand_in = click.Command(name, help=self.lazy[name][2])  # shortened alike
                rows.append((name, stand_in.get_short_help_str(limit)))
            else:
                cmd = self.get_command(ctx, name)
                if cmd is not None and not cmd.hidden:
                    rows.append((name, cmd.get_short_help_str(limit)))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


@click.group(
    name="railbridge", cls=_LazyGroup, context_settings={"help_option_names": ["-h", "--help"]}
)
@click.version_option(__version__, prog_name="railbridge")
def main() -> None:
    """railbridge: a high-speed train crossing a railway bridge with damaged bearings."""


if __name__ == "__main__":  # pragma: no cover
    main()
