"""Vehicle definitions as data: spec records (vehicle files) to vehicle objects and back.

:func:`vehicle_from_spec` turns a validated vehicle definition
(:mod:`railbridge.params.vehicle_schema`) into the object its train model runs: a
:class:`~railbridge.vehicle.records.Vehicle`, a :class:`~railbridge.vehicle.simple.SprungMass`
or a :class:`~railbridge.vehicle.simple.MovingForceTrain`. :func:`vehicle_definition` goes the
other way; the two are inverse (tested). Names are resolved in
:mod:`railbridge.vehicle.catalog`.
"""

from __future__ import annotations

from typing import Any

from railbridge.errors import InputError
from railbridge.params.vehicle_schema import (
    FullVehicleSpec,
    MovingForceSpec,
    SprungMassSpec,
    vehicle_spec_from_dict,
)
from railbridge.vehicle.records import (
    BumpStop,
    LinearDamper,
    MaxwellDamper,
    PiecewiseLinearDamperLaw,
    PrimarySuspension,
    RigidBody,
    SecondarySuspension,
    Vehicle,
    VehicleGeometry,
)
from railbridge.vehicle.simple import MovingForceTrain, SprungMass

__all__ = ["check_definition", "vehicle_definition", "vehicle_from_spec"]


def _maxwell(spec: Any) -> MaxwellDamper:
    return MaxwellDamper(
        law=PiecewiseLinearDamperLaw(
            knee_velocities_m_per_s=tuple(spec.knee_velocities_m_per_s),
            damping_N_s_per_m=tuple(spec.damping_N_s_per_m),
        ),
        series_stiffness_N_per_m=spec.series_stiffness_N_per_m,
    )


def _body(spec: Any) -> RigidBody:
    return RigidBody(**spec.model_dump())


def _full(spec: FullVehicleSpec) -> Vehicle:
    sec = spec.secondary
    lateral: LinearDamper | MaxwellDamper
    if sec.lateral_damper.type == "linear":
        lateral = LinearDamper(damping_N_s_per_m=sec.lateral_damper.damping_N_s_per_m)
    else:
        lateral = _maxwell(sec.lateral_damper)
    plain = sec.model_dump(exclude={"lateral_damper", "yaw_damper", "bump_stop"})
    bump = sec.bump_stop
    return Vehicle(
        name=spec.name,
        description=spec.description,
        carbody=_body(spec.carbody),
        bogie_frame=_body(spec.bogie_frame),
        wheelset=_body(spec.wheelset),
        primary=PrimarySuspension(**spec.primary.model_dump()),
        secondary=SecondarySuspension(
            **plain,
            lateral_damper=lateral,
            yaw_damper=_maxwell(sec.yaw_damper) if sec.yaw_damper is not None else None,
            bump_stop=(
                BumpStop(tuple(bump.deflections_m), tuple(bump.forces_N), bump.height_m)
                if bump is not None
                else None
            ),
        ),
        geometry=VehicleGeometry(**spec.geometry.model_dump()),
        sources=tuple(spec.sources),
    )


def vehicle_from_spec(spec: Any) -> Vehicle | SprungMass | MovingForceTrain:
    """The vehicle object of a validated vehicle definition.

    Raises
    ------
    ValueError
        A combination the object refuses (for instance a wheelset CoG height other than the
        wheel radius), naming the field.
    """
    if isinstance(spec, FullVehicleSpec):
        return _full(spec)
    if isinstance(spec, SprungMassSpec):
        return SprungMass(
            spec.name,
            spec.sprung_mass_kg,
            spec.stiffness_N_per_m,
            spec.damping_N_s_per_m,
            spec.unsprung_mass_kg,
        )
    if isinstance(spec, MovingForceSpec):
        return MovingForceTrain(spec.name, tuple(spec.axle_offsets_m), tuple(spec.axle_loads_N))
    raise TypeError(f"not a vehicle definition: {spec!r}")


def _damper_table(damper: LinearDamper | MaxwellDamper) -> dict[str, Any]:
    if isinstance(damper, LinearDamper):
        return {"type": "linear", "damping_N_s_per_m": damper.damping_N_s_per_m}
    return {
        "type": "maxwell",
        "knee_velocities_m_per_s": list(damper.law.knee_velocities_m_per_s),
        "damping_N_s_per_m": list(damper.law.damping_N_s_per_m),
        "series_stiffness_N_per_m": damper.series_stiffness_N_per_m,
    }


def vehicle_definition(obj: Vehicle | SprungMass | MovingForceTrain) -> dict[str, Any]:
    """The vehicle-file table of a vehicle object (``vehicle_from_spec`` inverts it)."""
    head: dict[str, Any] = {"schema_version": 1}
    if isinstance(obj, SprungMass):
        return {
            **head,
            "kind": "sprung_mass",
            "name": obj.name,
            "sprung_mass_kg": obj.sprung_mass_kg,
            "stiffness_N_per_m": obj.stiffness_N_per_m,
            "damping_N_s_per_m": obj.damping_N_s_per_m,
            "unsprung_mass_kg": obj.unsprung_mass_kg,
        }
    if isinstance(obj, MovingForceTrain):
        return {
            **head,
            "kind": "moving_force",
            "name": obj.name,
            "axle_offsets_m": [float(x) for x in obj.axle_offsets_m],
            "axle_loads_N": [float(p) for p in obj.axle_loads_N],
        }
    sec = obj.secondary
    secondary: dict[str, Any] = {
        "longitudinal_stiffness_N_per_m": sec.longitudinal_stiffness_N_per_m,
        "lateral_stiffness_N_per_m": sec.lateral_stiffness_N_per_m,
        "vertical_stiffness_N_per_m": sec.vertical_stiffness_N_per_m,
        "vertical_damping_N_s_per_m": sec.vertical_damping_N_s_per_m,
        "half_lateral_span_m": sec.half_lateral_span_m,
        "height_m": sec.height_m,
        "anti_roll_bar_stiffness_N_m_per_rad": sec.anti_roll_bar_stiffness_N_m_per_rad,
        "lateral_damper_height_m": sec.lateral_damper_height_m,
        "yaw_damper_half_lateral_span_m": sec.yaw_damper_half_lateral_span_m,
        "lateral_damper": _damper_table(sec.lateral_damper),
    }
    if sec.yaw_damper is not None:
        secondary["yaw_damper"] = _damper_table(sec.yaw_damper)
    if sec.bump_stop is not None:
        b = sec.bump_stop
        secondary["bump_stop"] = {
            "deflections_m": list(b.deflections_m),
            "forces_N": list(b.forces_N),
            "height_m": b.height_m,
        }

    def fields(record: Any) -> dict[str, Any]:
        return {k: getattr(record, k) for k in record.__dataclass_fields__}

    return {
        **head,
        "kind": "full",
        "name": obj.name,
        "description": obj.description,
        "sources": list(obj.sources),
        "carbody": fields(obj.carbody),
        "bogie_frame": fields(obj.bogie_frame),
        "wheelset": fields(obj.wheelset),
        "primary": fields(obj.primary),
        "secondary": secondary,
        "geometry": fields(obj.geometry),
    }


def check_definition(data: dict[str, Any], *, source: str) -> Any:
    """Validate a definition and build its object once; a refusal is one ``InputError`` line."""
    spec = vehicle_spec_from_dict(data, source=source)
    try:
        vehicle_from_spec(spec)
    except ValueError as exc:
        raise InputError(f"{source}: {exc}") from None
    return spec
