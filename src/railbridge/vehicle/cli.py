"""``railbridge vehicle``: the library, vehicle files, a car's modes on rigid track."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from railbridge.cli_errors import guard
from railbridge.errors import InputError

__all__ = ["vehicle"]


@click.group()
def vehicle() -> None:
    """Vehicles: the library, vehicle files, natural frequencies on rigid track."""


def _vehicle_object(ref: str) -> Any:
    """A library name or a vehicle file (a path) as its vehicle object; bad input → one line."""
    from railbridge.params.loading import _is_path
    from railbridge.params.vehicle_schema import load_vehicle_file
    from railbridge.vehicle.catalog import resolve_vehicle
    from railbridge.vehicle.definitions import check_definition, vehicle_from_spec

    if _is_path(ref):
        if not Path(ref).is_file():
            raise InputError(f"{ref}: vehicle file not found")
        spec = load_vehicle_file(ref)
        check_definition(spec.model_dump(mode="json"), source=ref)
        return vehicle_from_spec(spec)
    try:
        return resolve_vehicle(ref)
    except ValueError as exc:
        raise InputError(f"vehicle {ref!r}: {exc}") from None


@vehicle.command("list")
def vehicle_list() -> None:
    """The library's vehicles: name, kind and description."""
    from railbridge.vehicle.catalog import LIBRARY_NAMES, resolve_vehicle

    for name, kind in LIBRARY_NAMES.items():
        obj = resolve_vehicle(name)
        text = getattr(obj, "description", "") or (
            f"{len(obj.axle_loads_N)} axles" if kind == "moving_force" else ""
        )
        click.echo(f"{name:32s} {kind:13s} {text}")


@vehicle.command("show")
@click.argument("name")
@guard
def vehicle_show(name: str) -> None:
    """Print library vehicle NAME as a vehicle file, commented with its sources.

    \b
    railbridge vehicle show seed_crh380b > my_car.toml   # edit, then in the scenario:
    [train] vehicle = "my_car.toml"
    """
    from railbridge.vehicle.catalog import vehicle_show_text

    try:
        click.echo(vehicle_show_text(name), nl=False)
    except ValueError as exc:
        raise InputError(f"vehicle {name!r}: {exc}") from None


@vehicle.command("modes")
@click.argument("vehicle_ref", metavar="[NAME|FILE]", required=False)
@click.option(
    "--vehicle",
    "name",
    default="seed_crh380b",
    show_default=True,
    help="Library vehicle name or vehicle file (the argument, if given, wins).",
)
@click.option(
    "--clamp",
    type=click.Choice(["wheelsets", "bogies_and_wheelsets"]),
    default="wheelsets",
    show_default=True,
    help="Bodies held fixed.",
)
@click.option(
    "--maxwell-as-spring",
    is_flag=True,
    help="Replace each Maxwell damper by its series spring (stiff limit).",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write the modes (frequencies, shapes) to this NetCDF file.",
)
@guard
def vehicle_modes_cmd(
    vehicle_ref: str | None, name: str, clamp: str, maxwell_as_spring: bool, output: Path | None
) -> None:
    """Natural frequencies and mode descriptions of one car on rigid track."""
    from railbridge.outputs import atomic_path, check_output_path
    from railbridge.vehicle import Vehicle, vehicle_modes

    ref = vehicle_ref or name
    if output is not None:
        check_output_path(output, inputs=[ref], what="modes")
    car = _vehicle_object(ref)
    if not isinstance(car, Vehicle):
        raise InputError(f"vehicle {ref!r} is not a full vehicle; allowed: kind = 'full'")
    ds = vehicle_modes(car, clamp=clamp, maxwell_as_spring=maxwell_as_spring)
    click.echo(
        f"{car.name}: {ds.attrs['clamp']} held, Maxwell elements {ds.attrs['maxwell_elements']}"
    )
    for mode, freq, text in zip(
        ds.mode.values, ds.frequency_Hz.values, ds.description.values, strict=True
    ):
        click.echo(f"{mode:3d}  {freq:8.3f} Hz  {text}")
    if output is not None:
        with atomic_path(output) as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        click.echo(f"wrote {output}")
