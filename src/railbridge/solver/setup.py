"""From a validated scenario to the typed objects of a run: one resolve step.

:func:`resolve` is the junction between the scenario records and everything that computes
with them — the coupled run (:func:`railbridge.solver.run.run_scenario`), its preflight
(:mod:`railbridge.solver.preflight`), the design assessment and the identification — so
that none of them rebuilds a train, converts a speed or picks a builder by hand:

* the train model's entry (:data:`railbridge.solver.trains.TRAIN_MODELS`) and the track
  type's builder class (:data:`railbridge.structure.build.TRACK_BUILDERS`);
* a :class:`~railbridge.solver.passage.Passage` per train (``[train]``, then each
  ``[[trains]]`` entry, :func:`plan_trains`): the consist the train model runs, its speed
  in m/s (``speed_m_per_s``, the one conversion from km/h), its track and direction, its
  start clear of the FE window and its travel until the last axle has left the bridge;
* the :class:`~railbridge.bearing.elements.BearingSet`: every bearing spring's stiffness and
  damping, from the damage, the law and the loading frequency of train 1;
* the :class:`RunPlan`: duration (until the last train has left), step count and output
  decimation.

The bridge has one builder (:mod:`railbridge.bridge.builder`); the girder geometry is the
``deck``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from railbridge.bearing import BearingSet, bearing_set
from railbridge.bridge.girder import span_geometry
from railbridge.errors import InputError
from railbridge.params.scenario import Scenario, TrainConfig
from railbridge.params.vehicle_schema import VehicleKind
from railbridge.solver.passage import Consist, Passage
from railbridge.solver.trains import TRAIN_MODELS, TrainModelEntry
from railbridge.structure.build import TRACK_BUILDERS
from railbridge.track.builder import DeckLine, TrackBuilder
from railbridge.vehicle.catalog import LIBRARY_NAMES, vehicle_kind

__all__ = [
    "RunPlan",
    "Setup",
    "deck_line",
    "plan_passage",
    "plan_trains",
    "refuse_several_trains",
    "resolve",
    "train_config",
]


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
    #: every train's passage: train 1's, then the ``[[trains]]`` entries
    passages: tuple[Passage, ...]
    bearings: BearingSet
    plan: RunPlan

    @property
    def passage(self) -> Passage:
        """Train 1's passage."""
        return self.passages[0]

    @property
    def n_tracks(self) -> int:
        """Tracks on the deck (1, or 2 with ``[second_track]``)."""
        return len(self.scenario.track_offsets_m)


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


def _check_kinds(
    scenario: Scenario,
    entry: TrainModelEntry,
    cfg: TrainConfig | None = None,
    where: str = "[train]",
) -> None:
    """Refuse a vehicle whose kind the train model cannot run (one line, exit status 2);
    ``cfg`` is the train's record (default: ``[train]``), ``where`` names it."""
    cfg = scenario.train if cfg is None else cfg
    cars = "[[train.cars]]" if where == "[train]" else f"{where} [[trains.cars]]"
    for k, car in enumerate(cfg.cars):
        car_kind = vehicle_kind(car.vehicle)
        if car_kind is not VehicleKind.FULL:
            raise InputError(
                f"{cars} entry {k + 1}: vehicle {_shown(car.vehicle)!r} has kind = "
                f"{getattr(car_kind, 'value', None)!r}; allowed: full vehicles (a formation is "
                "a train of 35-DOF cars)"
            )
    if cfg.cars and not entry.formations:
        allowed = " or ".join(repr(m.value) for m, e in TRAIN_MODELS.items() if e.formations)
        raise InputError(f"{cars} needs train.model = {allowed}")
    kinds = entry.vehicle_kinds
    kind = vehicle_kind(cfg.vehicle)
    if kind in kinds:
        return
    if isinstance(cfg.vehicle, str):
        allowed = [n for n, k in LIBRARY_NAMES.items() if k in kinds]
        raise InputError(
            f"{where} vehicle = {cfg.vehicle!r} is not a vehicle of train.model = "
            f"{cfg.model.value!r}; allowed: {', '.join(allowed)}, or a vehicle file"
        )
    raise InputError(
        f"{where} vehicle {cfg.vehicle.name!r} has kind = {kind.value!r}, which train.model = "
        f"{cfg.model.value!r} cannot run; allowed: kind = "
        f"{' or '.join(repr(k.value) for k in kinds)}"
    )


def _consist(scenario: Scenario, entry: TrainModelEntry, k: int = 0) -> Consist:
    """Train ``k``'s consist by the train model; a vehicle object's own refusal becomes one
    input line (the car length must exceed the car's axle span, a formation shares one wheel
    geometry, a wheelset CoG sits at the wheel radius, …)."""
    cfg = train_config(scenario, k)
    if k > 0:
        _check_kinds(scenario, entry, cfg, f"[[trains]] entry {k}")
    try:
        return entry.consist(cfg)
    except ValueError as exc:
        where = "[train]" if k == 0 else f"[[trains]] entry {k}:"
        raise InputError(f"{where} vehicle {_shown(cfg.vehicle)!r}: {exc}") from None


def _travel_m(deck: DeckLine, length_m: float, start_m: float, direction: int) -> float:
    """How far a train of ``length_m`` whose leading axle starts at ``start_m`` travels
    until its last axle has left the bridge, towards +x (``direction`` 1) or −x."""
    if direction > 0:
        return deck.bridge_end_m + length_m - start_m
    return start_m + length_m - deck.bridge_start_m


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
    travel = _travel_m(deck, -float(consist.axle_offsets_m.min()), start, 1)
    if cfg.direction_sign < 0:  # the mirror image: its lead-in beyond the bridge end
        start = deck.bridge_end_m + (deck.bridge_start_m - start)
    passage = Passage(
        consist=consist,
        speed_m_per_s=v,
        car_length_m=cfg.car_length_m,
        n_cars=cfg.n_cars,
        start_m=start,
        travel_m=travel,
        direction=cfg.direction_sign,
        track=cfg.track_number,
    )
    end = passage.travel_m / v + run.run_out_time_s
    n_steps = math.ceil(end / run.time_step_s)
    decimate = max(1, round(run.output_interval_s / run.time_step_s))
    return passage, RunPlan(start, n_steps * run.time_step_s, n_steps, decimate)


def train_config(scenario: Scenario, k: int) -> TrainConfig:
    """Train ``k``'s record as a ``[train]`` (0: train 1 itself; k ≥ 1: ``trains[k]`` with
    the model and the wheel–rail contact keys of ``[train]``)."""
    if k == 0:
        return scenario.train
    entry = scenario.trains[k - 1]
    return scenario.train.model_copy(
        update={
            "vehicle": entry.vehicle,
            "n_cars": entry.n_cars,
            "speed_km_per_h": entry.speed_km_per_h,
            "car_length_m": entry.car_length_m,
            "cars": entry.cars,
        }
    )


def _clear_zone(scenario: Scenario, track: type[TrackBuilder], deck: DeckLine):
    """(lo, hi): at t = 0 every train stands off this x range (the FE rails, or the bridge
    on ``track.model = "none"``), a +x train before ``lo``, a −x train beyond ``hi``."""
    lo = track.wheel_start_m(scenario.track, deck)
    if lo is None:
        return deck.bridge_start_m, deck.bridge_end_m
    return lo, deck.bridge_end_m + (deck.bridge_start_m - lo)  # the FE approach is symmetric


def _further_starts(scenario: Scenario, first: Passage, deck: DeckLine, zone):
    """x of each further train's leading axle at t = 0 and train 1's (module docstring of
    :func:`plan_trains`)."""
    s1, v1, d1 = first.start_m, first.speed_m_per_s, first.direction
    starts = []
    for k, entry in enumerate(scenario.trains):
        key = f"[[trains]] entry {k + 1}"
        d, v = entry.direction.sign, entry.speed_m_per_s
        if entry.start_m is not None:
            starts.append(entry.start_m)
        elif entry.meet_at_m is not None:
            if not deck.bridge_start_m <= entry.meet_at_m <= deck.bridge_end_m:
                raise InputError(
                    f"{key}: meet_at_m = {entry.meet_at_m:g} is off the bridge; allowed: "
                    f"{deck.bridge_start_m:g} <= meet_at_m <= {deck.bridge_end_m:g}"
                )
            if entry.track == first.track:
                raise InputError(
                    f"{key}: meet_at_m with track = {entry.track}, train 1's: trains on one "
                    "track cannot meet; allowed: meet_at_m for a train on the other track"
                )
            t_meet = d1 * (entry.meet_at_m - s1) / v1  # train 1's front reaches the point
            starts.append(entry.meet_at_m - d * v * t_meet)
        else:  # its lead-in before the end it enters by, as train 1's
            starts.append(s1 if d == d1 else deck.bridge_end_m + (deck.bridge_start_m - s1))
    starts = np.array([s1, *starts])
    signs = np.array([d1, *(e.direction.sign for e in scenario.trains)])
    speeds = np.array([v1, *(e.speed_m_per_s for e in scenario.trains)])
    lo, hi = zone
    late = np.where(signs > 0, (starts - lo) / speeds, (hi - starts) / speeds)  # > 0: on it
    if late.max() > 1e-12:
        fixed = [k for k, e in enumerate(scenario.trains) if e.start_m is not None]
        if fixed:
            k = int(np.argmax(late))  # 0: train 1; k ≥ 1: [[trains]] entry k
            entry = scenario.trains[k - 1] if k > 0 else None
            how = (
                f"start_m = {starts[k]:g}"
                if entry is not None and entry.start_m is not None
                else f"its meeting point (start {starts[k]:.4g} m)"
            )
            where = "[train]" if k == 0 else f"[[trains]] entry {k}"
            raise InputError(
                f"{where}: {how} puts its leading axle on the "
                f"{'FE track' if hi > deck.bridge_end_m else 'bridge'} at t = 0 while another "
                f"train has a fixed start_m; allowed: start_m <= {lo:g} (direction '+x') or "
                f">= {hi:g} ('-x'), or meet_at_m without fixed starts"
            )
        # a meeting the trains cannot reach from clear starts: start them all earlier
        starts = starts - signs * speeds * late.max()
    return starts


def _order(a: Passage, b: Passage, t: float) -> int:
    """+1 if ``a`` runs wholly ahead of ``b`` at ``t`` (both one way), −1 if behind, 0 if
    they overlap."""
    ea, eb = a.path_at(t), b.path_at(t)
    if ea[0] < eb[1] and eb[0] < ea[1]:
        return 0
    ahead = ea[0] >= eb[1] if a.direction > 0 else ea[1] <= eb[0]
    return 1 if ahead else -1


def _check_same_track(scenario: Scenario, passages, end_s: float) -> None:
    """Trains on one track run one way and never overlap: neither at t = 0 nor at the end,
    and the one ahead stays ahead (their gap changes linearly in time, so a train that
    would drive through another is ahead at one end and behind at the other)."""
    for i, a in enumerate(passages):
        for j in range(i + 1, len(passages)):
            b = passages[j]
            if a.track != b.track:
                continue
            name = f"trains {i + 1} and {j + 1} on track {a.track}"
            if a.direction != b.direction:
                raise InputError(
                    f"{name} run towards each other; allowed: one direction on one track"
                )
            start, end = _order(a, b, 0.0), _order(a, b, end_s)
            for t, order in ((0.0, start), (end_s, end)):
                if order == 0:
                    ea, eb = a.path_at(t), b.path_at(t)
                    raise InputError(
                        f"{name} overlap at t = {t:g} s (x = {max(ea[0], eb[0]):.4g} … "
                        f"{min(ea[1], eb[1]):.4g} m); allowed: start_m that keeps them apart"
                    )
            if start != end:
                raise InputError(
                    f"{name}: the one behind catches up with the one ahead before t = "
                    f"{end_s:g} s; allowed: a slower follower, or a start_m farther behind"
                )


def plan_trains(
    scenario: Scenario, first: Passage, plan: RunPlan, consists, track, deck: DeckLine
) -> tuple[tuple[Passage, ...], RunPlan]:
    """Every train's passage and the plan that covers them all.

    A further train starts at its ``start_m``; or where it must stand at t = 0 for its
    leading axle to meet train 1's at ``meet_at_m`` (speeds constant); or, with neither,
    ``run.lead_in_length_m`` before the bridge end it enters by. At t = 0 every train
    stands clear of the FE rails (a +x train before them, a −x train beyond them); a
    meeting that needs a train on them then starts all trains earlier by the same time.
    The run lasts until the last train's last axle has left the bridge, plus
    ``run.run_out_time_s``.
    """
    if not scenario.trains:
        return (first,), plan

    zone = _clear_zone(scenario, track, deck)
    starts = _further_starts(scenario, first, deck, zone)
    entries = [None, *scenario.trains]
    passages = []
    all_consists = [first.consist, *consists]
    for k, (entry, consist, start) in enumerate(zip(entries, all_consists, starts, strict=True)):
        cfg = train_config(scenario, k)
        d = first.direction if entry is None else entry.direction.sign
        travel = _travel_m(deck, -float(consist.axle_offsets_m.min()), start, d)
        passages.append(
            Passage(
                consist=consist,
                speed_m_per_s=cfg.speed_m_per_s,
                car_length_m=cfg.car_length_m,
                n_cars=cfg.n_cars,
                start_m=float(start),
                travel_m=float(travel),
                direction=d,
                track=first.track if entry is None else entry.track,
            )
        )
    run = scenario.run
    end = max(p.travel_m / p.speed_m_per_s for p in passages) + run.run_out_time_s
    n_steps = math.ceil(end / run.time_step_s)
    plan = RunPlan(passages[0].start_m, n_steps * run.time_step_s, n_steps, plan.decimate)
    _check_same_track(scenario, passages, plan.end_time_s)
    return tuple(passages), plan


def refuse_several_trains(scenario: Scenario, command: str) -> None:
    """Refuse, for ``command``, a scenario whose train is not one train on track 1 towards
    +x (``railbridge assess`` and ``identify`` load track 1 with one train; one line)."""
    train = scenario.train
    if scenario.trains or train.track_number != 1 or train.direction_sign != 1:
        raise InputError(
            f"{command} runs one train on track 1 towards +x; the scenario has "
            f"{len(scenario.trains)} [[trains]] entries, train.track = {train.track_number}, "
            f"train.direction = {'+x' if train.direction_sign > 0 else '-x'}; allowed: no "
            "[[trains]], train.track = 1 and train.direction = '+x' (a [second_track] may stay)"
        )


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
    further = [_consist(scenario, entry, k) for k in range(1, len(scenario.trains) + 1)]
    passages, plan = plan_trains(scenario, passage, plan, further, track, deck)
    passage = passages[0]
    bearings = bearing_set(
        scenario.bearings,
        scenario.bridge,
        scenario.damage,
        passage.speed_m_per_s,
        passage.car_length_m,
    )
    return Setup(scenario, entry, track, deck, passages, bearings, plan)
