"""``railbridge scenario``: print the default scenario, the one a result stores, check a file."""

from __future__ import annotations

from pathlib import Path

import click

from railbridge.cli_errors import guard
from railbridge.cli_options import MAX_MEMORY

__all__ = ["scenario"]


@click.group()
def scenario() -> None:
    """Scenario files: print the default, check a file."""


@scenario.command("default")
@click.option(
    "--track",
    type=click.Choice(["slab", "ballasted"]),
    default="slab",
    show_default=True,
    help="slab: CRTS slab track, Chinese ballastless spectrum 2-200 m; ballasted: ballasted "
    "track, German low interference 2-120 m.",
)
@click.option(
    "--double-track",
    is_flag=True,
    help="add a second track at the girder's other side and a second train meeting train 1 "
    "at mid-span (docs/scenario.md, Tracks and trains).",
)
def scenario_default(track: str, double_track: bool) -> None:
    """Print the built-in default scenario (TOML), a starting point to edit."""
    from railbridge.params import default_scenario_text

    click.echo(default_scenario_text(track, double_track=double_track), nl=False)


@scenario.command("from")
@click.argument("result", type=click.Path(dir_okay=False, path_type=Path))
@guard
def scenario_from(result: Path) -> None:
    """Print the resolved scenario stored in RESULT (a result file re-runs its case)."""
    from railbridge.params import scenario_to_toml
    from railbridge.results import stored_scenario

    click.echo(scenario_to_toml(stored_scenario(result)), nl=False)


@scenario.command("check")
@click.argument("path", type=click.Path(path_type=Path))
@MAX_MEMORY
@guard
def scenario_check(path: Path, max_memory: float | None) -> None:
    """Validate PATH, run every check that needs no simulation, print the resolved scenario.

    The checks are those ``railbridge run`` makes before it builds anything: the schema, the
    vehicle of the train model, the layout, the time-step limits and the memory estimate.
    """
    from railbridge.params import load_scenario, scenario_to_toml
    from railbridge.solver.cli import checked_preflight, describe_estimate

    sc = load_scenario(path)
    estimate = checked_preflight(sc, path, max_memory)
    click.echo(scenario_to_toml(sc), nl=False)
    click.echo(f"{path}: ok: {describe_estimate(estimate)}", err=True)
