"""Named library of full (35-DOF) vehicles: vehicle files shipped with the package.

Each library vehicle is a vehicle file in ``railbridge/vehicle/data/`` (the format of
:mod:`railbridge.params.vehicle_schema`), commented with the source of every value, so that
``railbridge vehicle show NAME`` prints exactly what runs and a user's edited copy of it is
read by the same code. Source keys in the files: S = the seed paper's Table 2, P = published
parameter sets (shared ``reference/parameters.md`` §1), A = an assumption kept a parameter.

Names: ``"seed_crh380b"`` (the seed's vehicle, linear secondary lateral damper),
``"seed_crh380b_bilinear_lateral"`` (the same with the bilinear series-stiffness lateral
damper of parameters.md §1) and ``"manchester_benchmark_1"`` (Iwnicki 1998, vehicle 1).
"""

from __future__ import annotations

import functools
import tomllib
from collections.abc import Callable
from importlib import resources

from railbridge.params.vehicle_schema import vehicle_spec_from_dict
from railbridge.vehicle.definitions import vehicle_from_spec
from railbridge.vehicle.records import Vehicle
from railbridge.vehicle.simple import QuarterCar, quarter_car_from_vehicle

__all__ = [
    "QUARTER_CAR_NAMES",
    "VEHICLE_NAMES",
    "manchester_benchmark_1",
    "quarter_car_by_name",
    "seed_crh380b",
    "vehicle_by_name",
    "vehicle_file_text",
]

VEHICLE_NAMES: tuple[str, ...] = (
    "seed_crh380b",
    "seed_crh380b_bilinear_lateral",
    "manchester_benchmark_1",
)
"""Names accepted by :func:`vehicle_by_name`."""


def vehicle_file_text(name: str) -> str:
    """The commented vehicle file of library vehicle ``name``."""
    if name not in VEHICLE_NAMES:
        allowed = ", ".join(repr(n) for n in VEHICLE_NAMES)
        raise ValueError(f"unknown vehicle {name!r}; allowed: {allowed}")
    return resources.files("railbridge.vehicle").joinpath("data", f"{name}.toml").read_text("utf-8")


@functools.cache
def _load(name: str) -> Vehicle:
    spec = vehicle_spec_from_dict(tomllib.loads(vehicle_file_text(name)), source=f"<{name}>")
    vehicle = vehicle_from_spec(spec)
    assert isinstance(vehicle, Vehicle)
    return vehicle


def vehicle_by_name(name: str) -> Vehicle:
    """Return the named full vehicle of the library.

    Raises
    ------
    ValueError
        For an unknown name; the message lists the allowed names.

    Examples
    --------
    >>> VEHICLE_NAMES
    ('seed_crh380b', 'seed_crh380b_bilinear_lateral', 'manchester_benchmark_1')
    >>> car = vehicle_by_name("seed_crh380b")
    >>> car.carbody.mass_kg  # seed Table 2
    38884.0
    """
    return _load(name) if name in VEHICLE_NAMES else _load(_unknown(name))


def _unknown(name: str) -> str:
    allowed = ", ".join(repr(n) for n in VEHICLE_NAMES)
    raise ValueError(f"unknown vehicle {name!r}; allowed: {allowed}")


def seed_crh380b(*, bilinear_lateral_damper: bool = False) -> Vehicle:
    """The seed paper's CRH380B-type trailer car (``data/seed_crh380b*.toml``).

    ``bilinear_lateral_damper``: False, one linear secondary lateral damper of 40 kN s/m per
    bogie (P); True, 58.8 kN s/m below 0.1 m/s and 24.6 kN s/m above, in series with
    17.15 MN/m (P), integrated as a Maxwell element with an internal state.
    """
    return _load("seed_crh380b_bilinear_lateral" if bilinear_lateral_damper else "seed_crh380b")


def manchester_benchmark_1() -> Vehicle:
    """Manchester benchmark passenger vehicle 1 (``data/manchester_benchmark_1.toml``)."""
    return _load("manchester_benchmark_1")


#: The quarter cars of the library's full vehicles (the body over one bogie).
_QUARTER_CARS: dict[str, Callable[[], QuarterCar]] = {
    "seed_crh380b": lambda: quarter_car_from_vehicle(vehicle_by_name("seed_crh380b")),
    "manchester_benchmark_1": lambda: quarter_car_from_vehicle(
        vehicle_by_name("manchester_benchmark_1")
    ),
}
QUARTER_CAR_NAMES: tuple[str, ...] = tuple(_QUARTER_CARS)


def quarter_car_by_name(name: str) -> QuarterCar:
    """The quarter car of a named full vehicle; ValueError listing the allowed names."""
    if name not in _QUARTER_CARS:
        allowed = ", ".join(repr(n) for n in _QUARTER_CARS)
        raise ValueError(f"unknown quarter car {name!r}; allowed: {allowed}")
    return _QUARTER_CARS[name]()
