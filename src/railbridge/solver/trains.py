"""Train models of a run: one (build, simulate) pair per ``train.model``, through one table.

:data:`TRAIN_MODELS` maps each :class:`~railbridge.params.scenario.TrainModel` to

* ``build(scenario, structure) -> TrainPart``: the axle positions and the vehicle objects,
  plus whatever the model checks before any stepping (the full model's wheel–rail law,
  reduced-track supports and time-step limit);
* ``simulate(part, context) -> RunHistory``: the time integration, returning the one history
  record every model shares (:class:`railbridge.results.RunHistory`).

Adding a train model is one entry here and its kernel.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from railbridge.contact.hertz import TreadKind, hertz_constant
from railbridge.contact.wheel_rail import WheelRailLaw
from railbridge.fem import Dof
from railbridge.irregularity.samples import IrregularitySample
from railbridge.params.scenario import Scenario, TrackModel, TrainModel
from railbridge.results import RunHistory
from railbridge.solver.full_run import FullRunSetup, simulate_full
from railbridge.solver.reduced_track import RailSupport, boef_support
from railbridge.solver.simple_run import simulate_simple
from railbridge.solver.structural import StructuralNewmark
from railbridge.solver.track_lines import TrackGeometry
from railbridge.structure.model import Structure
from railbridge.track.rail import rail_by_name
from railbridge.vehicle import moving_forces_from_train, train_from_config
from railbridge.vehicle.catalog import resolve_vehicle, vehicle_kind
from railbridge.vehicle.static import GRAVITY_M_PER_S2

__all__ = ["TRAIN_MODELS", "RunContext", "TrainModelEntry", "TrainPart"]

IRREGULARITY_RAMP_M = 10.0


@dataclass(frozen=True)
class TrainPart:
    """A built train: axle offsets (≤ 0, leading axle 0) and the model's own objects."""

    axle_offsets_m: NDArray
    vehicle: Any  # Train | MovingForceTrain | SprungMass
    law: WheelRailLaw | None = None
    supports: tuple[RailSupport, RailSupport] | None = None


@dataclass(frozen=True)
class RunContext:
    """What every simulate function gets besides its train."""

    scenario: Scenario
    integrator: StructuralNewmark
    geometry: TrackGeometry
    observe: sp.csr_array  # observation rows (Structure.observation_rows)
    fe_range_m: tuple[float, float]  # where wheels run on the FE rails
    leading_axle_start_m: float
    n_steps: int
    irregularity: IrregularitySample | None
    progress: Callable[[int], None] | None


@dataclass(frozen=True)
class TrainModelEntry:
    """The two functions of one train model (module docstring)."""

    build: Callable[[Scenario, Structure], TrainPart]
    simulate: Callable[[TrainPart, RunContext], RunHistory]
    #: the model's contact forces depend on the track's local compliance, so it needs the
    #: Green's functions (moving forces do not: their loads never change)
    needs_compliance: bool = True


# ---- full 35-DOF vehicles


def rail_supports(scenario: Scenario, structure: Structure) -> tuple[RailSupport, RailSupport]:
    """SDOF supports matching the FE rails' static point stiffness on the approach."""
    full = structure.full
    spec = full.rail_support
    x_probe = float(full.geometry.girder_start_m[0]) - 0.5 * scenario.track.fe_approach_length_m
    i = int(np.argmin(np.abs(full.rail_x_m - x_probe)))
    lu = spla.splu(structure.stiffness.tocsc())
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


def _build_full(scenario: Scenario, structure: Structure) -> TrainPart:
    train = train_from_config(scenario.train)
    on_rails = scenario.track.model is not TrackModel.NONE
    supports = rail_supports(scenario, structure) if on_rails else None
    law = wheel_rail_law(scenario, train)  # its time-step limit: preflight, before the build
    return TrainPart(np.asarray(train.axle_offsets_m).ravel(), train, law, supports)


def _simulate_full(part: TrainPart, ctx: RunContext) -> RunHistory:
    train, supports = part.vehicle, part.supports
    setup = FullRunSetup(
        train=train,
        law=part.law,
        vertical_support=supports[0] if supports else None,
        lateral_support=supports[1] if supports else None,
        fe_range_m=ctx.fe_range_m,
        blend_length_m=ctx.scenario.track.fe_blend_length_m,
        irregularity=ctx.irregularity,
        irregularity_ramp_m=IRREGULARITY_RAMP_M,
        leading_axle_start_m=ctx.leading_axle_start_m,
        n_steps=ctx.n_steps,
        observe=ctx.observe,
    )
    hist = simulate_full(ctx.integrator, ctx.geometry, setup, ctx.progress)
    n_t = hist.time_s.size
    return RunHistory(
        time_s=hist.time_s,
        observed_displacement=hist.structure_displacement,
        observed_velocity=hist.structure_velocity,
        observed_acceleration=hist.structure_acceleration,
        wheel_vertical_force_N=hist.vertical_force_N.reshape(n_t, -1),
        wheel_lateral_force_N=hist.lateral_force_N.reshape(n_t, -1),
        static_wheel_load_N=np.asarray(train.static_wheel_loads_N, dtype=float).reshape(-1),
        wheel_labels=tuple(train.wheel_labels),
        carbody_vertical_acceleration=hist.carbody_vertical_acceleration,
        carbody_lateral_acceleration=hist.carbody_lateral_acceleration,
    )


# ---- simplified vehicles: each axle as two wheels carrying half its force


def _build_moving_force(scenario: Scenario, structure: Structure) -> TrainPart:
    cfg = scenario.train
    if vehicle_kind(cfg.vehicle) == "moving_force":  # a load model of its own (HSLM-A, a file)
        mf = resolve_vehicle(cfg.vehicle)
    else:  # the static axle loads of a full vehicle
        mf = moving_forces_from_train(train_from_config(cfg))
    return TrainPart(np.asarray(mf.axle_offsets_m), mf)


def _build_sprung_mass(scenario: Scenario, structure: Structure) -> TrainPart:
    cfg = scenario.train
    sm = resolve_vehicle(cfg.vehicle)
    return TrainPart(-cfg.car_length_m * np.arange(cfg.n_cars), sm)


def _simple_history(part: TrainPart, ctx: RunContext, loads: NDArray, carbody, **kw):
    """Run the simple-vehicle kernel; each axle is two wheels carrying half its force.

    ``carbody(acceleration)`` maps the kernel's (n_t, n_axles) vehicle accelerations to the
    (n_t, n_cars, 3) carbody record (front, rear, CoG); ``kw`` are the kernel's load arguments.
    """
    offsets = part.axle_offsets_m
    hist = simulate_simple(
        ctx.integrator,
        ctx.geometry,
        axle_offsets_m=offsets,
        speed_m_per_s=ctx.scenario.train.speed_m_per_s,
        front_start_m=ctx.leading_axle_start_m,
        n_steps=ctx.n_steps,
        observe=ctx.observe,
        progress=ctx.progress,
        **kw,
    )
    p_wheels = np.repeat(hist.contact_force_N, 2, axis=1) * 0.5
    vertical = carbody(hist.vehicle_acceleration_m_per_s2)
    return RunHistory(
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


def _simulate_moving_force(part: TrainPart, ctx: RunContext) -> RunHistory:
    """Moving forces: no carbody, recorded as one 'car' of zeros (the schema has a car dim)."""
    loads = np.asarray(part.vehicle.axle_loads_N, dtype=float)
    return _simple_history(
        part, ctx, loads, lambda acc: np.zeros((acc.shape[0], 1, 3)), axle_loads_N=loads
    )


def _simulate_sprung_mass(part: TrainPart, ctx: RunContext) -> RunHistory:
    """One sprung mass per car: it is the carbody, at both bogie positions."""
    sm, n_ax = part.vehicle, part.axle_offsets_m.size
    return _simple_history(
        part,
        ctx,
        np.full(n_ax, sm.sprung_mass_kg * GRAVITY_M_PER_S2),
        lambda acc: np.repeat(acc[:, :, None], 3, axis=2),  # the mass is the carbody
        sprung_mass_kg=np.full(n_ax, sm.sprung_mass_kg),
        stiffness_N_per_m=np.full(n_ax, sm.stiffness_N_per_m),
        damping_N_s_per_m=np.full(n_ax, sm.damping_N_s_per_m),
    )


#: One (build, simulate) pair per train model (module docstring).
TRAIN_MODELS: dict[TrainModel, TrainModelEntry] = {
    TrainModel.FULL: TrainModelEntry(_build_full, _simulate_full),
    TrainModel.MOVING_FORCE: TrainModelEntry(
        _build_moving_force, _simulate_moving_force, needs_compliance=False
    ),
    TrainModel.SPRUNG_MASS: TrainModelEntry(_build_sprung_mass, _simulate_sprung_mass),
}
