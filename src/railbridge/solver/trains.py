"""Train models of a run: everything a ``train.model`` means, in one table entry each.

:data:`TRAIN_MODELS` maps each :class:`~railbridge.params.scenario.TrainModel` to a
:class:`TrainModelEntry` holding, before anything is built,

* ``vehicle_kinds``: the vehicle kinds the model runs, and whether it takes a formation of
  ``[[train.cars]]`` or follows profiles and defects (wheel–rail contact);
* ``consist(train) -> Consist``: the vehicle objects, axle offsets and static axle loads;
* ``check_time_step(scenario, passage, track)``: the model's own step limit;

and, for the run,

* ``build(scenario, passage, structure) -> TrainPart``: what the model needs on the built
  structure (the full model's wheel–rail law and reduced-track supports);
* ``simulate(parts, context) -> [RunHistory, …]``: the time integration of every train of
  the run together, returning per train the one history record every model shares
  (:class:`railbridge.results.RunHistory`).

Adding a train model is one entry here and its kernel; preflight and resolve loop over the
entry, they do not branch on the model.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.contact.hertz import TreadKind, hertz_constant
from railbridge.contact.wheel_rail import WheelRailLaw
from railbridge.errors import InputError
from railbridge.fem import Dof
from railbridge.fem.factor import factor_spd
from railbridge.irregularity.samples import IrregularitySample
from railbridge.params.scenario import Scenario, TrainConfig, TrainModel
from railbridge.params.vehicle_schema import VehicleKind
from railbridge.results import RunHistory
from railbridge.solver.full_run import FullRunSetup, simulate_full_trains
from railbridge.solver.passage import Consist, Passage
from railbridge.solver.simple_run import SimpleTrain, simulate_simple_trains
from railbridge.solver.structural import StructuralNewmark
from railbridge.structure.model import Structure
from railbridge.structure.track_lines import TrackGeometry
from railbridge.track.builder import TrackBuilder
from railbridge.track.rail import rail_by_name
from railbridge.track.reduced import RailSupport, boef_support
from railbridge.vehicle import moving_forces_from_train, train_from_config
from railbridge.vehicle.catalog import resolve_vehicle, vehicle_kind
from railbridge.vehicle.static import GRAVITY_M_PER_S2

__all__ = [
    "MAX_OMEGA_DT",
    "MIN_STEPS_PER_PERIOD",
    "TRAIN_MODELS",
    "RunContext",
    "TrainModelEntry",
    "TrainPart",
    "check_full_time_step",
    "wheel_rail_law",
]

IRREGULARITY_RAMP_M = 10.0
#: Largest Ω = ω_max Δt accepted for the explicit subsystems (Zhai's limit is 2; 1 keeps the
#: period error of the stiffest contact mode below ~2 %).
MAX_OMEGA_DT = 1.0
#: Time steps per period of the highest frequency a result claims to resolve (simplified
#: models): 10 keeps the Newmark period error below 3 % (Bathe, *Finite Element
#: Procedures*, 2014, Fig. 9.3).
MIN_STEPS_PER_PERIOD = 10
#: Lowest frequency up to which the deck acceleration is evaluated (EN 1990 A2.4.4.2.1).
DECK_ACCELERATION_MIN_HZ = 30.0


@dataclass(frozen=True)
class TrainPart:
    """A train ready to run on a built structure: its passage and the model's own objects."""

    passage: Passage
    law: WheelRailLaw | None = None
    supports: tuple[RailSupport, RailSupport] | None = None

    @property
    def axle_offsets_m(self) -> NDArray:
        return self.passage.axle_offsets_m

    @property
    def vehicle(self):
        return self.passage.vehicle


@dataclass(frozen=True)
class RunContext:
    """What every simulate function gets besides its trains.

    ``geometries`` and ``irregularities`` hold one entry per track (track 1 first); a
    train runs on the entry of its passage's ``track`` (None: a track no train runs on).
    """

    scenario: Scenario
    integrator: StructuralNewmark
    geometries: tuple[TrackGeometry | None, ...]
    observe: sp.csr_array  # observation rows (Structure.observation_rows)
    fe_range_m: tuple[float, float]  # where wheels run on the FE rails
    n_steps: int
    irregularities: tuple[IrregularitySample | None, ...]
    progress: Callable[[int], None] | None

    def track_of(self, part: TrainPart) -> tuple[TrackGeometry, IrregularitySample | None]:
        """The contact lines and the irregularity of the track ``part`` runs on."""
        k = part.passage.track - 1
        return self.geometries[k], self.irregularities[k]


@dataclass(frozen=True)
class TrainModelEntry:
    """What one train model is and does (module docstring)."""

    vehicle_kinds: tuple[VehicleKind, ...]
    consist: Callable[[TrainConfig], Consist]
    check_time_step: Callable[[Scenario, Passage, type[TrackBuilder]], None]
    build: Callable[[Scenario, Passage, Structure], TrainPart]
    #: all trains of the run together, one history each (the structure in every one)
    simulate: Callable[[list[TrainPart], RunContext], list[RunHistory]]
    #: the model's contact forces depend on the track's local compliance, so it needs the
    #: Green's functions (moving forces do not: their loads never change)
    needs_compliance: bool = True
    #: it takes a formation of different cars (``[[train.cars]]``)
    formations: bool = True
    #: it has a wheel–rail contact that follows a profile file or defects
    wheel_rail_contact: bool = False
    #: it keeps one record per car (moving forces keep one record of zeros)
    records_cars: bool = True
    #: indicators it cannot produce (its history holds zeros there): stored as NaN, "n/a"
    not_produced: tuple[str, ...] = ()


# ---- full 35-DOF vehicles


def rail_supports(scenario: Scenario, structure: Structure) -> tuple[RailSupport, RailSupport]:
    """SDOF supports matching the FE rails' static point stiffness on the approach."""
    full = structure.full
    spec = full.rail_support
    x_probe = float(full.geometry.girder_start_m[0]) - 0.5 * scenario.track.fe_approach_length_m
    i = int(np.argmin(np.abs(full.rail_x_m - x_probe)))
    lu = factor_spd(structure.stiffness.tocsc())  # K is SPD: the structure is supported
    node = full.rail_nodes[0][i]
    stiff = []
    for comp in (Dof.UZ, Dof.UY):
        d = structure.reduced(full.dofmap.dofs(np.array([node]), comp))[0]
        f = np.zeros(structure.n_dofs)
        f[d] = 1.0
        stiff.append(1.0 / lu.solve(f)[d])
    rail = rail_by_name(scenario.track.rail)
    e, m = rail.youngs_modulus_Pa, rail.mass_per_length_kg_per_m
    s = spec.spacing_m
    vertical = boef_support(
        stiff[0],
        e * rail.vertical_second_moment_m4,
        m,
        spec.vertical_stiffness_N_per_m / s,
        spec.vertical_damping_N_s_per_m / s,
    )
    lateral = boef_support(
        stiff[1],
        e * rail.lateral_second_moment_m4,
        m,
        spec.lateral_stiffness_N_per_m / s,
        spec.lateral_damping_N_s_per_m / s,
    )
    return vertical, lateral


def wheel_rail_law(scenario: Scenario, train) -> WheelRailLaw:
    """The wheel–rail contact law of the scenario's train and rail."""
    cfg = scenario.train
    geo = train.vehicle.geometry
    return WheelRailLaw(
        wheel_radius_m=geo.wheel_radius_m,
        half_gauge_m=geo.rolling_circle_half_distance_m,
        hertz_constant_m_per_N23=float(
            hertz_constant(geo.wheel_radius_m, TreadKind(cfg.wheel_tread))
        ),
        equivalent_conicity=cfg.equivalent_conicity,
        contact_angle_rad=cfg.contact_angle_rad,
        contact_angle_gradient_per_m=cfg.contact_angle_gradient_per_m,
        flange_clearance_m=cfg.flange_clearance_m,
        flange_stiffness_N_per_m=cfg.flange_stiffness_N_per_m,
        friction_coefficient=cfg.friction_coefficient,
        rail_head_radius_m=scenario.track.rail_head_radius_m,
    )


def _static_axle_loads_N(train) -> NDArray:
    """Static load of every axle of a full train (both wheels)."""
    return np.asarray(train.static_wheel_loads_N).sum(axis=2).ravel()


def _full_consist(cfg: TrainConfig) -> Consist:
    train = train_from_config(cfg)
    offsets = np.asarray(train.axle_offsets_m, dtype=float).ravel()
    return Consist(train, offsets, _static_axle_loads_N(train))


def check_full_time_step(dt: float, law: WheelRailLaw, train) -> None:
    """Refuse a time step above the explicit vehicle's accuracy limit (exit status 2).

    The vehicles are explicit (Zhai's method); their stiffest mode is the wheel on its
    linearised Hertz spring, k_H = (3/2) P0^{1/3} / G (Zhai, *Vehicle–Track Coupled
    Dynamics*, 2020, §3), over half a wheelset's mass; the limit is Ω = ω_max Δt ≤
    :data:`MAX_OMEGA_DT`. The rail beneath (the FE rails, and the reduced track's supports
    off the FE window) is integrated implicitly, so a stiffer or lighter rail support does
    not lower the limit: it only adds compliance in series with the Hertz spring.
    """
    p0 = float(np.mean(train.static_wheel_loads_N))
    k_hertz = 1.5 * p0 ** (1 / 3) / law.hertz_constant_m_per_N23
    m_wheel = 0.5 * min(car.wheelset.mass_kg for car, _ in train.cars)  # the lightest: ω max
    omega = math.sqrt(2.0 * k_hertz / (2.0 * m_wheel))
    limit = MAX_OMEGA_DT / omega
    if dt > limit:
        raise InputError(
            f"[run] time_step_s = {dt:g} s is above the accuracy limit {limit:.3g} s of the "
            f"explicit wheel on its Hertz spring (ω = {omega:.0f} rad/s, Ω = ω Δt ≤ "
            f"{MAX_OMEGA_DT:g}); allowed: time_step_s <= {limit:.3g}"
        )


def _check_full(scenario: Scenario, passage: Passage, track: type[TrackBuilder]) -> None:
    check_full_time_step(
        scenario.run.time_step_s, wheel_rail_law(scenario, passage.vehicle), passage.vehicle
    )


def _build_full(scenario: Scenario, passage: Passage, structure: Structure) -> TrainPart:
    on_rails = structure.full.rail_nodes is not None
    supports = rail_supports(scenario, structure) if on_rails else None
    law = wheel_rail_law(scenario, passage.vehicle)  # its step limit: preflight, before the build
    return TrainPart(passage, law, supports)


def _full_setup(part: TrainPart, ctx: RunContext) -> FullRunSetup:
    train, supports = part.vehicle, part.supports
    _, irregularity = ctx.track_of(part)
    return FullRunSetup(
        train=train,
        law=part.law,
        vertical_support=supports[0] if supports else None,
        lateral_support=supports[1] if supports else None,
        fe_range_m=ctx.fe_range_m,
        blend_length_m=ctx.scenario.track.fe_blend_length_m,
        irregularity=irregularity,
        irregularity_ramp_m=IRREGULARITY_RAMP_M,
        leading_axle_start_m=part.passage.start_m,
        n_steps=ctx.n_steps,
        observe=ctx.observe,
        direction=part.passage.direction,
    )


def _simulate_full(parts: list[TrainPart], ctx: RunContext) -> list[RunHistory]:
    trains = [(ctx.track_of(part)[0], _full_setup(part, ctx)) for part in parts]
    hists = simulate_full_trains(ctx.integrator, trains, ctx.progress)
    first = hists[0]  # the observed structure is the first train's record
    out = []
    for part, hist in zip(parts, hists, strict=True):
        train = part.vehicle
        n_t = hist.time_s.size
        out.append(
            RunHistory(
                time_s=hist.time_s,
                observed_displacement=first.structure_displacement,
                observed_velocity=first.structure_velocity,
                observed_acceleration=first.structure_acceleration,
                wheel_vertical_force_N=hist.vertical_force_N.reshape(n_t, -1),
                wheel_lateral_force_N=hist.lateral_force_N.reshape(n_t, -1),
                static_wheel_load_N=np.asarray(train.static_wheel_loads_N, dtype=float).reshape(-1),
                wheel_labels=tuple(train.wheel_labels),
                carbody_vertical_acceleration=hist.carbody_vertical_acceleration,
                carbody_lateral_acceleration=hist.carbody_lateral_acceleration,
            )
        )
    return out


# ---- simplified vehicles: each axle as two wheels carrying half its force


def _moving_force_consist(cfg: TrainConfig) -> Consist:
    if vehicle_kind(cfg.vehicle) is VehicleKind.AXLE_LOADS:  # a load model (HSLM-A, a file)
        mf = resolve_vehicle(cfg.vehicle)
    else:  # the static axle loads of a full vehicle
        mf = moving_forces_from_train(train_from_config(cfg))
    return Consist(
        mf, np.asarray(mf.axle_offsets_m, dtype=float), np.asarray(mf.axle_loads_N, dtype=float)
    )


def _sprung_mass_consist(cfg: TrainConfig) -> Consist:
    sm = resolve_vehicle(cfg.vehicle)
    offsets = -cfg.car_length_m * np.arange(cfg.n_cars)
    return Consist(sm, offsets, np.full(offsets.size, sm.sprung_mass_kg * GRAVITY_M_PER_S2))


def _first_bending_Hz(scenario: Scenario) -> float:
    """f₁ = (π / 2L²) √(EI / m) of a simply supported span (the girder alone)."""
    b = scenario.bridge
    ei = b.youngs_modulus_Pa * b.vertical_second_moment_m4
    return math.pi / (2.0 * b.span_length_m**2) * math.sqrt(ei / b.mass_per_length_kg_per_m)


def _check_simple_time_step(
    scenario: Scenario, passage: Passage, track: type[TrackBuilder], own: dict[str, float]
) -> None:
    """Refuse a time step too coarse for a moving-force or sprung-mass run (exit status 2).

    Two limits: a load must not move more than one element of the line it runs on in a
    step (the track builder's :meth:`~railbridge.track.builder.TrackBuilder.load_line`), or
    it skips nodes and the response becomes a train of impulses; and Δt must resolve the
    highest frequency the result reports, max(30 Hz, 1.5 f₁, f₃ ≈ 9 f₁) for the deck
    acceleration (EN 1990 A2.4.4.2.1) and the vehicle's ``own`` frequencies, with
    :data:`MIN_STEPS_PER_PERIOD` steps per period.
    """
    dt = scenario.run.time_step_s
    v = passage.speed_m_per_s
    element, line = track.load_line(scenario.track)
    if v * dt > element * (1.0 + 1e-9):  # exactly one element a step is allowed
        raise InputError(
            f"[run] time_step_s = {dt:g} s moves the loads {v * dt:.3g} m per step, more than "
            f"one {line} of {element:g} m at {v * 3.6:g} km/h; allowed: "
            f"time_step_s <= {element / v:.3g}"
        )
    f1 = _first_bending_Hz(scenario)
    # the deck acceleration's band, max(30 Hz, 1.5 f1, f3), with the simply supported f3 =
    # 9 f1: an upper bound (bearings and piers lower f3), so the limit is on the safe side
    claims = {"deck acceleration": max(DECK_ACCELERATION_MIN_HZ, 1.5 * f1, 9.0 * f1), **own}
    what, f_max = max(claims.items(), key=lambda item: item[1])
    limit = 1.0 / (MIN_STEPS_PER_PERIOD * f_max)
    if dt > limit:
        raise InputError(
            f"[run] time_step_s = {dt:g} s resolves the {what} up to {f_max:.3g} Hz with fewer "
            f"than {MIN_STEPS_PER_PERIOD} steps per period; allowed: time_step_s <= {limit:.3g}"
        )


def _check_moving_force(scenario: Scenario, passage: Passage, track: type[TrackBuilder]) -> None:
    _check_simple_time_step(scenario, passage, track, {})


def _check_sprung_mass(scenario: Scenario, passage: Passage, track: type[TrackBuilder]) -> None:
    sm = passage.vehicle
    own = math.sqrt(sm.stiffness_N_per_m / sm.sprung_mass_kg) / (2 * math.pi)
    _check_simple_time_step(scenario, passage, track, {"sprung mass": own})


def _build_simple(scenario: Scenario, passage: Passage, structure: Structure) -> TrainPart:
    return TrainPart(passage)


def _simple_histories(parts: list[TrainPart], ctx: RunContext, specs) -> list[RunHistory]:
    """Run the simple-vehicle kernel on every train; each axle is two wheels carrying half
    its force.

    ``specs`` per part: ``(loads, carbody, kw)``, with ``carbody(acceleration)`` mapping the
    kernel's (n_t, n_axles) vehicle accelerations to the (n_t, n_cars, 3) carbody record
    (front, rear, CoG) and ``kw`` the kernel's load arguments.
    """
    trains = [
        SimpleTrain(
            ctx.track_of(part)[0],
            part.axle_offsets_m,
            part.passage.start_m,
            part.passage.direction * part.passage.speed_m_per_s,
            **kw,
        )
        for part, (_, _, kw) in zip(parts, specs, strict=True)
    ]
    hists = simulate_simple_trains(ctx.integrator, trains, ctx.n_steps, ctx.observe, ctx.progress)
    out = []
    for part, hist, (loads, carbody, _) in zip(parts, hists, specs, strict=True):
        offsets = part.axle_offsets_m
        p_wheels = np.repeat(hist.contact_force_N, 2, axis=1) * 0.5
        vertical = carbody(hist.vehicle_acceleration_m_per_s2)
        out.append(
            RunHistory(
                time_s=hist.time_s,
                observed_displacement=hist.structure_displacement,
                observed_velocity=hist.structure_velocity,
                observed_acceleration=hist.structure_acceleration,
                wheel_vertical_force_N=p_wheels,
                wheel_lateral_force_N=np.zeros_like(p_wheels),
                static_wheel_load_N=np.repeat(loads, 2) * 0.5,
                wheel_labels=tuple(
                    f"axle{i + 1}.{side}" for i in range(offsets.size) for side in ("left", "right")
                ),
                carbody_vertical_acceleration=vertical,
                carbody_lateral_acceleration=np.zeros_like(vertical),
            )
        )
    return out


def _simulate_moving_force(parts: list[TrainPart], ctx: RunContext) -> list[RunHistory]:
    """Moving forces: no carbody, recorded as one 'car' of zeros (the schema has a car dim)."""

    def spec(part: TrainPart):
        loads = np.asarray(part.vehicle.axle_loads_N, dtype=float)
        return loads, lambda acc: np.zeros((acc.shape[0], 1, 3)), {"axle_loads_N": loads}

    return _simple_histories(parts, ctx, [spec(part) for part in parts])


def _simulate_sprung_mass(parts: list[TrainPart], ctx: RunContext) -> list[RunHistory]:
    """One sprung mass per car: it is the carbody, at both bogie positions."""

    def spec(part: TrainPart):
        sm, n_ax = part.vehicle, part.axle_offsets_m.size
        kw = {
            "sprung_mass_kg": np.full(n_ax, sm.sprung_mass_kg),
            "stiffness_N_per_m": np.full(n_ax, sm.stiffness_N_per_m),
            "damping_N_s_per_m": np.full(n_ax, sm.damping_N_s_per_m),
        }
        loads = np.full(n_ax, sm.sprung_mass_kg * GRAVITY_M_PER_S2)
        return loads, lambda acc: np.repeat(acc[:, :, None], 3, axis=2), kw  # the carbody

    return _simple_histories(parts, ctx, [spec(part) for part in parts])


#: One entry per train model (module docstring).
TRAIN_MODELS: dict[TrainModel, TrainModelEntry] = {
    TrainModel.FULL: TrainModelEntry(
        vehicle_kinds=(VehicleKind.FULL,),
        consist=_full_consist,
        check_time_step=_check_full,
        build=_build_full,
        simulate=_simulate_full,
        wheel_rail_contact=True,
    ),
    # a moving-force run takes a full vehicle's static axle loads too
    TrainModel.MOVING_FORCE: TrainModelEntry(
        vehicle_kinds=(VehicleKind.AXLE_LOADS, VehicleKind.FULL),
        consist=_moving_force_consist,
        check_time_step=_check_moving_force,
        build=_build_simple,
        simulate=_simulate_moving_force,
        needs_compliance=False,
        records_cars=False,
        # no vehicle and no lateral force
        not_produced=(
            "max_derailment_factor",
            "max_wheel_unloading_rate",
            "max_wheelset_lateral_force",
            "max_carbody_vertical_acceleration",
            "max_carbody_lateral_acceleration",
            "max_carbody_vertical_acceleration_cog",
            "max_carbody_lateral_acceleration_cog",
        ),
    ),
    TrainModel.SPRUNG_MASS: TrainModelEntry(
        vehicle_kinds=(VehicleKind.SPRUNG_MASS,),
        consist=_sprung_mass_consist,
        check_time_step=_check_sprung_mass,
        build=_build_simple,
        simulate=_simulate_sprung_mass,
        formations=False,
        # no lateral dynamics
        not_produced=(
            "max_derailment_factor",
            "max_wheelset_lateral_force",
            "max_carbody_lateral_acceleration",
            "max_carbody_lateral_acceleration_cog",
        ),
    ),
}
