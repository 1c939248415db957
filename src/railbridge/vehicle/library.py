"""Named library of full (35-DOF) vehicles, each value with its source.

Source keys used below (shared ``reference/parameters.md`` §1 gives the full references):

- **S**: the seed paper, Table 2 (Velaro/CRH3/CRH380B geometry).
- **P**: published CRH380-type parameter sets collected in parameters.md §1.
- **A**: an assumption where no primary source was at hand; kept a parameter.

Names: ``"seed_crh380b"`` (the seed's vehicle, linear secondary lateral damper),
``"seed_crh380b_bilinear_lateral"`` (same, with the bilinear series-stiffness lateral damper
of parameters.md §1) and ``"manchester_benchmark_1"`` (Iwnicki 1998, vehicle 1).
"""

from __future__ import annotations

from collections.abc import Callable

from railbridge.vehicle.params import (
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

__all__ = [
    "VEHICLE_NAMES",
    "manchester_benchmark_1",
    "seed_crh380b",
    "vehicle_by_name",
]


def seed_crh380b(*, bilinear_lateral_damper: bool = False) -> Vehicle:
    """The seed paper's CRH380B-type trailer car (seed Table 2 + parameters.md §1).

    Parameters
    ----------
    bilinear_lateral_damper
        False: one linear secondary lateral damper of 40 kN s/m per bogie (P). True: the
        bilinear option, 58.8 kN s/m below 0.1 m/s and 24.6 kN s/m above, in series with
        17.15 MN/m (P), integrated as a Maxwell element with an internal state.
    """
    lateral_damper: LinearDamper | MaxwellDamper
    if bilinear_lateral_damper:
        lateral_damper = MaxwellDamper(
            law=PiecewiseLinearDamperLaw(
                knee_velocities_m_per_s=(0.1,), damping_N_s_per_m=(58.8e3, 24.6e3)
            ),
            series_stiffness_N_per_m=17.15e6,
        )
    else:
        lateral_damper = LinearDamper(damping_N_s_per_m=40e3)
    return Vehicle(
        name="seed_crh380b_bilinear_lateral" if bilinear_lateral_damper else "seed_crh380b",
        description=(
            "CRH380B-type trailer car of the seed paper (Table 2) with the suspension "
            "details of parameters.md §1"
        ),
        carbody=RigidBody(
            mass_kg=38884.0,  # S
            roll_inertia_kg_m2=125.9e3,  # S
            pitch_inertia_kg_m2=1905.3e3,  # S
            yaw_inertia_kg_m2=1797.9e3,  # S
            cog_height_m=1.6,  # P (range 1.5–1.7)
        ),
        bogie_frame=RigidBody(
            mass_kg=2200.0,  # S
            roll_inertia_kg_m2=1236.0,  # S
            pitch_inertia_kg_m2=1233.0,  # S
            yaw_inertia_kg_m2=2336.0,  # S
            cog_height_m=0.60,  # P
        ),
        wheelset=RigidBody(
            mass_kg=1517.0,  # S
            roll_inertia_kg_m2=693.0,  # S
            pitch_inertia_kg_m2=118.0,  # S
            yaw_inertia_kg_m2=693.0,  # S
            cog_height_m=0.46,  # S: axle centre = rolling radius
        ),
        primary=PrimarySuspension(
            longitudinal_stiffness_N_per_m=919.8e3,  # S (coil spring only)
            lateral_stiffness_N_per_m=919.8e3,  # S
            vertical_stiffness_N_per_m=886.5e3,  # S
            axle_box_longitudinal_stiffness_N_per_m=13.7e6,  # P (CRH380A-type, SIMPACK-tuned)
            axle_box_lateral_stiffness_N_per_m=5.5e6,  # P
            vertical_damping_N_s_per_m=15e3,  # P (10–20e3)
            half_lateral_span_m=1.0,  # P
            height_m=0.46,  # A: primary elements act at axle-centre height
        ),
        secondary=SecondarySuspension(
            longitudinal_stiffness_N_per_m=135e3,  # S
            lateral_stiffness_N_per_m=135e3,  # S
            vertical_stiffness_N_per_m=225e3,  # S
            vertical_damping_N_s_per_m=30e3,  # P (20–40e3), at the air-spring span (A)
            half_lateral_span_m=1.23,  # P
            height_m=0.9,  # P (≈ 0.9)
            anti_roll_bar_stiffness_N_m_per_rad=2.5e6,  # P (1.0–2.5e6)
            lateral_damper=lateral_damper,
            lateral_damper_height_m=0.75,  # A: between bogie CoG and air-spring plane
            yaw_damper=MaxwellDamper(
                law=PiecewiseLinearDamperLaw(
                    knee_velocities_m_per_s=(0.004,),  # P: 2.45e6 × 0.004 = 9.8 kN knee
                    damping_N_s_per_m=(2.45e6, 50e3),  # P
                ),
                series_stiffness_N_per_m=8.8e6,  # P
            ),
            yaw_damper_half_lateral_span_m=1.35,  # P
            bump_stop=BumpStop(
                deflections_m=(0.020, 0.026, 0.032, 0.038, 0.044, 0.048),  # P
                forces_N=(0.0, 2e3, 5e3, 11e3, 25.5e3, 49e3),  # P
                height_m=0.75,  # A: same level as the lateral damper
            ),
        ),
        geometry=VehicleGeometry(
            bogie_half_distance_m=17.375 / 2.0,  # S
            half_wheelbase_m=2.5 / 2.0,  # S
            wheel_radius_m=0.46,  # S (0.92 m rolling circle diameter)
            rolling_circle_half_distance_m=0.7465,  # P
            carbody_cog_offset_x_m=0.0,  # A: symmetric car
            carbody_cog_offset_y_m=0.0,  # A
        ),
        sources=(
            "seed paper Table 2 (S)",
            "shared reference/parameters.md §1 (P, A)",
        ),
    )


def manchester_benchmark_1() -> Vehicle:
    """Manchester benchmark passenger vehicle 1.

    Source: S. Iwnicki (1998), "Manchester benchmarks for rail vehicle simulation", Vehicle
    System Dynamics 30(3–4), 295–313, doi:10.1080/00423119808969454, vehicle 1 table.
    The paper itself was not at hand: the values were taken from two independent public
    transcriptions of that table (a 2D train–track code quoting the vertical set, and a 3D
    MATLAB vehicle-parameter file quoting the full set); they agree where they overlap and
    match the commonly quoted figures (32 t body, 2615 kg frames, 1813 kg wheelsets,
    1220/3884/31391 kN/m primary, 430/160 kN/m secondary, 19 m bogie spacing, 2.56 m
    wheelbase). Lower confidence (flagged A below): the air-spring height 0.8275 m and the
    bump-stop height 0.65 m, the bump-stop curve, and the rolling-circle half distance; the
    benchmark's secondary yaw (bending) stiffness of 10.5 kN m/rad per side and the primary
    lateral/longitudinal damping are not modelled. The benchmark vehicle has no yaw dampers.
    """
    return Vehicle(
        name="manchester_benchmark_1",
        description="Manchester benchmark vehicle 1 (Iwnicki 1998), passenger coach",
        carbody=RigidBody(
            mass_kg=32000.0,
            roll_inertia_kg_m2=56.8e3,
            pitch_inertia_kg_m2=1970e3,
            yaw_inertia_kg_m2=1970e3,
            cog_height_m=1.8,
        ),
        bogie_frame=RigidBody(
            mass_kg=2615.0,
            roll_inertia_kg_m2=1722.0,
            pitch_inertia_kg_m2=1476.0,
            yaw_inertia_kg_m2=3067.0,
            cog_height_m=0.6,
        ),
        wheelset=RigidBody(
            mass_kg=1813.0,
            roll_inertia_kg_m2=1120.0,
            pitch_inertia_kg_m2=112.0,
            yaw_inertia_kg_m2=1120.0,
            cog_height_m=0.46,
        ),
        primary=PrimarySuspension(
            longitudinal_stiffness_N_per_m=31391e3,
            lateral_stiffness_N_per_m=3884e3,
            vertical_stiffness_N_per_m=1220e3,
            axle_box_longitudinal_stiffness_N_per_m=0.0,  # included in the values above
            axle_box_lateral_stiffness_N_per_m=0.0,
            vertical_damping_N_s_per_m=4e3,
            half_lateral_span_m=1.0,
            height_m=0.46,  # A: at axle-centre height
        ),
        secondary=SecondarySuspension(
            longitudinal_stiffness_N_per_m=160e3,
            lateral_stiffness_N_per_m=160e3,
            vertical_stiffness_N_per_m=430e3,
            vertical_damping_N_s_per_m=20e3,
            half_lateral_span_m=1.0,
            height_m=0.8275,  # A (transcription only)
            anti_roll_bar_stiffness_N_m_per_rad=940e3,
            # 32 kN s/m per bogie side in the transcription; one element per bogie here.
            lateral_damper=LinearDamper(damping_N_s_per_m=2.0 * 32e3),
            lateral_damper_height_m=0.8275,  # A
            yaw_damper=None,
            yaw_damper_half_lateral_span_m=0.0,
            bump_stop=BumpStop(  # A: 25 mm clearance, progressive curve (transcription only)
                deflections_m=(0.025, 0.030, 0.035, 0.040, 0.045, 0.050, 0.055, 0.060, 0.065),
                forces_N=(0.0, 600.0, 1760.0, 3730.0, 6870.0, 11580.0, 17170.0, 29200.0, 230e3),
                height_m=0.65,
            ),
        ),
        geometry=VehicleGeometry(
            bogie_half_distance_m=9.5,
            half_wheelbase_m=1.28,
            wheel_radius_m=0.46,
            rolling_circle_half_distance_m=0.75,  # A: standard 1.5 m between rolling circles
            carbody_cog_offset_x_m=0.0,
            carbody_cog_offset_y_m=0.0,
        ),
        sources=(
            "Iwnicki S. (1998), Manchester benchmarks for rail vehicle simulation, "
            "Veh. Syst. Dyn. 30(3-4):295-313, doi:10.1080/00423119808969454 (via public "
            "transcriptions; see docstring for the values of lower confidence)",
        ),
    )


_LIBRARY: dict[str, Callable[[], Vehicle]] = {
    "seed_crh380b": seed_crh380b,
    "seed_crh380b_bilinear_lateral": lambda: seed_crh380b(bilinear_lateral_damper=True),
    "manchester_benchmark_1": manchester_benchmark_1,
}

VEHICLE_NAMES: tuple[str, ...] = tuple(_LIBRARY)
"""Names accepted by :func:`vehicle_by_name`."""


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
    try:
        factory = _LIBRARY[name]
    except KeyError:
        allowed = ", ".join(repr(n) for n in VEHICLE_NAMES)
        raise ValueError(f"unknown vehicle {name!r}; allowed: {allowed}") from None
    return factory()
