"""A train: N identical vehicles at constant spacing, running at one constant speed.

What the contact layer needs from here:

- the DOF map (:attr:`Train.dofs`),
- the wheel positions: wheel x at time t is ``x0 + v t + axle_offsets_m[car, axle]``, with
  x0 the position of the leading axle at t = 0 and the offsets ≤ 0 (behind it);
- per wheel the nominal lateral position of its rolling circle (left +b, right −b), the
  rolling radius, and the labels ``car1.axle1.left`` (DESIGN §5), axle 1 leading;
- the static wheel loads (the vehicle is at static equilibrium for q = 0).

Cars are not coupled to one another (the seed's train model; couplers carry no vertical or
lateral force), so the dynamics of each car is independent apart from the track.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any, Protocol

import numpy as np

from railbridge.vehicle.dofs import TrainDofs, train_dofs
from railbridge.vehicle.library import vehicle_by_name
from railbridge.vehicle.params import Vehicle
from railbridge.vehicle.static import GRAVITY_M_PER_S2, StaticEquilibrium, static_equilibrium
from railbridge.vehicle.suspension import body_positions

__all__ = ["SIDE_NAMES", "Train", "TrainLike", "make_train", "train_from_config"]

SIDE_NAMES: tuple[str, ...] = ("left", "right")
"""Wheel sides in array order; left is +y."""


@dataclass(frozen=True)
class Train:
    """N identical vehicles at spacing ``car_length_m`` running at ``speed_m_per_s``."""

    vehicle: Vehicle
    n_cars: int
    speed_m_per_s: float
    car_length_m: float

    def __post_init__(self) -> None:
        if self.n_cars < 1:
            raise ValueError(f"Train.n_cars = {self.n_cars} is invalid; allowed: >= 1")
        if not self.speed_m_per_s > 0.0:
            raise ValueError(f"Train.speed_m_per_s = {self.speed_m_per_s} is invalid; allowed: > 0")
        span = self.vehicle.geometry.overall_axle_span_m
        if not self.car_length_m > span:
            raise ValueError(
                f"Train.car_length_m = {self.car_length_m} is invalid; allowed: > {span} m, "
                f"the first-to-last axle distance of vehicle {self.vehicle.name!r}"
            )

    @cached_property
    def dofs(self) -> TrainDofs:
        """Integer DOF map of the whole train."""
        return train_dofs(self.n_cars)

    @cached_property
    def static(self) -> StaticEquilibrium:
        """Static equilibrium of one car (all cars are identical)."""
        return static_equilibrium(self.vehicle, GRAVITY_M_PER_S2)

    @property
    def wheel_radius_m(self) -> float:
        return self.vehicle.geometry.wheel_radius_m

    @property
    def wheel_lateral_positions_m(self) -> np.ndarray:
        """Nominal lateral position of the rolling circles (2,): (+b, −b), left then right."""
        b = self.vehicle.geometry.rolling_circle_half_distance_m
        return np.array([b, -b])

    @cached_property
    def car_centre_offsets_m(self) -> np.ndarray:
        """x of each car centre relative to the leading axle (n_cars,), ≤ 0."""
        lead = self.vehicle.geometry.overall_axle_span_m / 2.0
        return -lead - self.car_length_m * np.arange(self.n_cars)

    @cached_property
    def axle_offsets_m(self) -> np.ndarray:
        """x of each axle relative to the leading axle (n_cars, 4); axle 1 of car 1 is 0."""
        axle_x = body_positions(self.vehicle)[3:, 0]  # wheelsets, from the car centre
        offsets = self.car_centre_offsets_m[:, None] + axle_x[None, :]
        offsets.setflags(write=False)
        return offsets

    def wheel_x_m(self, time_s: np.ndarray | float, leading_axle_x0_m: float) -> np.ndarray:
        """Track position of every axle at the given times, shape (*time.shape, n_cars, 4).

        x = x0 + v t + offset (both wheels of an axle share it).
        """
        t = np.asarray(time_s, dtype=float)[..., None, None]
        return leading_axle_x0_m + self.speed_m_per_s * t + self.axle_offsets_m

    @cached_property
    def wheel_labels(self) -> tuple[str, ...]:
        """Labels ``car{i}.axle{j}.{left|right}`` in (car, axle, side) order (8 n_cars)."""
        return tuple(
            f"car{c + 1}.axle{a + 1}.{side}"
            for c in range(self.n_cars)
            for a in range(4)
            for side in SIDE_NAMES
        )

    @property
    def static_wheel_loads_N(self) -> np.ndarray:
        """Static vertical wheel loads (n_cars, 4, 2) on rigid level track."""
        return np.broadcast_to(self.static.wheel_loads_N, (self.n_cars, 4, 2))

    @property
    def static_wheelset_forces(self) -> np.ndarray:
        """Static generalised rail-on-wheelset forces (n_cars, 4, 5), f_wr,static."""
        return np.broadcast_to(self.static.wheelset_forces, (self.n_cars, 4, 5))

    @property
    def weight_N(self) -> float:
        """Total weight of the train."""
        return self.n_cars * self.static.weight_N


def make_train(
    vehicle: Vehicle | str, n_cars: int, speed_m_per_s: float, car_length_m: float
) -> Train:
    """Build a :class:`Train` from a vehicle (or its library name)."""
    if isinstance(vehicle, str):
        vehicle = vehicle_by_name(vehicle)
    return Train(vehicle, n_cars, speed_m_per_s, car_length_m)


class TrainLike(Protocol):
    """What :func:`train_from_config` reads: the scenario's ``[train]`` table."""

    vehicle: Any  # a library name or a vehicle definition
    n_cars: int
    car_length_m: float

    @property
    def speed_m_per_s(self) -> float: ...


def train_from_config(config: TrainLike) -> Train:
    """Build the full-model train of a scenario ``[train]`` record (duck-typed, so that this
    subsystem need not import :mod:`railbridge.params`)."""
    from railbridge.vehicle.catalog import resolve_vehicle  # catalog imports this module

    vehicle = resolve_vehicle(config.vehicle)
    if not isinstance(vehicle, Vehicle):
        raise ValueError(
            f"vehicle {vehicle.name!r} is not a full vehicle; allowed: a kind = 'full' vehicle"
        )
    return make_train(vehicle, config.n_cars, config.speed_m_per_s, config.car_length_m)
