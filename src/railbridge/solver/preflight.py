"""Checks and estimates of a run that need no structure and no time stepping.

:func:`preflight` is called by ``railbridge scenario check``, by ``railbridge run`` and by
:func:`railbridge.solver.run.run_scenario` before anything is built, so that a scenario
the solver cannot run is refused in a fraction of a second and not after the set-up:

* the vehicle name exists for the train model (a full vehicle for ``full``, an HSLM-A
  train or a library vehicle for ``moving_force``, a sprung mass for ``sprung_mass``);
* the layout: the FE blend fits in the approach;
* the time step: the full model's explicit wheel–rail and rail-support limit
  (:func:`check_full_time_step`), the simplified models' load-step and resolution limits
  (:func:`check_simple_time_step`);
* the cost: steps, structural DOFs and peak memory (:func:`estimate_run`), refused beyond
  a memory limit (:func:`railbridge.cost.check_memory`).

The start position, duration and step count (:func:`plan_run`) come from the scenario's
geometry alone, so the run uses the very plan its check estimated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.bridge.builder import PIER_ELEMENTS
from railbridge.bridge.girder import span_geometry
from railbridge.contact.wheel_rail import WheelRailLaw
from railbridge.cost import check_memory
from railbridge.errors import InputError
from railbridge.irregularity.profiles import read_profile
from railbridge.params.scenario import IrregularitySpectrum, Scenario, TrackModel, TrainModel
from railbridge.solver.reduced_track import RailSupport, boef_support
from railbridge.track.builder import DeckLine, fe_extent
from railbridge.track.no_track import TRACKLESS_GIRDER_ELEMENT_M
from railbridge.track.rail import rail_by_name
from railbridge.vehicle import Train, moving_forces_from_train, train_from_config
from railbridge.vehicle.catalog import LIBRARY_NAMES, resolve_vehicle, vehicle_kind

__all__ = [
    "MAX_OMEGA_DT",
    "MIN_STEPS_PER_PERIOD",
    "RunEstimate",
    "RunPlan",
    "axle_offsets",
    "check_full_time_step",
    "check_irregularity",
    "check_simple_time_step",
    "check_structure_size",
    "check_vehicle",
    "estimate_run",
    "irregularity_path",
    "plan_run",
    "preflight",
]

#: Largest Ω = ω_max Δt accepted for the explicit subsystems (Zhai's limit is 2; 1 keeps the
#: period error of the stiffest contact mode below ~2 %).
MAX_OMEGA_DT = 1.0
#: Time steps per period of the highest frequency a result claims to resolve (simplified
#: models): 10 keeps the Newmark period error below 3 % (Bathe, *Finite Element
#: Procedures*, 2014, Fig. 9.3).
MIN_STEPS_PER_PERIOD = 10
#: Lowest frequency up to which the deck acceleration is evaluated (EN 1990 A2.4.4.2.1).
DECK_ACCELERATION_MIN_HZ = 30.0

# Memory model of a run, measured on the default run (12,012 DOF, 2026-12-16): ≈ 250 MB
# for the interpreter, NumPy, SciPy and the compiled kernels, ≈ 40 kB per structural DOF
# for the factor and the Green's columns (none for moving forces), and three copies of the
# per-step history (record, filter, output). It is a guard against orders of magnitude,
# not a forecast to the megabyte.
_BASE_BYTES = 250e6
_GREEN_BYTES_PER_DOF = 40e3
_MATRIX_BYTES_PER_DOF = 3e3
_HISTORY_COPIES = 3
# Structural DOFs besides the two rails' 12 per rail node, per support bay (fastener or
# sleeper spacing) on the bridge and off it: fitted to the counted DOFs of 1- and 3-span
# slab and ballasted bridges (12,012 / 28,188 and 8,598 / 17,922 DOFs); they predict the
# 50-span slab bridge's 408,324 to 0.01 %.
_TRACK_DOFS_PER_BAY = {TrackModel.SLAB: (78.5, 12.2), TrackModel.BALLASTED: (11.25, 9.5)}
# The eigen-solve for the Rayleigh modes holds ≈ 6 vectors per mode searched (50 slab spans:
# 7.0 GB measured for the build, 7.4 GB estimated).
_EIGEN_VECTORS_PER_MODE = 6


@dataclass(frozen=True)
class RunPlan:
    """Times and positions of a run."""

    leading_axle_start_m: float
    end_time_s: float
    n_steps: int
    decimate: int


@dataclass(frozen=True)
class RunEstimate:
    """What a run will cost, estimated before anything is built."""

    plan: RunPlan
    n_dofs: int  # structural DOFs (estimate)
    n_recorded: int  # numbers recorded per integration step
    memory_bytes: float  # peak memory (estimate)


def _deck(scenario: Scenario) -> DeckLine:
    geo = span_geometry(scenario.bridge)
    return DeckLine(
        geo.girder_start_m,
        geo.girder_end_m,
        scenario.bridge.girder_length_m,
        scenario.bridge.track_offset_m,
    )


def plan_run(scenario: Scenario, axle_offsets_m: NDArray) -> RunPlan:
    """Start position, duration and step count; the train starts clear of the FE window."""
    deck = _deck(scenario)
    v = scenario.train.speed_m_per_s
    run = scenario.run
    start = deck.bridge_start_m - run.lead_in_length_m
    if scenario.track.model is not TrackModel.NONE:
        start = min(start, fe_extent(scenario.track, deck).wheel_range_m[0])
    train_length = -float(np.min(axle_offsets_m))
    end = (deck.bridge_end_m + train_length - start) / v + run.run_out_time_s
    n_steps = math.ceil(end / run.time_step_s)
    decimate = max(1, round(run.output_interval_s / run.time_step_s))
    return RunPlan(start, n_steps * run.time_step_s, n_steps, decimate)


#: The vehicle kinds each train model runs (a moving-force run takes a full vehicle's static
#: axle loads too).
_MODEL_KINDS = {
    TrainModel.FULL: ("full",),
    TrainModel.MOVING_FORCE: ("moving_force", "full"),
    TrainModel.SPRUNG_MASS: ("sprung_mass",),
}


def irregularity_path(
    plan: RunPlan, axle_offsets_m: NDArray, speed_m_per_s: float
) -> tuple[float, float]:
    """(x0, length) of the track the wheels travel, with 5 m before and 15 m after."""
    x0 = plan.leading_axle_start_m + float(np.min(axle_offsets_m)) - 5.0
    length = plan.end_time_s * speed_m_per_s - float(np.min(axle_offsets_m)) + 20.0
    return x0, length


def check_irregularity(scenario: Scenario, plan: RunPlan, offsets_m: NDArray) -> None:
    """Refuse a profile file or defects the run cannot use (one line, exit status 2).

    A profile file must read (:func:`railbridge.irregularity.profiles.read_profile`), cover
    every wheel's path (from the last axle's start to the leading axle's end) and be sampled
    at least 4 times per ``min_wavelength_m``, the shortest wave the run is meant to carry.
    Profiles and defects need the wheel–rail contact of the full model.
    """
    irr = scenario.irregularity
    file = irr.spectrum is IrregularitySpectrum.FILE
    if not (file or irr.defect):
        return
    if scenario.train.model is not TrainModel.FULL:
        raise InputError(
            f"[irregularity] a profile file or defects need train.model = 'full' (the "
            f"{scenario.train.model.value!r} model has no wheel-rail contact to follow them)"
        )
    if not file:
        return
    profile = read_profile(irr.file)
    lo = plan.leading_axle_start_m + float(np.min(offsets_m))
    hi = plan.leading_axle_start_m + plan.end_time_s * scenario.train.speed_m_per_s
    if profile.x_m[0] > lo or profile.x_m[-1] < hi:
        raise InputError(
            f"{irr.file}: the profile covers x = {profile.x_m[0]:g} … {profile.x_m[-1]:g} m; "
            f"allowed: at least {lo:.6g} … {hi:.6g} m, the wheels' path in this run"
        )
    if profile.max_spacing_m > irr.min_wavelength_m / 4.0:
        raise InputError(
            f"{irr.file}: rows up to {profile.max_spacing_m:g} m apart; allowed: at most "
            f"{irr.min_wavelength_m / 4.0:g} m, a quarter of irregularity.min_wavelength_m = "
            f"{irr.min_wavelength_m:g} m (the shortest wave the run is to carry)"
        )


def check_vehicle(scenario: Scenario) -> Train | None:
    """Refuse a vehicle the train model cannot run (one line, exit status 2); the full
    vehicle's train, built once here (None for the simplified vehicles).

    A library name must exist and a definition's ``kind`` must suit ``train.model``; the
    vehicle object is built once, so that its cross-field checks (a wheelset CoG at the
    wheel radius, bogies that do not overlap, …) are made here and not in the run.
    """
    cfg = scenario.train
    for k, car in enumerate(cfg.cars):
        car_kind = vehicle_kind(car.vehicle)
        if car_kind != "full":
            shown = car.vehicle if isinstance(car.vehicle, str) else car.vehicle.name
            raise InputError(
                f"[[train.cars]] entry {k + 1}: vehicle {shown!r} has kind = {car_kind!r}; "
                "allowed: full vehicles (a formation is a train of 35-DOF cars)"
            )
    if cfg.cars and cfg.model is TrainModel.SPRUNG_MASS:
        raise InputError("[[train.cars]] needs train.model = 'full' or 'moving_force'")
    kinds = _MODEL_KINDS[cfg.model]
    kind = vehicle_kind(cfg.vehicle)
    if isinstance(cfg.vehicle, str):
        if kind not in kinds:
            allowed = [n for n, k in LIBRARY_NAMES.items() if k in kinds]
            raise InputError(
                f"[train] vehicle = {cfg.vehicle!r} is not a vehicle of train.model = "
                f"{cfg.model.value!r}; allowed: {', '.join(allowed)}, or a vehicle file"
            )
    elif kind not in kinds:
        raise InputError(
            f"[train] vehicle {cfg.vehicle.name!r} has kind = {kind!r}, which train.model = "
            f"{cfg.model.value!r} cannot run; allowed: kind = {' or '.join(map(repr, kinds))}"
        )
    name = cfg.vehicle if isinstance(cfg.vehicle, str) else cfg.vehicle.name
    try:
        resolve_vehicle(cfg.vehicle)
        # the car length must exceed the car's axle span, a formation shares one wheel geometry
        return train_from_config(cfg) if kind == "full" else None
    except ValueError as exc:
        raise InputError(f"[train] vehicle {name!r}: {exc}") from None


def axle_offsets(scenario: Scenario, train: Train | None = None) -> NDArray:
    """Axle positions behind the leading axle (≤ 0), as the run's train model builds them
    (``train``: the scenario's full-vehicle train, if already built)."""
    cfg = scenario.train
    if cfg.model is TrainModel.SPRUNG_MASS:
        return -cfg.car_length_m * np.arange(cfg.n_cars)
    if vehicle_kind(cfg.vehicle) == "moving_force":
        return np.asarray(resolve_vehicle(cfg.vehicle).axle_offsets_m, dtype=float)
    train = train if train is not None else train_from_config(cfg)
    if cfg.model is TrainModel.MOVING_FORCE:
        return np.asarray(moving_forces_from_train(train).axle_offsets_m, dtype=float)
    return np.asarray(train.axle_offsets_m, dtype=float).ravel()


def check_full_time_step(dt: float, law: WheelRailLaw, support: RailSupport | None, train) -> None:
    """Refuse a time step above the explicit subsystems' accuracy limit (exit status 2).

    The stiffest explicit mode is the wheel on its linearised Hertz spring, k_H = (3/2)
    P0^{1/3} / G (Zhai, *Vehicle–Track Coupled Dynamics*, 2020, §3), over the rail
    support's effective mass; the limit is Ω = ω_max Δt ≤ :data:`MAX_OMEGA_DT`.
    """
    p0 = float(np.mean(train.static_wheel_loads_N))
    k_hertz = 1.5 * p0 ** (1 / 3) / law.hertz_constant_m_per_N23
    m_wheel = 0.5 * min(car.wheelset.mass_kg for car, _ in train.cars)  # the lightest: ω max
    omegas = [math.sqrt(2.0 * k_hertz / (2.0 * m_wheel))]
    if support is not None:
        omegas.append(math.sqrt((support.stiffness_N_per_m + k_hertz) / support.mass_kg))
    limit = MAX_OMEGA_DT / max(omegas)
    if dt > limit:
        raise InputError(
            f"[run] time_step_s = {dt:g} s is above the accuracy limit {limit:.3g} s of the "
            f"explicit wheel-rail/rail-support integration (ω_max = {max(omegas):.0f} rad/s, "
            f"Ω = ω Δt ≤ {MAX_OMEGA_DT:g}); allowed: time_step_s <= {limit:.3g}"
        )


def closed_form_rail_support(scenario: Scenario) -> RailSupport | None:
    """Vertical rail support of the reduced track from the closed form, before any build.

    The static point stiffness of a rail on its fasteners alone, k = 2 k_f / β with the
    foundation modulus k_f = k_fastener / s and β = (k_f / 4EI)^{1/4} (Hetényi 1946), bounds
    the FE rail's from above (the slab, the mortar or the ballast are in series with the
    fasteners), so the time-step limit it gives is on the safe side. The Hertz spring
    dominates ω (k_H ≈ 1.4e9 N/m against k ≈ 1e8 N/m), so the bound is within a few % of
    the limit with the FE stiffness.
    """
    track = scenario.track
    if track.model is TrackModel.NONE:
        return None
    if track.model is TrackModel.BALLASTED:
        b = track.ballast
        spacing, k, c = (
            b.sleeper_spacing_m,
            b.pad_vertical_stiffness_N_per_m,
            b.pad_vertical_damping_N_s_per_m,
        )
    else:
        spacing, k, c = (
            track.fastener_spacing_m,
            track.fastener_vertical_stiffness_N_per_m,
            track.fastener_vertical_damping_N_s_per_m,
        )
    rail = rail_by_name(track.rail)
    ei = rail.youngs_modulus_Pa * rail.vertical_second_moment_m4
    k_f = k / spacing
    beta = (k_f / (4.0 * ei)) ** 0.25
    return boef_support(2.0 * k_f / beta, ei, rail.mass_per_length_kg_per_m, k_f, c / spacing)


def _first_bending_Hz(scenario: Scenario) -> float:
    """f₁ = (π / 2L²) √(EI / m) of a simply supported span (the girder alone)."""
    b = scenario.bridge
    ei = b.youngs_modulus_Pa * b.vertical_second_moment_m4
    return math.pi / (2.0 * b.span_length_m**2) * math.sqrt(ei / b.mass_per_length_kg_per_m)


def check_simple_time_step(scenario: Scenario) -> None:
    """Refuse a time step too coarse for a moving-force or sprung-mass run (exit status 2).

    Two limits: a load must not move more than one element of the line it runs on in a
    step (rail elements, or girder elements of at most 1 m without track), or it skips
    nodes and the response becomes a train of impulses; and Δt must resolve the highest
    frequency the result reports, max(30 Hz, 1.5 f₁, f₃ ≈ 9 f₁) for the deck acceleration (EN 1990
    A2.4.4.2.1) and the sprung mass's own frequency, with :data:`MIN_STEPS_PER_PERIOD`
    steps per period.
    """
    dt = scenario.run.time_step_s
    v = scenario.train.speed_m_per_s
    if scenario.track.model is TrackModel.NONE:
        element, line = TRACKLESS_GIRDER_ELEMENT_M, "girder element (at most)"
    else:
        element, line = scenario.track.rail_element_length_m, "track.rail_element_length_m"
    if v * dt > element * (1.0 + 1e-9):  # exactly one element a step is allowed
        raise InputError(
            f"[run] time_step_s = {dt:g} s moves the loads {v * dt:.3g} m per step, more than "
            f"one {line} of {element:g} m at {scenario.train.speed_km_per_h:g} km/h; allowed: "
            f"time_step_s <= {element / v:.3g}"
        )
    f1 = _first_bending_Hz(scenario)
    # the deck acceleration's band, max(30 Hz, 1.5 f1, f3), with the simply supported f3 =
    # 9 f1: an upper bound (bearings and piers lower f3), so the limit is on the safe side
    claims = {"deck acceleration": max(DECK_ACCELERATION_MIN_HZ, 1.5 * f1, 9.0 * f1)}
    if scenario.train.model is TrainModel.SPRUNG_MASS:
        sm = resolve_vehicle(scenario.train.vehicle)
        claims["sprung mass"] = math.sqrt(sm.stiffness_N_per_m / sm.sprung_mass_kg) / (2 * math.pi)
    what, f_max = max(claims.items(), key=lambda item: item[1])
    limit = 1.0 / (MIN_STEPS_PER_PERIOD * f_max)
    if dt > limit:
        raise InputError(
            f"[run] time_step_s = {dt:g} s resolves the {what} up to {f_max:.3g} Hz with fewer "
            f"than {MIN_STEPS_PER_PERIOD} steps per period; allowed: time_step_s <= {limit:.3g}"
        )


def _estimated_dofs(scenario: Scenario) -> int:
    """Structural DOFs from the scenario's geometry (constants above)."""
    b = scenario.bridge
    track = scenario.track
    if track.model is TrackModel.NONE:
        girder_nodes = b.n_spans * (math.ceil(b.girder_length_m / TRACKLESS_GIRDER_ELEMENT_M) + 6)
        pier_nodes = (b.n_spans + 1) * (PIER_ELEMENTS + 1) if b.piers == "beam" else 0
        return 6 * (girder_nodes + pier_nodes + 4 * b.n_spans)
    extent = fe_extent(track, _deck(scenario))
    length = extent.hi_m - extent.lo_m
    on_bridge = b.n_spans * b.girder_length_m + (b.n_spans - 1) * b.girder_gap_m
    spacing = (
        track.ballast.sleeper_spacing_m
        if track.model is TrackModel.BALLASTED
        else track.fastener_spacing_m
    )
    per_bay_on, per_bay_off = _TRACK_DOFS_PER_BAY[track.model]
    rails = 12.0 * length / track.rail_element_length_m
    return int(rails + (per_bay_on * on_bridge + per_bay_off * (length - on_bridge)) / spacing)


def _structure_bytes(scenario: Scenario, n_dofs: int) -> float:
    """Memory of the build: the matrices and the Rayleigh-mode eigen-solve (6N + 10 modes)."""
    n_modes = 6 * scenario.bridge.n_spans + 10
    return _MATRIX_BYTES_PER_DOF * n_dofs + 8.0 * _EIGEN_VECTORS_PER_MODE * n_modes * n_dofs


def estimate_run(scenario: Scenario, offsets_m: NDArray | None = None) -> RunEstimate:
    """Steps, structural DOFs, numbers recorded per step and peak memory of a run."""
    offsets = axle_offsets(scenario) if offsets_m is None else offsets_m
    plan = plan_run(scenario, offsets)
    n_dofs = _estimated_dofs(scenario)
    n_observed = 10 * scenario.bridge.n_spans  # 2 mid-span rows and 8 bearing rows a span
    n_wheels = 2 * offsets.size
    n_cars = scenario.train.n_cars if scenario.train.model is not TrainModel.MOVING_FORCE else 1
    n_recorded = 1 + 3 * n_observed + 2 * n_wheels + 4 * n_cars
    per_dof = _MATRIX_BYTES_PER_DOF
    if scenario.train.model is not TrainModel.MOVING_FORCE:
        per_dof += _GREEN_BYTES_PER_DOF
    memory = (
        _BASE_BYTES + per_dof * n_dofs + _HISTORY_COPIES * 8.0 * float(plan.n_steps) * n_recorded
    )
    return RunEstimate(plan, n_dofs, n_recorded, memory)


def preflight(scenario: Scenario, *, max_memory_bytes: float | None = None) -> RunEstimate:
    """Every check of a run that needs no structure (module docstring); its estimate.

    Raises
    ------
    InputError
        A vehicle the model does not know, a bad layout, a time step too large, or a run
        that would need more memory than ``max_memory_bytes`` (default:
        :func:`railbridge.cost.memory_limit_bytes`).
    """
    train = check_vehicle(scenario)
    track = scenario.track
    if track.model is not TrackModel.NONE and track.fe_blend_length_m > track.fe_approach_length_m:
        raise InputError(
            f"[track] fe_blend_length_m = {track.fe_blend_length_m} exceeds fe_approach_length_m"
            f" = {track.fe_approach_length_m}; allowed: fe_blend_length_m <= fe_approach_length_m"
        )
    if scenario.train.model is TrainModel.FULL:
        from railbridge.solver.trains import wheel_rail_law  # trains imports this module

        check_full_time_step(
            scenario.run.time_step_s,
            wheel_rail_law(scenario, train),
            closed_form_rail_support(scenario),
            train,
        )
    else:
        check_simple_time_step(scenario)
    offsets = axle_offsets(scenario, train)
    estimate = estimate_run(scenario, offsets)
    check_irregularity(scenario, estimate.plan, offsets)
    check_memory(
        f"this run ({estimate.plan.n_steps:,} steps of {scenario.run.time_step_s:g} s, "
        f"≈ {estimate.n_dofs:,} structural DOFs)",
        estimate.memory_bytes,
        max_memory_bytes,
        advice="lower the run's duration or raise time_step_s, or raise the limit "
        "(railbridge run --max-memory)",
    )
    return estimate


def check_structure_size(scenario: Scenario, *, max_memory_bytes: float | None = None) -> int:
    """Refuse a structure too large to build (``railbridge modes``); its estimated DOFs."""
    n_dofs = _estimated_dofs(scenario)
    check_memory(
        f"this structure (≈ {n_dofs:,} DOFs)",
        _BASE_BYTES + _structure_bytes(scenario, n_dofs),
        max_memory_bytes,
        advice="raise track.rail_element_length_m or lower bridge.n_spans",
    )
    return n_dofs
