"""Preflight and resolve ask the table entries and do not branch on the model (issue 26): a
stand-in track builder or train-model entry, put in the table and nowhere else, changes what
they check and estimate. Nothing is built; each test runs in well under a second."""

from __future__ import annotations

import dataclasses

import pytest

from railbridge.errors import InputError
from railbridge.params import default_scenario, scenario_from_dict
from railbridge.params.scenario import TrackModel, TrainModel
from railbridge.params.vehicle_schema import VehicleKind
from railbridge.solver.preflight import preflight
from railbridge.solver.setup import resolve
from railbridge.solver.trains import TRAIN_MODELS
from railbridge.structure.build import TRACK_BUILDERS
from railbridge.track.slab_track import SlabTrack


class _StandInTrack(SlabTrack):
    """The slab track with its own answers before the build."""

    @staticmethod
    def check(track) -> None:
        if track.fe_approach_length_m < 12.0:
            raise InputError("[track] fe_approach_length_m: the stand-in wants >= 12 m")

    @classmethod
    def estimate_dofs(cls, track, bridge, deck, pier_nodes) -> int:
        return 4321

    @staticmethod
    def wheel_start_m(track, deck) -> float:
        return -100.0


def test_preflight_takes_the_track_builders_check_estimate_and_start(monkeypatch):
    monkeypatch.setitem(TRACK_BUILDERS, TrackModel.SLAB, _StandInTrack)
    with pytest.raises(InputError, match="the stand-in wants"):
        preflight(default_scenario())
    sc = scenario_from_dict({"track": {"fe_approach_length_m": 12.0}})
    estimate = preflight(sc)
    assert estimate.n_dofs == 4321
    # the train starts where the builder says a wheel may start (min with the lead-in)
    assert estimate.setup.passage.start_m == -100.0
    assert estimate.setup.track_builder is _StandInTrack


def test_preflight_takes_the_train_models_kinds_and_time_step(monkeypatch):
    full = TRAIN_MODELS[TrainModel.FULL]

    def refuse(scenario, passage, track) -> None:
        raise InputError(f"[run] the stand-in refuses {passage.n_cars} cars")

    monkeypatch.setitem(
        TRAIN_MODELS, TrainModel.FULL, dataclasses.replace(full, check_time_step=refuse)
    )
    with pytest.raises(InputError, match="the stand-in refuses 8 cars"):
        preflight(default_scenario())
    monkeypatch.setitem(
        TRAIN_MODELS,
        TrainModel.FULL,
        dataclasses.replace(full, vehicle_kinds=(VehicleKind.SPRUNG_MASS,)),
    )
    with pytest.raises(InputError, match="allowed: yang_yau_1997"):
        resolve(default_scenario())


def test_the_recorded_numbers_follow_the_entry(monkeypatch):
    """What a run records per step (and so its memory) is the entry's: one car record for a
    model that keeps none per car."""
    sc = default_scenario()
    base = preflight(sc)
    full = TRAIN_MODELS[TrainModel.FULL]
    monkeypatch.setitem(
        TRAIN_MODELS, TrainModel.FULL, dataclasses.replace(full, records_cars=False)
    )
    fewer = preflight(sc)
    assert base.n_recorded - fewer.n_recorded == 4 * (sc.train.n_cars - 1)
    assert fewer.memory_bytes < base.memory_bytes
