"""Frozen, validated parameter records of a rail vehicle (DESIGN §3.2, §7).

Every physical field carries its SI unit in its name. No field has a default: a vehicle is
always spelled out completely (the named library in :mod:`railbridge.vehicle.library` is the
one place where values are chosen, each with its source). Validation happens on construction
and raises :class:`ValueError` naming the record, the field, the value and what is allowed.

Heights (``*_height_m``) are measured upwards from the top of rail of level track in the
static equilibrium position; lateral positions are half spans (elements sit at ±span);
longitudinal positions follow from :class:`VehicleGeometry`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = [
    "BumpStop",
    "LinearDamper",
    "MaxwellDamper",
    "PiecewiseLinearDamperLaw",
    "PrimarySuspension",
    "RigidBody",
    "SecondarySuspension",
    "Vehicle",
    "VehicleGeometry",
]


def _check(record: object, field: str, value: float, *, allowed: str, ok: bool) -> None:
    """Raise a one-line ValueError unless ``ok`` (and the value is finite)."""
    if not ok or not math.isfinite(value):
        raise ValueError(
            f"{type(record).__name__}.{field} = {value!r} is invalid; allowed: {allowed}"
        )


def _positive(record: object, field: str) -> None:
    value = getattr(record, field)
    _check(record, field, value, allowed="> 0", ok=value > 0.0)


def _non_negative(record: object, field: str) -> None:
    value = getattr(record, field)
    _check(record, field, value, allowed=">= 0", ok=value >= 0.0)


@dataclass(frozen=True)
class RigidBody:
    """Mass, principal inertias about the centre of gravity, and CoG height above the rail.

    The body's principal axes are taken parallel to the track axes x, y, z (small angles),
    which makes the mass matrix diagonal.
    """

    mass_kg: float
    roll_inertia_kg_m2: float
    pitch_inertia_kg_m2: float
    yaw_inertia_kg_m2: float
    cog_height_m: float

    def __post_init__(self) -> None:
        for name in ("mass_kg", "roll_inertia_kg_m2", "pitch_inertia_kg_m2"):
            _positive(self, name)
        _positive(self, "yaw_inertia_kg_m2")
        _positive(self, "cog_height_m")


@dataclass(frozen=True)
class PiecewiseLinearDamperLaw:
    """Odd, continuous, piecewise-linear damper force–velocity law F(v).

    For 0 ≤ |v| the slope is ``damping_N_s_per_m[k]`` on the k-th velocity segment, the
    segments being separated by ``knee_velocities_m_per_s`` (increasing, > 0). With one knee
    this is the usual bilinear hydraulic damper (blow-off valve): F = c₀ v up to the knee
    v₁, then F = c₀ v₁ + c₁ (v − v₁). F(−v) = −F(v).
    """

    knee_velocities_m_per_s: tuple[float, ...]
    damping_N_s_per_m: tuple[float, ...]

    def __post_init__(self) -> None:
        knees, slopes = self.knee_velocities_m_per_s, self.damping_N_s_per_m
        if len(slopes) != len(knees) + 1:
            raise ValueError(
                f"PiecewiseLinearDamperLaw needs len(damping_N_s_per_m) = "
                f"len(knee_velocities_m_per_s) + 1, got {len(slopes)} and {len(knees)}"
            )
        for k, v in enumerate(knees):
            previous = knees[k - 1] if k else 0.0
            _check(self, "knee_velocities_m_per_s", v, allowed="increasing, > 0", ok=v > previous)
        for c in slopes:
            _check(self, "damping_N_s_per_m", c, allowed="each > 0", ok=c > 0.0)

    @property
    def knee_forces_N(self) -> tuple[float, ...]:
        """Force at each knee velocity, F(v_k) (cumulative sum over segments)."""
        forces, force, v_prev = [], 0.0, 0.0
        for v, c in zip(self.knee_velocities_m_per_s, self.damping_N_s_per_m, strict=False):
            force += c * (v - v_prev)
            forces.append(force)
            v_prev = v
        return tuple(forces)


@dataclass(frozen=True)
class LinearDamper:
    """A linear viscous damper, F = c v."""

    damping_N_s_per_m: float

    def __post_init__(self) -> None:
        _non_negative(self, "damping_N_s_per_m")


@dataclass(frozen=True)
class MaxwellDamper:
    """A damper with law F_d(v) in series with a spring k_s (rubber end mounts, oil).

    Both carry the same force: F = k_s s = F_d(ḋ), with s the spring deflection and d the
    damper stroke, s + d = Δ the element elongation (series-stiffness damper model, e.g.
    Bruni et al. 2011, "Modelling of suspension components in a rail vehicle dynamics
    context", Veh. Syst. Dyn. 49(7)).
    """

    law: PiecewiseLinearDamperLaw
    series_stiffness_N_per_m: float

    def __post_init__(self) -> None:
        _positive(self, "series_stiffness_N_per_m")


@dataclass(frozen=True)
class BumpStop:
    """Lateral bump stop between carbody and bogie frame: free gap, then a piecewise curve.

    ``deflections_m`` are absolute relative lateral displacements (carbody − bogie frame at
    the stop), increasing, the first equal to the free gap with force 0; ``forces_N`` the
    force at each. Between points the force is interpolated linearly; beyond the last point
    it is extrapolated with the last segment's slope. The law is odd in the deflection.
    """

    deflections_m: tuple[float, ...]
    forces_N: tuple[float, ...]
    height_m: float

    def __post_init__(self) -> None:
        d, f = self.deflections_m, self.forces_N
        if len(d) != len(f) or len(d) < 2:
            raise ValueError(
                "BumpStop needs deflections_m and forces_N of equal length >= 2, got "
                f"{len(d)} and {len(f)}"
            )
        _check(self, "deflections_m", d[0], allowed="first value (the gap) >= 0", ok=d[0] >= 0)
        _check(self, "forces_N", f[0], allowed="first value 0 (force at the gap)", ok=f[0] == 0)
        for k in range(1, len(d)):
            _check(self, "deflections_m", d[k], allowed="strictly increasing", ok=d[k] > d[k - 1])
            _check(self, "forces_N", f[k], allowed="strictly increasing", ok=f[k] > f[k - 1])
        _positive(self, "height_m")

    @property
    def gap_m(self) -> float:
        """Free lateral clearance before the stop engages."""
        return self.deflections_m[0]


@dataclass(frozen=True)
class PrimarySuspension:
    """Primary suspension per axle box (wheelset to bogie frame), two boxes per wheelset.

    The coil spring (x, y, z) acts in parallel with the axle-box positioning node (x, y);
    a vertical damper sits beside each box. All act at ``height_m`` above rail, at
    y = ±``half_lateral_span_m``, at the axle's longitudinal position.
    """

    longitudinal_stiffness_N_per_m: float
    lateral_stiffness_N_per_m: float
    vertical_stiffness_N_per_m: float
    axle_box_longitudinal_stiffness_N_per_m: float
    axle_box_lateral_stiffness_N_per_m: float
    vertical_damping_N_s_per_m: float
    half_lateral_span_m: float
    height_m: float

    def __post_init__(self) -> None:
        for name in (
            "longitudinal_stiffness_N_per_m",
            "lateral_stiffness_N_per_m",
            "vertical_stiffness_N_per_m",
            "half_lateral_span_m",
            "height_m",
        ):
            _positive(self, name)
        for name in (
            "axle_box_longitudinal_stiffness_N_per_m",
            "axle_box_lateral_stiffness_N_per_m",
            "vertical_damping_N_s_per_m",
        ):
            _non_negative(self, name)


@dataclass(frozen=True)
class SecondarySuspension:
    """Secondary suspension (bogie frame to carbody).

    Per bogie side: an air spring (x, y, z stiffness) and a vertical damper at
    y = ±``half_lateral_span_m`` and ``height_m`` (air-spring plane). Per bogie: an anti-roll
    bar (torsional, relative roll carbody − bogie), one lateral damper at the bogie centre,
    optionally one lateral bump stop at the bogie centre. Per bogie side: optionally a yaw
    damper (longitudinal, at y = ±``yaw_damper_half_lateral_span_m``).
    """

    longitudinal_stiffness_N_per_m: float
    lateral_stiffness_N_per_m: float
    vertical_stiffness_N_per_m: float
    vertical_damping_N_s_per_m: float
    half_lateral_span_m: float
    height_m: float
    anti_roll_bar_stiffness_N_m_per_rad: float
    lateral_damper: LinearDamper | MaxwellDamper
    lateral_damper_height_m: float
    yaw_damper: MaxwellDamper | None
    yaw_damper_half_lateral_span_m: float
    bump_stop: BumpStop | None

    def __post_init__(self) -> None:
        for name in (
            "longitudinal_stiffness_N_per_m",
            "lateral_stiffness_N_per_m",
            "vertical_stiffness_N_per_m",
            "half_lateral_span_m",
            "height_m",
            "lateral_damper_height_m",
        ):
            _positive(self, name)
        if self.yaw_damper is not None:
            # Without yaw dampers the span is unused; with them it must be a real lever arm.
            _positive(self, "yaw_damper_half_lateral_span_m")
        else:
            _non_negative(self, "yaw_damper_half_lateral_span_m")
        _non_negative(self, "vertical_damping_N_s_per_m")
        _non_negative(self, "anti_roll_bar_stiffness_N_m_per_rad")


@dataclass(frozen=True)
class VehicleGeometry:
    """Longitudinal layout, wheels and the carbody CoG offset.

    Bogie centres at x = ±``bogie_half_distance_m`` from the car centre, axles at
    ±``half_wheelbase_m`` from their bogie centre (x forward). The carbody CoG may be offset
    from the car centre by (``carbody_cog_offset_x_m``, ``carbody_cog_offset_y_m``), which
    makes the static wheel loads unequal.
    """

    bogie_half_distance_m: float
    half_wheelbase_m: float
    wheel_radius_m: float
    rolling_circle_half_distance_m: float
    carbody_cog_offset_x_m: float
    carbody_cog_offset_y_m: float

    def __post_init__(self) -> None:
        for name in (
            "bogie_half_distance_m",
            "half_wheelbase_m",
            "wheel_radius_m",
            "rolling_circle_half_distance_m",
        ):
            _positive(self, name)
        _check(
            self,
            "half_wheelbase_m",
            self.half_wheelbase_m,
            allowed="< bogie_half_distance_m (the bogies must not overlap)",
            ok=self.half_wheelbase_m < self.bogie_half_distance_m,
        )
        for name in ("carbody_cog_offset_x_m", "carbody_cog_offset_y_m"):
            _check(self, name, getattr(self, name), allowed="finite", ok=True)
        _check(
            self,
            "carbody_cog_offset_x_m",
            self.carbody_cog_offset_x_m,
            allowed="|offset| < bogie_half_distance_m (CoG between the bogies)",
            ok=abs(self.carbody_cog_offset_x_m) < self.bogie_half_distance_m,
        )

    @property
    def overall_axle_span_m(self) -> float:
        """Distance from the first to the last axle of one car."""
        return 2.0 * (self.bogie_half_distance_m + self.half_wheelbase_m)


@dataclass(frozen=True)
class Vehicle:
    """One rail vehicle: carbody, two bogie frames, four wheelsets and their suspensions."""

    name: str
    description: str
    carbody: RigidBody
    bogie_frame: RigidBody
    wheelset: RigidBody
    primary: PrimarySuspension
    secondary: SecondarySuspension
    geometry: VehicleGeometry
    sources: tuple[str, ...]

    def __post_init__(self) -> None:
        if not self.name:
            raise ValueError("Vehicle.name is empty; allowed: a non-empty identifier")
        radius = self.geometry.wheel_radius_m
        _check(
            self,
            "wheelset.cog_height_m",
            self.wheelset.cog_height_m,
            allowed=f"equal to geometry.wheel_radius_m = {radius} (axle centre on level track)",
            ok=math.isclose(self.wheelset.cog_height_m, radius, rel_tol=1e-9),
        )
        heights = (
            ("bogie_frame.cog_height_m", self.bogie_frame.cog_height_m),
            ("secondary.height_m", self.secondary.height_m),
            ("carbody.cog_height_m", self.carbody.cog_height_m),
        )
        for name, value in heights:
            _check(self, name, value, allowed=f"> wheel radius {radius} m", ok=value > radius)

    @property
    def mass_kg(self) -> float:
        """Total mass of the vehicle (carbody, 2 bogie frames, 4 wheelsets)."""
        return self.carbody.mass_kg + 2.0 * self.bogie_frame.mass_kg + 4.0 * self.wheelset.mass_kg
