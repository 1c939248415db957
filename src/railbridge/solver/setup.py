"""From a validated scenario to the typed objects of a run: one resolve step.

:func:`resolve` is the junction between the scenario records and everything that computes
with them — the coupled run (:func:`railbridge.solver.run.run_scenario`), its preflight
(:mod:`railbridge.solver.preflight`), the design assessment and the identification — so
that none of them rebuilds a train, converts a speed or picks a builder by hand:

* the train model's entry (:data:`railbridge.solver.trains.TRAIN_MODELS`) and the track
  type's builder class (:data:`railbridge.structure.build.TRACK_BUILDERS`);
* the :class:`~railbridge.solver.passage.Passage`: the consist the train model runs, its
  speed in m/s (``TrainConfig.speed_m_per_s``, the one conversion from km/h), its start
  clear of the FE window and its travel until the last axle has left the last girder;
* the :class:`~railbridge.bearing.elements.BearingSet`: every bearing spring's stiffness and
  damping, from the damage, the law and the loading frequency of this train;
* the :class:`RunPlan`: duration, step count and output decimation.

The bridge has one builder (:mod:`railbridge.bridge.builder`); the girder geometry is the
``deck``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from railbridge.bearing import BearingSet, bearing_set
from railbridge.bridge.girder import span_geometry
from railbridge.errors import InputError
from railbridge.params.scenario import Scenario
from railbridge.params.vehicle_schema import VehicleKind
from railbridge.solver.passage import Consist, Passage
from railbridge.solver.trains import TRAIN_MODELS, TrainModelEntry
from railbridge.structure.build import TRACK_BUILDERS
from railbridge.track.builder import DeckLine, TrackBuilder
from railbridge.vehicle.catalog import LIBRARY_NAMES, vehicle_kind

__all__ = ["RunPlan", "Setup", "deck_line", "plan_passage", "resolve"]


@dataclass(frozen=True)
class RunPlan:
    """Times and positions of a run."""

    leading_axle_start_m: float
    end_time_s: float
    n_steps: int
    decimate: int


@dataclass(frozen=True)
class Setup:
    """A scenario resolved into its run objects (module docstring)."""

    scenario: Scenario
    train_model: TrainModelEntry
    track_builder: type[TrackBuilder]
    deck: DeckLine
    passage: Passage
    bearings: BearingSet
    plan: RunPlan


def deck_line(scenario: Scenario) -> DeckLine:
    """Where the track lies on the scenario's girders."""
    geo = span_geometry(scenario.bridge)
    return DeckLine(
        geo.girder_start_m,
        geo.girder_end_m,
        scenario.bridge.girder_length_m,
        scenario.bridge.track_offset_m,
    )


def _shown(vehicle) -> str:
    return vehicle if isinstance(vehicle, str) else vehicle.name


def _check_kinds(scenario: Scenario, entry: TrainModelEntry) -> None:
    """Refuse a vehicle whose kind the train model cannot run (one line, exit status 2)."""
    cfg = scenario.train
    for k, car in enumerate(cfg.cars):
        car_kind = vehicle_kind(car.vehicle)
        if car_kind is not VehicleKind.FULL:
            raise InputError(
                f"[[train.cars]] entry {k + 1}: vehicle {_shown(car.vehicle)!r} has kind = "
                f"{getattr(car_kind, 'value', None)!r}; allowed: full vehicles (a formation is "
                "a train of 35-DOF cars)"
            )
    if cfg.cars and not entry.formations:
        allowed = " or ".join(repr(m.value) for m, e in TRAIN_MODELS.items() if e.formations)
        raise InputError(f"[[train.cars]] needs train.model = {allowed}")
    kinds = entry.vehicle_kinds
    kind = vehicle_kind(cfg.vehicle)
    if kind in kinds:
        return
    if isinstance(cfg.vehicle, str):
        allowed = [n for n, k in LIBRARY_NAMES.items() if k in kinds]
        raise InputError(
            f"[train] vehicle = {cfg.vehicle!r} is not a vehicle of train.model = "
            f"{cfg.model.value!r}; allowed: {', '.join(allowed)}, or a vehicle file"
        )
    raise InputError(
        f"[train] vehicle {cfg.vehicle.name!r} has kind = {kind.value!r}, which train.model = "
        f"{cfg.model.value!r} cannot run; allowed: kind = "
        f"{' or '.join(repr(k.value) for k in kinds)}"
    )


def _consist(scenario: Scenario, entry: TrainModelEntry) -> Consist:
    """The train model's consist; a vehicle object's own refusal becomes one input line
    (the car length must exceed the car's axle span, a formation shares one wheel
    geometry, a wheelset CoG sits at the wheel radius, …)."""
    try:
        return entry.consist(scenario.train)
    except ValueError as exc:
        raise InputError(f"[train] vehicle {_shown(scenario.train.vehicle)!r}: {exc}") from None


def plan_passage(
    scenario: Scenario, consist: Consist, track: type[TrackBuilder], deck: DeckLine
) -> tuple[Passage, RunPlan]:
    """Start, travel, duration and step count; the train starts clear of the FE window."""
    cfg, run = scenario.train, scenario.run
    v = cfg.speed_m_per_s
    start = deck.bridge_start_m - run.lead_in_length_m
    fe_start = track.wheel_start_m(scenario.track, deck)
    if fe_start is not None:
        start = min(start, fe_start)
    passage = Passage(
        consist=consist,
        speed_m_per_s=v,
        car_length_m=cfg.car_length_m,
        n_cars=cfg.n_cars,
        start_m=start,
        travel_m=deck.bridge_end_m + (-float(consist.axle_offsets_m.min())) - start,
    )
    end = passage.travel_m / v + run.run_out_time_s
    n_steps = math.ceil(end / run.time_step_s)
    decimate = max(1, round(run.output_interval_s / run.time_step_s))
    return passage, RunPlan(start, n_steps * run.time_step_s, n_steps, decimate)


def resolve(scenario: Scenario) -> Setup:
    """The run objects of ``scenario`` (module docstring).

    Raises
    ------
    InputError
        A vehicle the train model cannot run, or one its own object refuses.
    """
    entry = TRAIN_MODELS[scenario.train.model]
    _check_kinds(scenario, entry)
    consist = _consist(scenario, entry)
    track = TRACK_BUILDERS[scenario.track.model]
    deck = deck_line(scenario)
    passage, plan = plan_passage(scenario, consist, track, deck)
    bearings = bearing_set(
        scenario.bearings,
        scenario.bridge,
        scenario.damage,
        passage.speed_m_per_s,
        passage.car_length_m,
    )
    return Setup(scenario, entry, track, deck, passage, bearings, plan)
