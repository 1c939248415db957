"""Results of a run with more than one train: one record, every train labelled.

A run's result keeps the single-train layout (DESIGN §5): the ``wheel``, ``car`` and
``axle`` dimensions simply hold every train's wheels, cars and axles one train after the
other, train 1 first. Train 1's wheel labels are unchanged (``car1.axle1.left``); a
further train's carry its number (``train2.car1.axle1.left``), and cars are numbered on
through the trains (train 2's first car is car 9 behind an 8-car train 1). What belongs to
which train is said by coordinates on those dimensions, ``wheel_train``, ``car_train`` and
``axle_train``, and per train by variables on a ``train`` dimension: its track,
direction, speed, start, span entry and exit times, and every train indicator reduced over
its own wheels and cars (``<indicator>_by_train``). The ``max_*`` summaries stay the
maxima over all trains, so a verdict speaks for the worst train; the table of ``railbridge
run`` adds a block per train (:func:`railbridge.indicators.indicator_table`).

A single-train result gets none of this and is the same as before.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from railbridge.indicators import INDICATORS, Group, Indicator, by_group
from railbridge.results import RunHistory
from railbridge.solver.passage import Passage

__all__ = ["joined_history", "train_span_times", "with_trains"]


def joined_history(histories: Sequence[RunHistory]) -> RunHistory:
    """One history of every train's wheels and cars, train 1 first (module docstring); the
    structure's records are the same in every train's history (the first one's is kept)."""
    if len(histories) == 1:
        return histories[0]
    first = histories[0]
    labels = list(first.wheel_labels)
    for k, h in enumerate(histories[1:], start=2):
        labels += [f"train{k}.{label}" for label in h.wheel_labels]
    return RunHistory(
        time_s=first.time_s,
        observed_displacement=first.observed_displacement,
        observed_velocity=first.observed_velocity,
        observed_acceleration=first.observed_acceleration,
        wheel_vertical_force_N=np.concatenate([h.wheel_vertical_force_N for h in histories], 1),
        wheel_lateral_force_N=np.concatenate([h.wheel_lateral_force_N for h in histories], 1),
        static_wheel_load_N=np.concatenate([h.static_wheel_load_N for h in histories]),
        wheel_labels=tuple(labels),
        carbody_vertical_acceleration=np.concatenate(
            [h.carbody_vertical_acceleration for h in histories], 1
        ),
        carbody_lateral_acceleration=np.concatenate(
            [h.carbody_lateral_acceleration for h in histories], 1
        ),
    )


def train_span_times(
    passage: Passage, girder_start_m: np.ndarray, girder_end_m: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """When the leading axle reaches each girder and when the last axle leaves it (s): at
    the girder's start going +x, at its end going −x."""
    v, d, length = passage.speed_m_per_s, passage.direction, passage.length_m
    start, end = np.asarray(girder_start_m, float), np.asarray(girder_end_m, float)
    if d > 0:
        return (start - passage.start_m) / v, (end - passage.start_m + length) / v
    return (passage.start_m - end) / v, (passage.start_m - start + length) / v


def _per_train_value(ds: xr.Dataset, ind: Indicator, k: int) -> float:
    """Indicator ``ind`` over train ``k``'s own wheels, axles and cars."""
    own = {
        dim: np.flatnonzero(ds[f"{dim}_train"].values == k)
        for dim in ("wheel", "axle", "car")
        if f"{dim}_train" in ds.coords
    }
    return ind.value(ds.isel(own))


def with_trains(
    ds: xr.Dataset,
    passages: Sequence[Passage],
    histories: Sequence[RunHistory],
    structure,
    indicators: Sequence[Indicator] = INDICATORS,
) -> xr.Dataset:
    """``ds`` with its trains labelled (module docstring)."""
    out = ds.copy()
    n = len(passages)
    wheels = np.concatenate(
        [np.full(h.static_wheel_load_N.size, k) for k, h in enumerate(histories, 1)]
    )
    cars = np.concatenate([np.full(h.n_cars, k) for k, h in enumerate(histories, 1)])
    out = out.assign_coords(
        train=("train", np.arange(1, n + 1), {"units": "1", "long_name": "train number"}),
        wheel_train=("wheel", wheels, {"units": "1", "long_name": "train of the wheel"}),
        car_train=("car", cars, {"units": "1", "long_name": "train of the car"}),
    )
    if "axle" in out.dims:
        out = out.assign_coords(
            axle_train=("axle", wheels[0::2], {"units": "1", "long_name": "train of the axle"})
        )
    geo = structure.full.geometry
    entry, leave = zip(
        *(train_span_times(p, geo.girder_start_m, geo.girder_end_m) for p in passages),
        strict=True,
    )
    per_train = {
        "train_track": ([p.track for p in passages], "1", "track the train runs on"),
        "train_direction": (
            [p.direction for p in passages],
            "1",
            "direction of travel along x (+1 or -1)",
        ),
        "train_speed": ([p.speed_m_per_s for p in passages], "m s-1", "train speed"),
        "train_leading_axle_start": (
            [p.start_m for p in passages],
            "m",
            "x of the leading axle at t = 0",
        ),
    }
    for name, (values, units, long_name) in per_train.items():
        out[name] = xr.DataArray(
            np.asarray(values), dims=("train",), attrs={"units": units, "long_name": long_name}
        )
    for name, values, what in (
        ("train_span_entry_time", entry, "the leading axle reaches the girder"),
        ("train_span_exit_time", leave, "the last axle leaves the girder"),
    ):
        out[name] = xr.DataArray(
            np.asarray(values),
            dims=("train", "span"),
            attrs={"units": "s", "long_name": f"time {what}"},
        )
    for ind in by_group(Group.TRAIN, indicators):
        if ind.name not in out or not all(s in out for s in ind.sources):
            continue
        out[f"{ind.name}_by_train"] = xr.DataArray(
            [_per_train_value(out, ind, k) for k in range(1, n + 1)],
            dims=("train",),
            attrs={"units": ind.units, "long_name": f"{ind.long_name}, per train"},
        )
    return out
