"""``railbridge bearing``: the bearing-model studies of the seed paper (§2-3).

Every study is one command made by :func:`study_command` from what differs between them:
its setup record (whose fields are the options), its run and summary functions and the
tables and figures it writes. The setup records import the studies, so a study's command is
made when the group first needs it, not when this module is imported.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from railbridge.cli_errors import guard
from railbridge.cli_options import OUT_DIR, build_setup, print_table, setup_options
from railbridge.errors import InputError

__all__ = ["bearing", "study_command"]


def study_command(
    name: str,
    help: str,
    setup_cls: type,
    run: Callable[[Any], Any],
    summary: Callable[[Any], Any],
    *,
    summary_csv: str,
    tables: dict[str, tuple[str, ...]],
    figures: Callable[[Any, Path, Any], list[Path]],
    header: Callable[[Any], str] | None = None,
    options: tuple[Callable[[Any], Any], ...] = (),
    check: Callable[..., Any] | None = None,
) -> click.Command:
    """The command ``railbridge bearing NAME`` of one study.

    It builds the setup from the options, prepares the output folder, runs the study, prints
    the summary table (after ``header``, if given) and writes the summary, the tables and
    the figures, then names the files written.

    Parameters
    ----------
    name, help
        The command's name and help text.
    setup_cls
        The study's frozen setup dataclass: one ``--field-name`` option per field
        (:func:`~railbridge.cli_options.setup_options`).
    run, summary
        setup → dataset of the study; dataset → its summary table (printed, and written to
        ``summary_csv`` in the output folder).
    tables
        File name → dataset variables, written as one long CSV table each after the summary.
    figures
        ``(dataset, out_dir, checked)`` → the paths of the figures written.
    header
        setup → a line printed before the summary table.
    options, check
        Options beyond the setup's fields and ``check(setup, **their values)``, called before
        the study runs (a bad value is refused before any computing); what it returns is the
        ``checked`` the figures receive (None without a check).
    """
    fields = {f.name for f in dataclasses.fields(setup_cls)}

    def command(out_dir: Path, **given: Any) -> None:
        from railbridge.outputs import prepare_out_dir, write_csv

        extra = {key: given.pop(key) for key in list(given) if key not in fields}
        setup = build_setup(setup_cls, given)
        prepare_out_dir(out_dir)  # before any work: a bad folder fails now
        checked = None if check is None else check(setup, **extra)
        ds = run(setup)
        table = summary(ds)
        if header is not None:
            click.echo(header(setup))
        print_table(table)
        paths = [write_csv(table, out_dir / summary_csv)]
        for file_name, variables in tables.items():
            long = ds[list(variables)].to_dataframe().reset_index()
            paths.append(write_csv(long, out_dir / file_name))
        paths += figures(ds, out_dir, checked)
        click.echo("wrote " + ", ".join(str(p) for p in paths))

    decorated = OUT_DIR(guard(command))
    for option in reversed(options):
        decorated = option(decorated)
    return click.command(name, help=help)(setup_options(setup_cls)(decorated))


def _loop_figures(ds: Any, out_dir: Path, _checked: None) -> list[Path]:
    from railbridge.plot.bearing import plot_force_vs_displacement, plot_loops

    return [plot_loops(ds, out_dir), plot_force_vs_displacement(ds, out_dir)]


def _loop() -> click.Command:
    from railbridge.bearing.studies.loop import LoopSetup, run_loops
    from railbridge.bearing.studies.report import loop_summary

    return study_command(
        "loop",
        "Hysteresis loops of each law for damage rates 0-80 % (seed Figs 2 and 6).",
        LoopSetup,
        run_loops,
        loop_summary,
        summary_csv="bearing_loops_summary.csv",
        tables={"bearing_loops.csv": ("displacement", "force")},
        figures=_loop_figures,
    )


def _impact_header(setup: Any) -> str:
    return (
        f"law = {setup.law.value}, K0 = {setup.intact_stiffness_N_per_m:.4g} N/m, "
        f"m = {setup.mass_kg:g} kg, loss factor at the {setup.reference.value} frequency"
    )


def _impact_figures(ds: Any, out_dir: Path, _checked: None) -> list[Path]:
    from railbridge.plot.bearing import plot_impact

    return [plot_impact(ds, out_dir)]


def _impact() -> click.Command:
    from railbridge.bearing.studies.impact import ImpactSetup, run_impact
    from railbridge.bearing.studies.report import impact_summary

    return study_command(
        "impact",
        "Impact on a mass on a damaged rubber bearing: frequency and decay (seed §2.3).",
        ImpactSetup,
        run_impact,
        impact_summary,
        summary_csv="bearing_impact_summary.csv",
        tables={"bearing_impact_history.csv": ("displacement", "velocity")},
        figures=_impact_figures,
        header=_impact_header,
    )


_PLOT_DAMAGE_RATE = click.option(
    "--plot-damage-rate",
    type=float,
    default=None,
    help="Damage rate shown in the time-history and spectrum figures, one of "
    "--damage-rates.  [default: the middle one, 0.4]",
)

#: The compare study's series: time histories and, with ``_spectrum``, their spectra.
_COMPARE_SERIES = ("displacement_B", "acceleration_B", "force_A", "force_C")


def _plot_rate(setup: Any, plot_damage_rate: float | None) -> float:
    """The computed damage rate the time-history and spectrum figures show (default: the
    middle one); refused before computing, as a nearest-rate pick would draw another case."""
    from railbridge.plot.bearing import computed_damage_rate

    rates = sorted(setup.damage_rates)
    try:
        return computed_damage_rate(
            rates, rates[len(rates) // 2] if plot_damage_rate is None else plot_damage_rate
        )
    except ValueError as exc:
        message = str(exc).replace("damage_rate", "--plot-damage-rate", 1)
        raise InputError(f"{message} (--damage-rates)") from None


def _compare_figures(ds: Any, out_dir: Path, plot_rate: float) -> list[Path]:
    from railbridge.plot.bearing import (
        plot_compare_peaks,
        plot_compare_spectra,
        plot_compare_time,
    )

    return [
        plot_compare_time(ds, out_dir, plot_rate),
        plot_compare_spectra(ds, out_dir, plot_rate),
        plot_compare_peaks(ds, out_dir),
    ]


def _compare() -> click.Command:
    from railbridge.bearing.studies.compare import CompareSetup, run_compare
    from railbridge.bearing.studies.report import compare_summary

    return study_command(
        "compare",
        "Beam on two bearings under F0 sin(wt): proposed vs linear law (seed §3, Figs 7-10).",
        CompareSetup,
        run_compare,
        compare_summary,
        summary_csv="bearing_compare_peaks.csv",
        tables={
            "bearing_compare_time.csv": _COMPARE_SERIES,
            "bearing_compare_spectra.csv": tuple(f"{s}_spectrum" for s in _COMPARE_SERIES),
        },
        figures=_compare_figures,
        options=(_PLOT_DAMAGE_RATE,),
        check=_plot_rate,
    )


#: name → the function that makes the study's command (on first use: it imports the study).
_STUDIES: dict[str, Callable[[], click.Command]] = {
    "loop": _loop,
    "impact": _impact,
    "compare": _compare,
}


class _BearingGroup(click.Group):
    """``railbridge bearing``: a study's command is made when the group first needs it."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(_STUDIES)

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        if name in _STUDIES and name not in self.commands:
            self.add_command(_STUDIES[name](), name)
        return super().get_command(ctx, name)


@click.group(cls=_BearingGroup)
def bearing() -> None:
    """Bearing-model studies of the seed paper, §2-3."""
