"""Every vehicle a scenario can name, and what a ``[train] vehicle`` value stands for.

``[train] vehicle`` holds a library name (a full vehicle of :mod:`railbridge.vehicle.library`,
a sprung mass or an HSLM-A train of :mod:`railbridge.vehicle.simple`) or an inline vehicle
definition (what the scenario loader makes of a vehicle file). What each
:class:`~railbridge.params.vehicle_schema.VehicleKind` means is one entry of
:data:`VEHICLE_KINDS`: its library names, how a name becomes its object, and how ``vehicle
show`` heads its file. :func:`resolve_vehicle` gives the object of a value either way;
:func:`train_from_config` builds the full-model train of a scenario's ``[train]``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import tomli_w

from railbridge.params.vehicle_schema import VehicleKind
from railbridge.vehicle.definitions import vehicle_definition, vehicle_from_spec
from railbridge.vehicle.library import VEHICLE_NAMES, vehicle_by_name, vehicle_file_text
from railbridge.vehicle.records import Vehicle
from railbridge.vehicle.simple import (
    HSLM_A,
    MOVING_FORCE_NAMES,
    SPRUNG_MASS_NAMES,
    MovingForceTrain,
    SprungMass,
    moving_force_train_by_name,
    sprung_mass_by_name,
)
from railbridge.vehicle.train import Train, make_formation

__all__ = [
    "LIBRARY_NAMES",
    "VEHICLE_KINDS",
    "KindEntry",
    "TrainLike",
    "make_train",
    "resolve_vehicle",
    "train_from_config",
    "vehicle_kind",
    "vehicle_show_text",
]


def _sprung_mass_header(name: str) -> list[str]:
    return [
        f"# railbridge vehicle file: the sprung mass {name!r}.",
        "# Source: Yang & Yau (1997), J. Struct. Eng. 123(11), 1512-1518; verification.md §2:",
        "# no damping, a massless wheel. Keys and units: docs/vehicle.md.",
    ]


def _hslm_header(name: str) -> list[str]:
    n, coach, d, load = HSLM_A[int(name.removeprefix("hslm_a"))]
    return [
        f"# railbridge vehicle file: {name.upper().replace('_', '-')} of EN 1991-2 Annex E as "
        "moving axle loads.",
        f"# Table E.4: N = {n} intermediate coaches, D = {coach:g} m, d = {d:g} m, "
        f"P = {load / 1e3:g} kN; axle",
        "# positions by railbridge.vehicle.simple.hslm_a (end coach: gap_midpoint reading).",
        "# Keys and units: docs/vehicle.md.",
    ]


@dataclass(frozen=True)
class KindEntry:
    """What one vehicle kind is: its library names, the lookup of a name, and the header
    ``vehicle show`` writes over its definition (None: the shipped, commented file)."""

    names: tuple[str, ...]
    by_name: Callable[[str], Any]
    show_header: Callable[[str], list[str]] | None


#: One entry per vehicle kind (module docstring).
VEHICLE_KINDS: dict[VehicleKind, KindEntry] = {
    VehicleKind.FULL: KindEntry(VEHICLE_NAMES, vehicle_by_name, None),
    VehicleKind.SPRUNG_MASS: KindEntry(SPRUNG_MASS_NAMES, sprung_mass_by_name, _sprung_mass_header),
    VehicleKind.AXLE_LOADS: KindEntry(MOVING_FORCE_NAMES, moving_force_train_by_name, _hslm_header),
}

#: Every name ``[train] vehicle`` accepts, with its kind.
LIBRARY_NAMES: dict[str, VehicleKind] = {
    name: kind for kind, entry in VEHICLE_KINDS.items() for name in entry.names
}


def vehicle_kind(vehicle: str | Any) -> VehicleKind | None:
    """The kind of a library name or a definition; None for an unknown name."""
    if isinstance(vehicle, str):
        return LIBRARY_NAMES.get(vehicle)
    return VehicleKind(vehicle.kind)


def _unknown(name: str) -> ValueError:
    return ValueError(f"unknown vehicle {name!r}; allowed: {', '.join(LIBRARY_NAMES)}")


def resolve_vehicle(vehicle: str | Any) -> Vehicle | SprungMass | MovingForceTrain:
    """The object a ``[train] vehicle`` value stands for (a library name or a definition)."""
    if not isinstance(vehicle, str):
        return vehicle_from_spec(vehicle)
    kind = LIBRARY_NAMES.get(vehicle)
    if kind is None:
        raise _unknown(vehicle)
    return VEHICLE_KINDS[kind].by_name(vehicle)


def vehicle_show_text(name: str) -> str:
    """Library vehicle ``name`` as a vehicle file, commented with its sources.

    Full vehicles print their shipped, commented file; a sprung mass or an HSLM-A train is
    written from its object with a header saying where its values come from. Reading the
    text back gives the same object (tested), so a run with it equals the run with the name.
    """
    kind = LIBRARY_NAMES.get(name)
    if kind is None:
        raise _unknown(name)
    header = VEHICLE_KINDS[kind].show_header
    if header is None:
        return vehicle_file_text(name)
    return "\n".join(header(name)) + "\n" + tomli_w.dumps(vehicle_definition(resolve_vehicle(name)))


def make_train(
    vehicle: Vehicle | str, n_cars: int, speed_m_per_s: float, car_length_m: float
) -> Train:
    """Build a :class:`Train` from a vehicle (or its library name)."""
    if isinstance(vehicle, str):
        vehicle = vehicle_by_name(vehicle)
    return Train(vehicle, n_cars, speed_m_per_s, car_length_m)


class TrainLike(Protocol):
    """What :func:`train_from_config` reads: the scenario's ``[train]`` table."""

    vehicle: Any  # a library name or a vehicle definition
    n_cars: int
    car_length_m: float

    @property
    def speed_m_per_s(self) -> float: ...


def train_from_config(config: TrainLike) -> Train:
    """Build the full-model train of a scenario ``[train]`` record (duck-typed: the
    scenario's record, or any object with these fields)."""
    cars = getattr(config, "cars", ())
    if cars:
        groups = []
        for car in cars:
            vehicle = resolve_vehicle(car.vehicle)
            if not isinstance(vehicle, Vehicle):
                raise ValueError(f"vehicle {vehicle.name!r} of a formation is not a full vehicle")
            length = car.car_length_m if car.car_length_m is not None else config.car_length_m
            groups.append((vehicle, car.count, length))
        return make_formation(groups, config.speed_m_per_s)
    vehicle = resolve_vehicle(config.vehicle)
    if not isinstance(vehicle, Vehicle):
        raise ValueError(
            f"vehicle {vehicle.name!r} is not a full vehicle; allowed: a kind = 'full' vehicle"
        )
    return make_train(vehicle, config.n_cars, config.speed_m_per_s, config.car_length_m)
