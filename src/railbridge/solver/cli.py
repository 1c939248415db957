"""``railbridge run`` and ``railbridge modes``: one coupled run, the structure's modes.

The light imports come first in each command: a bad scenario is refused before the solver
is imported.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import click

from railbridge.cli_errors import guard, raise_if_interrupted
from railbridge.cli_options import MAX_MEMORY
from railbridge.errors import InputError

__all__ = ["checked_preflight", "describe_estimate", "modes", "run"]

#: Runs estimated to take longer than this many steps print their estimate first.
_LONG_RUN_STEPS = 50_000


def describe_estimate(estimate: Any) -> str:
    """The preflight estimate in one line: steps, structural DOFs, peak memory."""
    from railbridge.cost import format_bytes

    return (
        f"{estimate.plan.n_steps:,} steps, ≈ {estimate.n_dofs:,} structural DOFs, peak memory "
        f"≈ {format_bytes(estimate.memory_bytes)} (estimate)"
    )


def checked_preflight(sc: Any, source: Path | None, max_memory: float | None) -> Any:
    """The run's checks and estimate; an error line names the scenario file."""
    from railbridge.solver.preflight import preflight

    try:
        return preflight(sc, max_memory_bytes=max_memory)
    except InputError as exc:
        raise InputError(f"{source or '<built-in default>'}: {exc}") from None


def _train_summary(sc: Any) -> str:
    """``8 x full``, or the name of a train of axle loads (HSLM-A, a file), whose length is
    its own and not ``n_cars``."""
    from railbridge.params.vehicle_schema import VehicleKind
    from railbridge.vehicle.catalog import vehicle_kind

    vehicle = sc.train.vehicle
    if vehicle_kind(vehicle) is VehicleKind.AXLE_LOADS:  # only moving-force runs take them
        name = vehicle if isinstance(vehicle, str) else getattr(vehicle, "name", "from a file")
        return f"the moving-force train {name}"
    return f"{sc.train.n_cars} x {sc.train.model.value}"


def _percent(rate: float) -> str:
    """A damage rate in %, rounded down to 0.1 %: 0.999999 is 99.9 %, never 100 %."""
    return f"{math.floor(rate * 1000) / 10:g}%"


def _announce_compilation() -> None:
    """One line before a first run after an install, while numba compiles the kernels."""
    from railbridge.kernel_cache import cold_kernel_sources

    if cold_kernel_sources():
        click.echo(
            "first run after an install: numba compiles the kernels this run needs (a few "
            "seconds before the progress bar; later runs load them from its cache)",
            err=True,
        )


@click.command()
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    default=Path("railbridge-results.nc"),
    show_default=True,
    help="Result file (NetCDF): a new path or a regular file that is not the scenario.",
)
@click.option(
    "--from",
    "from_result",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Re-run the case a result file stores (instead of SCENARIO).",
)
@MAX_MEMORY
@click.option("--quiet", is_flag=True, help="No progress bar.")
@guard
def run(
    scenario: Path | None,
    output: Path,
    from_result: Path | None,
    max_memory: float | None,
    quiet: bool,
) -> None:
    """Run the coupled train-track-bridge simulation of SCENARIO (default: built-in case)."""
    # the light imports first: a bad scenario is refused before the solver is imported
    from railbridge.outputs import atomic_path, check_output_path
    from railbridge.params import load_scenario

    if from_result is not None and scenario is not None:
        raise InputError("give SCENARIO or --from RESULT, not both")
    check_output_path(output, inputs=[scenario, from_result], what="result")
    if from_result is not None:
        from railbridge.results import stored_scenario  # reads NetCDF: xarray, only here

        sc = stored_scenario(from_result)
    else:
        sc = load_scenario(scenario)
    scenario = scenario or from_result
    estimate = checked_preflight(sc, scenario, max_memory)
    from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

    from railbridge.indicators import indicator_table
    from railbridge.results import write_result
    from railbridge.solver.run import run_scenario

    click.echo(
        f"scenario {scenario or '<built-in default>'}: {_train_summary(sc)} at "
        f"{sc.train.speed_km_per_h:g} km/h, track {sc.track.model.value}, "
        f"{sc.bridge.n_spans} span(s), damage: "
        + (", ".join(f"#{d.case} {_percent(d.rate)}" for d in sc.damage) or "none"),
        err=True,
    )
    if estimate.plan.n_steps > _LONG_RUN_STEPS:
        click.echo(f"a long run: {describe_estimate(estimate)}", err=True)
    _announce_compilation()
    # the result's temporary file is opened before the run: a folder that cannot take it
    # fails now, not after the simulation
    with (
        atomic_path(output) as tmp,
        Progress(
            TextColumn("[progress.description]{task.description}"),
            BarColumn(),
            TextColumn("{task.completed}/{task.total} steps"),
            TimeRemainingColumn(),
            disable=quiet,
            transient=True,
        ) as bar,
    ):
        task = bar.add_task("integrating", total=None)

        def progress(step: int, total: int) -> None:
            raise_if_interrupted()
            bar.update(task, completed=step, total=total)

        ds = run_scenario(sc, progress=progress, max_memory_bytes=max_memory)
        write_result(ds, tmp, atomic=False)
    click.echo(indicator_table(ds))
    for warning in filter(None, ds.attrs.get("validity_warnings", "").split("\n")):
        click.echo(f"warning: {warning}", err=True)
    click.echo(f"wrote {output}")


@click.command()
@click.argument("scenario", required=False, type=click.Path(path_type=Path))
@click.option(
    "-n",
    "--n-modes",
    type=click.IntRange(1, 200),
    default=12,
    show_default=True,
    help="Number of modes.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write frequencies, descriptions and energy shares to this NetCDF file.",
)
@guard
def modes(scenario: Path | None, n_modes: int, output: Path | None) -> None:
    """Natural frequencies and mode descriptions of the track-bridge structure."""
    from railbridge.outputs import atomic_path, check_output_path
    from railbridge.params import load_scenario, scenario_to_toml
    from railbridge.solver.preflight import check_structure_size
    from railbridge.structure.model import build_structure, structure_modes

    if output is not None:
        check_output_path(output, inputs=[scenario], what="modes")
    sc = load_scenario(scenario)
    try:
        check_structure_size(sc)
    except InputError as exc:
        raise InputError(f"{scenario or '<built-in default>'}: {exc}") from None
    structure = build_structure(sc)
    ds = structure_modes(structure, n_modes)
    click.echo(
        f"{structure.n_dofs} DOFs; damage: "
        + (", ".join(f"#{d.case} {d.rate:.0%} (span {d.span})" for d in sc.damage) or "none")
    )
    for mode, freq, text in zip(
        ds.mode.values, ds.frequency_Hz.values, ds.description.values, strict=True
    ):
        click.echo(f"{mode:3d}  {freq:8.3f} Hz  {text}")
    if output is not None:
        ds.attrs["scenario"] = scenario_to_toml(sc)
        with atomic_path(output) as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        click.echo(f"wrote {output}")
