"""Every vehicle a scenario can name, and what a ``[train] vehicle`` value stands for.

``[train] vehicle`` holds a library name (a full vehicle of :mod:`railbridge.vehicle.library`,
a sprung mass or an HSLM-A train of :mod:`railbridge.vehicle.simple`) or an inline vehicle
definition (what the scenario loader makes of a vehicle file). :func:`resolve_vehicle` gives
the object either way; :func:`vehicle_show_text` prints either as a vehicle file.
"""

from __future__ import annotations

from typing import Any

import tomli_w

from railbridge.vehicle.files import vehicle_definition, vehicle_from_spec
from railbridge.vehicle.library import VEHICLE_NAMES, vehicle_by_name, vehicle_file_text
from railbridge.vehicle.params import Vehicle
from railbridge.vehicle.simple import (
    HSLM_A,
    MOVING_FORCE_NAMES,
    SPRUNG_MASS_NAMES,
    MovingForceTrain,
    SprungMass,
    moving_force_train_by_name,
    sprung_mass_by_name,
)

__all__ = ["LIBRARY_NAMES", "resolve_vehicle", "vehicle_kind", "vehicle_show_text"]

#: Every name ``[train] vehicle`` accepts, with its kind.
LIBRARY_NAMES: dict[str, str] = {
    **dict.fromkeys(VEHICLE_NAMES, "full"),
    **dict.fromkeys(SPRUNG_MASS_NAMES, "sprung_mass"),
    **dict.fromkeys(MOVING_FORCE_NAMES, "moving_force"),
}


def vehicle_kind(vehicle: str | Any) -> str | None:
    """``"full"``, ``"sprung_mass"`` or ``"moving_force"``; None for an unknown name."""
    if isinstance(vehicle, str):
        return LIBRARY_NAMES.get(vehicle)
    return vehicle.kind


def resolve_vehicle(vehicle: str | Any) -> Vehicle | SprungMass | MovingForceTrain:
    """The object a ``[train] vehicle`` value stands for (a library name or a definition)."""
    if not isinstance(vehicle, str):
        return vehicle_from_spec(vehicle)
    kind = LIBRARY_NAMES.get(vehicle)
    if kind == "full":
        return vehicle_by_name(vehicle)
    if kind == "sprung_mass":
        return sprung_mass_by_name(vehicle)
    if kind == "moving_force":
        return moving_force_train_by_name(vehicle)
    raise ValueError(f"unknown vehicle {vehicle!r}; allowed: {', '.join(LIBRARY_NAMES)}")


def vehicle_show_text(name: str) -> str:
    """Library vehicle ``name`` as a vehicle file, commented with its sources.

    Full vehicles print their shipped, commented file; a sprung mass or an HSLM-A train is
    written from its object with a header saying where its values come from. Reading the
    text back gives the same object (tested), so a run with it equals the run with the name.
    """
    kind = LIBRARY_NAMES.get(name)
    if kind is None:
        raise ValueError(f"unknown vehicle {name!r}; allowed: {', '.join(LIBRARY_NAMES)}")
    if kind == "full":
        return vehicle_file_text(name)
    obj = resolve_vehicle(name)
    if kind == "sprung_mass":
        header = [
            f"# railbridge vehicle file: the sprung mass {name!r}.",
            "# Source: Yang & Yau (1997), J. Struct. Eng. 123(11), 1512-1518; verification.md §2:",
            "# no damping, a massless wheel. Keys and units: docs/vehicle.md.",
        ]
    else:
        n, coach, d, load = HSLM_A[int(name.removeprefix("hslm_a"))]
        header = [
            f"# railbridge vehicle file: {name.upper().replace('_', '-')} of EN 1991-2 Annex E as "
            "moving axle loads.",
            f"# Table E.4: N = {n} intermediate coaches, D = {coach:g} m, d = {d:g} m, "
            f"P = {load / 1e3:g} kN; axle",
            "# positions by railbridge.vehicle.simple.hslm_a (end coach: gap_midpoint reading).",
            "# Keys and units: docs/vehicle.md.",
        ]
    return "\n".join(header) + "\n" + tomli_w.dumps(vehicle_definition(obj))
