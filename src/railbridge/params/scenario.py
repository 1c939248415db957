"""Frozen, validated scenario records (DESIGN §5).

A scenario is one TOML document with ``schema_version = 1`` and the tables ``[run]``,
``[train]``, ``[track]``, ``[bridge]``, ``[bearings]``, ``[irregularity]`` plus ``[[damage]]``
entries. Every physical key carries its SI unit in its name. The records below carry no
defaults for physical quantities: the single source of default values is the built-in
``default_scenario.toml`` (see :mod:`railbridge.params.loading`), which a user file is merged
over, so the resolved scenario that a result stores is always complete and explicit.

Validation is strict: unknown keys, wrong types (a string where a number belongs) and values
outside their physical range are errors.
"""

from __future__ import annotations

from enum import StrEnum
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from railbridge.params.base import Fraction, NonNegativeFloat, PoissonRatio, PositiveFloat, _Record
from railbridge.params.units import m_per_s
from railbridge.params.vehicle_schema import VehicleSpec

__all__ = [
    "BallastConfig",
    "BearingLaw",
    "BearingsConfig",
    "BridgeConfig",
    "CarEntry",
    "DamageEntry",
    "DefectEntry",
    "IrregularityConfig",
    "IrregularitySpectrum",
    "ReferenceFrequencyMode",
    "RunConfig",
    "Scenario",
    "SecondTrackConfig",
    "TrackConfig",
    "TrackModel",
    "TrainConfig",
    "TrainEntry",
    "TrainModel",
    "TravelDirection",
]


class TrainModel(StrEnum):
    """Level of the vehicle model (DESIGN §5); the simple ones are verification cases."""

    FULL = "full"
    SPRUNG_MASS = "sprung_mass"
    MOVING_FORCE = "moving_force"


class TrackModel(StrEnum):
    """Track model: slab track, ballasted track, or none (wheels act on the girder)."""

    SLAB = "slab"
    BALLASTED = "ballasted"
    NONE = "none"


class TravelDirection(StrEnum):
    """Which way a train runs along the bridge (x: from the first girder to the last)."""

    POSITIVE = "+x"
    NEGATIVE = "-x"

    @property
    def sign(self) -> int:
        """+1 or −1: the sign of the train's velocity along x."""
        return 1 if self is TravelDirection.POSITIVE else -1


class BearingLaw(StrEnum):
    """Damping law of the damaged bearing (DESIGN §3.1)."""

    LOOP = "loop"  # energy-equivalent elliptical loop, seed eq 2
    SLOPE_ANGLE = "slope_angle"  # the seed's literal closed form, eq 13
    LINEAR = "linear"  # the "traditional linear model", seed eq 14


class ReferenceFrequencyMode(StrEnum):
    """How the loop law picks the circular frequency ω of its reference loop."""

    CAR_PASSAGE = "car_passage"  # ω = 2π v / L_car, the dominant loading frequency
    FIXED = "fixed"  # ω = bearings.reference_frequency_rad_per_s


class IrregularitySpectrum(StrEnum):
    """Track irregularity spectrum (verification.md §5)."""

    GERMAN_LOW = "german_low"
    GERMAN_HIGH = "german_high"
    CHINESE_BALLASTLESS = "chinese_ballastless"
    NONE = "none"
    FILE = "file"  # a measured profile, irregularity.file


class RunConfig(_Record):
    """``[run]``: time stepping, output sampling and the random seed."""

    time_step_s: PositiveFloat
    seed: Annotated[int, Field(ge=0, lt=2**63)]
    lead_in_length_m: NonNegativeFloat
    run_out_time_s: NonNegativeFloat
    output_interval_s: PositiveFloat
    # "en1990": the deck acceleration up to max(30 Hz, 1.5 f1, f3); "none": raw (to compare)
    deck_acceleration_filter: Literal["en1990", "none"]
    # "full": every DOF of the structure; "reduced": rails kept, the rest in Craig–Bampton
    # modes; "auto" (the default): the reduced structure, on any number of spans
    structure: Literal["auto", "full", "reduced"]
    reduced_cutoff_frequency_Hz: PositiveFloat

    @model_validator(mode="after")
    def _output_not_finer_than_step(self) -> RunConfig:
        if self.output_interval_s < self.time_step_s:
            raise ValueError(
                f"output_interval_s = {self.output_interval_s} is below time_step_s = "
                f"{self.time_step_s}; allowed: output_interval_s >= time_step_s"
            )
        return self


class CarEntry(_Record):
    """One ``[[train.cars]]`` entry: ``count`` cars of one vehicle, in order from the front."""

    vehicle: Annotated[str, Field(min_length=1)] | VehicleSpec
    count: Annotated[int, Field(ge=1, le=64)]
    car_length_m: PositiveFloat | None = None  # default: train.car_length_m


class TrainConfig(_Record):
    """``[train]``: vehicle model, formation and speed.

    A formation of different cars is given by ``[[train.cars]]`` entries; ``n_cars`` and
    ``vehicle`` then follow from them (the loader sets them to the total and the first car).
    """

    model: TrainModel
    # a library name, or (resolved from a file path by the loader) the definition inline
    vehicle: Annotated[str, Field(min_length=1)] | VehicleSpec
    n_cars: Annotated[int, Field(ge=1, le=64)]
    speed_km_per_h: Annotated[float, Field(gt=0.0, le=600.0)]
    car_length_m: PositiveFloat
    wheel_tread: Literal["conical", "worn"]
    equivalent_conicity: Annotated[float, Field(ge=0.0, le=1.0)]
    contact_angle_rad: Annotated[float, Field(ge=0.0, lt=1.0)]
    contact_angle_gradient_per_m: NonNegativeFloat
    flange_clearance_m: PositiveFloat
    flange_stiffness_N_per_m: PositiveFloat
    friction_coefficient: Annotated[float, Field(gt=0.0, le=1.0)]
    cars: tuple[CarEntry, ...] = ()
    # train 1's track and direction on a double-track deck (absent: track 1, "+x")
    track: Annotated[int, Field(ge=1, le=2)] | None = None
    direction: TravelDirection | None = None

    @property
    def track_number(self) -> int:
        """The track train 1 runs on (1 unless ``track`` says 2)."""
        return 1 if self.track is None else self.track

    @property
    def direction_sign(self) -> int:
        """+1 (``"+x"``, the default) or −1 (``"-x"``)."""
        return 1 if self.direction is None else self.direction.sign

    @model_validator(mode="after")
    def _formation_consistent(self) -> TrainConfig:
        if self.cars:
            total = sum(car.count for car in self.cars)
            if total != self.n_cars or self.cars[0].vehicle != self.vehicle:
                raise ValueError(
                    f"n_cars = {self.n_cars} and vehicle with [[train.cars]] of {total} cars; "
                    "allowed: n_cars = the cars' total and vehicle = the first entry's (the "
                    "loader sets both)"
                )
            if total > 64:
                raise ValueError(f"[[train.cars]] has {total} cars; allowed: at most 64")
        return self

    @property
    def speed_m_per_s(self) -> float:
        """Speed in m/s (:func:`railbridge.params.units.m_per_s`)."""
        return m_per_s(self.speed_km_per_h)


class TrainEntry(_Record):
    """One ``[[trains]]`` entry: a further train (train 2, 3, …; ``[train]`` is train 1).

    It runs the model and the wheel–rail contact keys of ``[train]``; its formation and
    speed default to ``[train]``'s (the loader fills them in, so the resolved scenario
    states them). Its position in time is one of ``start_m`` (x of its leading axle at
    t = 0) or ``meet_at_m`` (x where its leading axle meets train 1's, on the bridge, on
    the other track); with neither it starts as train 1 does, ``run.lead_in_length_m``
    before the bridge end it enters by. x runs from the first girder's start (x = 0)
    along the bridge.
    """

    track: Annotated[int, Field(ge=1, le=2)]
    direction: TravelDirection
    vehicle: Annotated[str, Field(min_length=1)] | VehicleSpec
    n_cars: Annotated[int, Field(ge=1, le=64)]
    speed_km_per_h: Annotated[float, Field(gt=0.0, le=600.0)]
    car_length_m: PositiveFloat
    cars: tuple[CarEntry, ...] = ()
    start_m: float | None = None
    meet_at_m: float | None = None

    @model_validator(mode="after")
    def _one_position(self) -> TrainEntry:
        if self.start_m is not None and self.meet_at_m is not None:
            raise ValueError(
                f"start_m = {self.start_m} and meet_at_m = {self.meet_at_m}; allowed: one "
                "of them (or neither: the train starts its lead-in before the bridge)"
            )
        if self.cars and sum(car.count for car in self.cars) != self.n_cars:
            raise ValueError(
                f"n_cars = {self.n_cars} with [[trains.cars]] of "
                f"{sum(car.count for car in self.cars)} cars; allowed: the cars' total"
            )
        return self

    @property
    def speed_m_per_s(self) -> float:
        """Speed in m/s (:func:`railbridge.params.units.m_per_s`)."""
        return m_per_s(self.speed_km_per_h)


class SecondTrackConfig(_Record):
    """``[second_track]``: the other track of a double-track deck (track 2).

    It is built as ``[track]`` says (type, rails, fasteners, slab or ballast), centred
    ``offset_m`` from the girder axis (+y to the left), and carries its own irregularity
    sample: the spectrum and wavelength window of ``[irregularity]`` drawn with
    ``irregularity_seed`` (absent: one derived from ``run.seed``,
    :attr:`Scenario.second_track_seed`, so that a study over ``run.seed`` draws new samples
    on both tracks), or its own measured profile ``irregularity_file`` when
    ``irregularity.spectrum = "file"``. The defects of ``[[irregularity.defect]]`` lie on
    track 1.
    """

    offset_m: float
    irregularity_seed: Annotated[int, Field(ge=0, lt=2**63)] | None = None
    irregularity_file: Annotated[str, Field(min_length=1)] | None = None  # made absolute
    irregularity_file_sha256: Annotated[str, Field(pattern=r"^[0-9a-f]{64}$")] | None = None


class BallastConfig(_Record):
    """``[track.ballast]``: Zhai's ballasted track (used when ``track.model = "ballasted"``).

    Rail pads, rigid sleepers, one ballast block under each rail seat with shear coupling to
    its neighbours, subgrade springs to rigid ground off the bridge and deck springs on it
    (Zhai, Wang & Lin 2004, *J. Sound Vib.* 270, 673–683; see :mod:`railbridge.track.ballasted`).
    Stiffness, damping and mass are per rail seat unless named per sleeper. The pads have
    their own keys: ballasted-track pads differ from the slab fasteners (``fastener_*``).
    """

    sleeper_spacing_m: PositiveFloat
    pad_vertical_stiffness_N_per_m: PositiveFloat
    pad_vertical_damping_N_s_per_m: NonNegativeFloat
    pad_lateral_stiffness_N_per_m: PositiveFloat
    pad_lateral_damping_N_s_per_m: NonNegativeFloat
    pad_longitudinal_stiffness_N_per_m: PositiveFloat
    pad_longitudinal_damping_N_s_per_m: NonNegativeFloat
    pad_roll_stiffness_N_m_per_rad: NonNegativeFloat
    sleeper_mass_kg: PositiveFloat  # whole sleeper (two half-sleepers)
    sleeper_roll_inertia_kg_m2: PositiveFloat
    sleeper_height_m: PositiveFloat
    sleeper_lateral_stiffness_N_per_m: PositiveFloat  # per sleeper
    sleeper_lateral_damping_N_s_per_m: NonNegativeFloat
    sleeper_longitudinal_stiffness_N_per_m: PositiveFloat  # per sleeper
    sleeper_longitudinal_damping_N_s_per_m: NonNegativeFloat
    ballast_depth_m: PositiveFloat
    ballast_block_mass_kg: PositiveFloat
    ballast_vertical_stiffness_N_per_m: PositiveFloat
    ballast_vertical_damping_N_s_per_m: NonNegativeFloat
    ballast_shear_stiffness_N_per_m: NonNegativeFloat
    ballast_shear_damping_N_s_per_m: NonNegativeFloat
    subgrade_stiffness_N_per_m: PositiveFloat
    subgrade_damping_N_s_per_m: NonNegativeFloat
    deck_stiffness_N_per_m: PositiveFloat
    deck_damping_N_s_per_m: NonNegativeFloat


class TrackConfig(_Record):
    """``[track]``: rails, fasteners, slab and CA mortar (parameters.md §2–3), and the
    ballasted-track sub-table ``[track.ballast]``."""

    model: TrackModel
    rail: Literal["chn60"]
    rail_element_length_m: PositiveFloat
    fastener_spacing_m: PositiveFloat
    fastener_vertical_stiffness_N_per_m: PositiveFloat
    fastener_lateral_stiffness_N_per_m: PositiveFloat
    fastener_longitudinal_stiffness_N_per_m: PositiveFloat
    fastener_roll_stiffness_N_m_per_rad: NonNegativeFloat
    fastener_vertical_damping_N_s_per_m: NonNegativeFloat
    fastener_lateral_damping_N_s_per_m: NonNegativeFloat
    fastener_longitudinal_damping_N_s_per_m: NonNegativeFloat
    fe_approach_length_m: NonNegativeFloat
    fe_buffer_length_m: PositiveFloat
    fe_blend_length_m: NonNegativeFloat
    rail_head_radius_m: PositiveFloat
    slab_length_m: PositiveFloat
    slab_joint_m: NonNegativeFloat
    slab_width_m: PositiveFloat
    slab_thickness_m: PositiveFloat
    slab_youngs_modulus_Pa: PositiveFloat
    slab_poisson_ratio: PoissonRatio
    slab_density_kg_per_m3: PositiveFloat
    mortar_thickness_m: PositiveFloat
    mortar_youngs_modulus_Pa: PositiveFloat
    mortar_poisson_ratio: PoissonRatio
    mortar_density_kg_per_m3: PositiveFloat
    mortar_loss_factor: NonNegativeFloat
    base_thickness_m: NonNegativeFloat
    ballast: BallastConfig


class BridgeConfig(_Record):
    """``[bridge]``: girder, piers and bearing geometry (parameters.md §4).

    A bridge for verification is given by ``span_length_m``, ``youngs_modulus_Pa`` times
    ``vertical_second_moment_m4`` (the bending stiffness) and ``mass_per_length_kg_per_m``.
    """

    n_spans: Annotated[int, Field(ge=1, le=50)]
    girder_length_m: PositiveFloat
    span_length_m: PositiveFloat
    girder_gap_m: PositiveFloat
    youngs_modulus_Pa: PositiveFloat
    shear_modulus_Pa: PositiveFloat
    area_m2: PositiveFloat
    vertical_second_moment_m4: PositiveFloat
    lateral_second_moment_m4: PositiveFloat
    torsion_constant_m4: PositiveFloat
    mass_per_length_kg_per_m: PositiveFloat
    damping_ratio: Fraction
    track_offset_m: float
    deck_to_centroid_m: NonNegativeFloat
    centroid_to_bearing_m: NonNegativeFloat
    bearing_half_spacing_m: PositiveFloat
    pier_height_m: PositiveFloat
    pier_area_m2: PositiveFloat
    pier_second_moment_longitudinal_m4: PositiveFloat
    pier_second_moment_lateral_m4: PositiveFloat
    pier_torsion_constant_m4: PositiveFloat
    pier_youngs_modulus_Pa: PositiveFloat
    pier_density_kg_per_m3: PositiveFloat
    piers: Literal["beam", "rigid"]
    # "simple": the idealised simply supported beam (the loader sets the keys of SIMPLE_SUPPORTS)
    supports: Literal["bearings", "simple"]

    @model_validator(mode="after")
    def _span_fits_girder(self) -> BridgeConfig:
        if self.span_length_m > self.girder_length_m:
            raise ValueError(
                f"span_length_m = {self.span_length_m} exceeds girder_length_m = "
                f"{self.girder_length_m}; allowed: span_length_m <= girder_length_m"
            )
        return self


class MeasuredLoop(_Record):
    """A measured elliptical loop: area A at amplitude d_m and circular frequency ω (seed eq 2)."""

    area_J: PositiveFloat
    amplitude_m: PositiveFloat
    frequency_rad_per_s: PositiveFloat


class MeasuredLoops(_Record):
    """Optional measured loops per direction; each replaces the loss factor in its direction."""

    x: MeasuredLoop | None = None
    y: MeasuredLoop | None = None
    z: MeasuredLoop | None = None


class BearingsConfig(_Record):
    """``[bearings]``: intact stiffness K0 per direction and the damping law (DESIGN §3.1)."""

    law: BearingLaw
    longitudinal_stiffness_N_per_m: PositiveFloat
    lateral_stiffness_N_per_m: PositiveFloat
    vertical_stiffness_N_per_m: PositiveFloat
    loss_factor: NonNegativeFloat
    reference_frequency_mode: ReferenceFrequencyMode
    reference_frequency_rad_per_s: PositiveFloat | None = None
    damaged_loss_factor: NonNegativeFloat | None = None
    # 45° < α < 90°: the closed form is singular at 45° and gives C < 0 below (docs/bearing.md)
    slope_angle_deg: Annotated[float, Field(gt=45.0, lt=90.0)] | None = None
    # Coulomb friction of the sliding bearings is not modelled: a friction force μ N in the
    # free directions makes the bearing force depend on the sliding velocity's sign, which
    # the factored linear structural system cannot carry without an iteration per step.
    # Refused rather than silently ignored (issue 14 item 8; docs/bearing.md).
    friction_coefficient: Annotated[float, Field(ge=0.0, le=1.0)]
    measured_loop: MeasuredLoops | None = None

    @model_validator(mode="after")
    def _law_inputs_present(self) -> BearingsConfig:
        if self.law is BearingLaw.SLOPE_ANGLE and self.slope_angle_deg is None:
            raise ValueError(
                "law = 'slope_angle' needs slope_angle_deg; allowed: 45 < slope_angle_deg < 90 "
                "(the closed form is singular at 45 and gives negative damping below)"
            )
        if self.friction_coefficient != 0.0:
            raise ValueError(
                f"friction_coefficient = {self.friction_coefficient}: Coulomb friction of the "
                "sliding bearings is not modelled; allowed: 0"
            )
        if (
            self.reference_frequency_mode is ReferenceFrequencyMode.FIXED
            and self.reference_frequency_rad_per_s is None
        ):
            raise ValueError(
                "reference_frequency_mode = 'fixed' needs reference_frequency_rad_per_s > 0"
            )
        return self

    @property
    def stiffness_N_per_m(self) -> tuple[float, float, float]:
        """Intact stiffness (K0,x, K0,y, K0,z)."""
        return (
            self.longitudinal_stiffness_N_per_m,
            self.lateral_stiffness_N_per_m,
            self.vertical_stiffness_N_per_m,
        )


class DefectEntry(_Record):
    """One ``[[irregularity.defect]]``: a cosine dip or bump (``irregularity.profiles``)."""

    kind: Literal["dip", "bump"]
    wavelength_m: PositiveFloat
    depth_m: PositiveFloat
    position_m: float  # x of its start
    rail: Literal["both", "left", "right"] = "both"


class IrregularityConfig(_Record):
    """``[irregularity]``: spectrum and wavelength window (verification.md §5), or a measured
    profile file, and local defects added to either."""

    spectrum: IrregularitySpectrum
    min_wavelength_m: PositiveFloat
    max_wavelength_m: PositiveFloat
    file: Annotated[str, Field(min_length=1)] | None = None  # made absolute by the loader
    file_sha256: Annotated[str, Field(pattern=r"^[0-9a-f]{64}$")] | None = None
    defect: tuple[DefectEntry, ...] = ()

    @model_validator(mode="after")
    def _file_with_its_spectrum(self) -> IrregularityConfig:
        if (self.spectrum is IrregularitySpectrum.FILE) != (self.file is not None):
            raise ValueError(
                f"spectrum = {self.spectrum.value!r} and file = {self.file!r}; allowed: "
                "spectrum = 'file' together with file = 'profile.csv', or no file"
            )
        return self

    @model_validator(mode="after")
    def _window_ordered(self) -> IrregularityConfig:
        if self.min_wavelength_m >= self.max_wavelength_m:
            raise ValueError(
                f"min_wavelength_m = {self.min_wavelength_m} is not below max_wavelength_m = "
                f"{self.max_wavelength_m}; allowed: min_wavelength_m < max_wavelength_m"
            )
        return self


class DamageEntry(_Record):
    """One ``[[damage]]`` entry: damage case of seed Table 3, damage rate μ (seed eq 11), span."""

    case: Annotated[int, Field(ge=1, le=8)]
    rate: Fraction
    span: Annotated[int, Field(ge=1)] = 1


class Scenario(_Record):
    """A complete, validated scenario."""

    schema_version: Literal[1]
    run: RunConfig
    train: TrainConfig
    track: TrackConfig
    bridge: BridgeConfig
    bearings: BearingsConfig
    irregularity: IrregularityConfig
    damage: tuple[DamageEntry, ...] = ()
    second_track: SecondTrackConfig | None = None
    trains: tuple[TrainEntry, ...] = ()

    @property
    def second_track_seed(self) -> int | None:
        """The seed of track 2's irregularity sample (None: no track 2): its own, or one
        derived from ``run.seed`` (NumPy's ``SeedSequence`` of (run.seed, 2), 63 bits), so
        that a sweep over ``run.seed`` never gives track 2 a seed track 1 has in another
        case (as ``run.seed`` + 1 would)."""
        second = self.second_track
        if second is None:
            return None
        if second.irregularity_seed is not None:
            return second.irregularity_seed
        state = np.random.SeedSequence([self.run.seed, 2]).generate_state(1, np.uint64)[0]
        return int(state >> np.uint64(1))

    @property
    def track_offsets_m(self) -> tuple[float, ...]:
        """Lateral offset of every track's centre from the girder axis: track 1, then 2."""
        first = (self.bridge.track_offset_m,)
        return first if self.second_track is None else (*first, self.second_track.offset_m)

    @model_validator(mode="after")
    def _tracks_consistent(self) -> Scenario:
        second = self.second_track
        if second is not None:
            gap = abs(second.offset_m - self.bridge.track_offset_m)
            if gap < self.track.slab_width_m:
                raise ValueError(
                    f"second_track.offset_m = {second.offset_m} lies {gap:g} m from track 1 "
                    f"(bridge.track_offset_m = {self.bridge.track_offset_m}); allowed: at "
                    f"least track.slab_width_m = {self.track.slab_width_m} m apart"
                )
            file = self.irregularity.spectrum is IrregularitySpectrum.FILE
            if file != (second.irregularity_file is not None):
                raise ValueError(
                    f"second_track.irregularity_file = {second.irregularity_file!r} with "
                    f"irregularity.spectrum = {self.irregularity.spectrum.value!r}; allowed: "
                    "a file for track 2 exactly when spectrum = 'file'"
                )
        n_tracks = len(self.track_offsets_m)
        if self.train.track_number > n_tracks:
            raise ValueError(
                f"train.track = {self.train.track}, but the deck has {n_tracks} track(s); "
                f"allowed: 1..{n_tracks} (a [second_track] table adds track 2)"
            )
        for k, entry in enumerate(self.trains):
            if entry.track > n_tracks:
                raise ValueError(
                    f"trains[{k + 1}].track = {entry.track}, but the deck has {n_tracks} "
                    f"track(s); allowed: 1..{n_tracks} (a [second_track] table adds track 2)"
                )
        return self

    @model_validator(mode="after")
    def _damage_consistent(self) -> Scenario:
        seen: set[tuple[int, int]] = set()
        for entry in self.damage:
            if entry.span > self.bridge.n_spans:
                raise ValueError(
                    f"damage span = {entry.span} but bridge.n_spans = {self.bridge.n_spans}; "
                    f"allowed: 1..{self.bridge.n_spans}"
                )
            key = (entry.case, entry.span)
            if key in seen:
                raise ValueError(
                    f"damage case {entry.case} on span {entry.span} is given twice; "
                    "allowed: each (case, span) once"
                )
            seen.add(key)
        return self
