"""Vehicle files: a user's own vehicle as a TOML file, validated as strictly as a scenario.

A vehicle file has ``schema_version = 1``, a ``kind`` and every parameter with its SI unit
in the key (docs/vehicle.md lists them all):

* ``kind = "full"``: the 35-DOF vehicle (:class:`railbridge.vehicle.records.Vehicle`): tables
  ``[carbody]``, ``[bogie_frame]``, ``[wheelset]`` (mass, inertias, CoG height),
  ``[primary]``, ``[secondary]`` with its lateral damper (``type = "linear"`` or
  ``"maxwell"``), optional yaw damper (Maxwell) and optional bump stop, and ``[geometry]``;
* ``kind = "sprung_mass"``: mass M on a spring k and damper c (Yang & Yau's moving sprung
  mass), one per car;
* ``kind = "moving_force"``: constant axle loads at given offsets behind the leading axle,
  the whole train (``train.n_cars`` does not repeat it).

A scenario's ``[train] vehicle`` names a library vehicle, a vehicle file (a path relative to
the scenario file) or holds the definition inline (``[train.vehicle]``); the resolved
scenario stored in a result always holds a file's definition inline, so the result alone
can re-run its case.
"""

from __future__ import annotations

import itertools
import json
from enum import StrEnum
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, TypeAdapter, ValidationError, model_validator

from railbridge.errors import InputError
from railbridge.params.base import NonNegativeFloat, PositiveFloat, _Record
from railbridge.params.reading import error_line, read_toml

__all__ = [
    "FullVehicleSpec",
    "MovingForceSpec",
    "SprungMassSpec",
    "VehicleKind",
    "VehicleSpec",
    "load_vehicle_file",
    "vehicle_spec_from_dict",
]

Name = Annotated[str, Field(min_length=1, max_length=200)]


class RigidBodySpec(_Record):
    """A rigid body: mass, principal inertias about its CoG, CoG height above the rail."""

    mass_kg: PositiveFloat
    roll_inertia_kg_m2: PositiveFloat
    pitch_inertia_kg_m2: PositiveFloat
    yaw_inertia_kg_m2: PositiveFloat
    cog_height_m: PositiveFloat


class PrimarySpec(_Record):
    """Primary suspension per axle box (two a wheelset)."""

    longitudinal_stiffness_N_per_m: PositiveFloat
    lateral_stiffness_N_per_m: PositiveFloat
    vertical_stiffness_N_per_m: PositiveFloat
    axle_box_longitudinal_stiffness_N_per_m: NonNegativeFloat
    axle_box_lateral_stiffness_N_per_m: NonNegativeFloat
    vertical_damping_N_s_per_m: NonNegativeFloat
    half_lateral_span_m: PositiveFloat
    height_m: PositiveFloat


class LinearDamperSpec(_Record):
    """A linear viscous damper, F = c v."""

    type: Literal["linear"]
    damping_N_s_per_m: NonNegativeFloat


class MaxwellDamperSpec(_Record):
    """A piecewise-linear damper F(v) in series with a spring (docs/vehicle.md)."""

    type: Literal["maxwell"] = "maxwell"
    knee_velocities_m_per_s: tuple[PositiveFloat, ...]
    damping_N_s_per_m: tuple[PositiveFloat, ...]
    series_stiffness_N_per_m: PositiveFloat

    @model_validator(mode="after")
    def _segments(self) -> MaxwellDamperSpec:
        if len(self.damping_N_s_per_m) != len(self.knee_velocities_m_per_s) + 1:
            raise ValueError(
                f"damping_N_s_per_m has {len(self.damping_N_s_per_m)} slopes and "
                f"knee_velocities_m_per_s {len(self.knee_velocities_m_per_s)} knees; allowed: "
                "one slope more than knees"
            )
        knees = self.knee_velocities_m_per_s
        if any(b <= a for a, b in itertools.pairwise(knees)):
            raise ValueError(f"knee_velocities_m_per_s = {list(knees)}; allowed: increasing")
        return self


class BumpStopSpec(_Record):
    """Lateral bump stop: free gap (first deflection, force 0), then a piecewise curve."""

    deflections_m: tuple[NonNegativeFloat, ...]
    forces_N: tuple[NonNegativeFloat, ...]
    height_m: PositiveFloat

    @model_validator(mode="after")
    def _curve(self) -> BumpStopSpec:
        d, f = self.deflections_m, self.forces_N
        if len(d) != len(f) or len(d) < 2:
            raise ValueError(
                f"deflections_m has {len(d)} points and forces_N {len(f)}; allowed: as many "
                "of each, at least 2"
            )
        if f[0] != 0.0:
            raise ValueError(f"forces_N[1] = {f[0]}; allowed: 0 (the force at the gap)")
        if any(b <= a for a, b in itertools.pairwise(d)) or any(
            b <= a for a, b in itertools.pairwise(f)
        ):
            raise ValueError("deflections_m and forces_N; allowed: both strictly increasing")
        return self


class SecondarySpec(_Record):
    """Secondary suspension: air springs, vertical dampers, anti-roll bar, lateral damper,
    optional yaw dampers and bump stop."""

    longitudinal_stiffness_N_per_m: PositiveFloat
    lateral_stiffness_N_per_m: PositiveFloat
    vertical_stiffness_N_per_m: PositiveFloat
    vertical_damping_N_s_per_m: NonNegativeFloat
    half_lateral_span_m: PositiveFloat
    height_m: PositiveFloat
    anti_roll_bar_stiffness_N_m_per_rad: NonNegativeFloat
    lateral_damper: Annotated[LinearDamperSpec | MaxwellDamperSpec, Field(discriminator="type")]
    lateral_damper_height_m: PositiveFloat
    yaw_damper: MaxwellDamperSpec | None = None
    yaw_damper_half_lateral_span_m: NonNegativeFloat
    bump_stop: BumpStopSpec | None = None

    @model_validator(mode="after")
    def _yaw_lever(self) -> SecondarySpec:
        if self.yaw_damper is not None and self.yaw_damper_half_lateral_span_m <= 0.0:
            raise ValueError(
                f"yaw_damper_half_lateral_span_m = {self.yaw_damper_half_lateral_span_m}; "
                "allowed: > 0 with a [secondary.yaw_damper]"
            )
        return self


class GeometrySpec(_Record):
    """Longitudinal layout, wheels and the carbody CoG offset."""

    bogie_half_distance_m: PositiveFloat
    half_wheelbase_m: PositiveFloat
    wheel_radius_m: PositiveFloat
    rolling_circle_half_distance_m: PositiveFloat
    carbody_cog_offset_x_m: float
    carbody_cog_offset_y_m: float


class _VehicleHead(_Record):
    """The keys every vehicle file has (docs/vehicle.md)."""

    schema_version: Literal[1]
    kind: str  # each kind narrows it to its Literal (and keeps its place, second)
    name: Name
    description: str = ""
    sources: tuple[str, ...] = ()


class FullVehicleSpec(_VehicleHead):
    """``kind = "full"``: the 35-DOF vehicle (carbody, two bogies, four wheelsets)."""

    kind: Literal["full"]
    carbody: RigidBodySpec
    bogie_frame: RigidBodySpec
    wheelset: RigidBodySpec
    primary: PrimarySpec
    secondary: SecondarySpec
    geometry: GeometrySpec


class SprungMassSpec(_VehicleHead):
    """``kind = "sprung_mass"``: a mass on a spring and damper over a massless wheel."""

    kind: Literal["sprung_mass"]
    sprung_mass_kg: PositiveFloat
    stiffness_N_per_m: PositiveFloat
    damping_N_s_per_m: NonNegativeFloat
    # the sprung-mass model's wheel is massless (its contact force is k Δz + c Δż + M g); an
    # unsprung mass would need its own contact law: use kind = "full" for that
    unsprung_mass_kg: Annotated[float, Field(ge=0.0, le=0.0)] = 0.0


class MovingForceSpec(_VehicleHead):
    """``kind = "moving_force"``: constant axle loads at offsets behind the leading axle."""

    kind: Literal["moving_force"]
    axle_offsets_m: Annotated[tuple[Annotated[float, Field(le=0.0)], ...], Field(min_length=1)]
    axle_loads_N: Annotated[tuple[PositiveFloat, ...], Field(min_length=1)]

    @model_validator(mode="after")
    def _axles(self) -> MovingForceSpec:
        offsets = self.axle_offsets_m
        if len(offsets) != len(self.axle_loads_N):
            raise ValueError(
                f"axle_offsets_m has {len(offsets)} axles and axle_loads_N "
                f"{len(self.axle_loads_N)}; allowed: one load per axle"
            )
        if offsets[0] != 0.0 or any(b > a for a, b in itertools.pairwise(offsets)):
            raise ValueError(
                f"axle_offsets_m = {list(offsets[:4])}...; allowed: 0 first (the leading axle), "
                "then not increasing (behind it)"
            )
        return self


VehicleSpec = Annotated[
    FullVehicleSpec | SprungMassSpec | MovingForceSpec, Field(discriminator="kind")
]
_ADAPTER: TypeAdapter[Any] = TypeAdapter(VehicleSpec)


class VehicleKind(StrEnum):
    """What a vehicle is, as a vehicle file's ``kind`` names it.

    Not a train model: ``train.model`` says how a run treats the train, the kind what the
    vehicle object holds (a moving-force run also takes a full vehicle's static axle loads).
    The values are the file format's (a contract); the one table of what each kind means is
    :data:`railbridge.vehicle.catalog.VEHICLE_KINDS`.
    """

    FULL = "full"  # the 35-DOF car (carbody, two bogies, four wheelsets)
    SPRUNG_MASS = "sprung_mass"  # a mass on a spring and damper over a massless wheel
    AXLE_LOADS = "moving_force"  # constant axle loads at fixed offsets (HSLM-A, a file)


KINDS = tuple(k.value for k in VehicleKind)


def vehicle_spec_from_dict(data: dict[str, Any], *, source: str) -> Any:
    """Validate a vehicle definition (as read from TOML) into its spec record.

    Raises
    ------
    InputError
        One line naming ``source``, the key, the value and what is allowed.
    """
    if not isinstance(data, dict):
        raise InputError(f"{source}: a vehicle definition must be a table, got {data!r}")
    if "schema_version" not in data:
        raise InputError(f"{source}: missing key 'schema_version'; allowed: schema_version = 1")
    kind = data.get("kind")
    if kind not in KINDS:
        raise InputError(f"{source}: kind = {kind!r}; allowed: {', '.join(KINDS)}")
    try:
        # JSON mode, as for scenarios: strict types, arrays accepted for tuples
        return _ADAPTER.validate_json(json.dumps(data))
    except ValidationError as exc:
        # pydantic puts the discriminator tag first in each location: skip it
        tagged = exc.errors(include_url=False)[0]["loc"][:1] == (kind,)
        line = error_line(source, exc, data, skip=int(tagged), schema=None, what="vehicle")
        raise InputError(line) from None


def load_vehicle_file(path: str | Path) -> Any:
    """Read and validate a vehicle TOML file into its spec record (one-line errors)."""
    return vehicle_spec_from_dict(read_toml(path, "vehicle"), source=str(path))
