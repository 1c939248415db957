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

import numpy as np

from railbridge.vehicle.dofs import TrainDofs, train_dofs
from railbridge.vehicle.records import Vehicle
from railbridge.vehicle.simple import MovingForceTrain
from railbridge.vehicle.static import GRAVITY_M_PER_S2, StaticEquilibrium, static_equilibrium
from railbridge.vehicle.suspension import body_positions

__all__ = [
    "SIDE_NAMES",
    "Train",
    "make_formation",
    "moving_forces_from_train",
]

SIDE_NAMES: tuple[str, ...] = ("left", "right")
"""Wheel sides in array order; left is +y."""


@dataclass(frozen=True)
class Train:
    """Cars running at one constant speed: ``n_cars`` copies of ``vehicle`` at spacing
    ``car_length_m``, or a formation of different cars (``formation``).

    ``formation`` is one (vehicle, car length) per car, in order from the front; when it is
    given, ``vehicle`` is its first car's and ``n_cars`` its length (:func:`make_formation`).
    Consecutive cars' centres are (L_k + L_{k+1}) / 2 apart, L being the coupler-to-coupler
    length of each car. All cars share the wheel radius and rolling-circle spacing, so the
    contact geometry is one for the train.
    """

    vehicle: Vehicle
    n_cars: int
    speed_m_per_s: float
    car_length_m: float
    formation: tuple[tuple[Vehicle, float], ...] | None = None

    def __post_init__(self) -> None:
        if self.n_cars < 1:
            raise ValueError(f"Train.n_cars = {self.n_cars} is invalid; allowed: >= 1")
        if not self.speed_m_per_s > 0.0:
            raise ValueError(f"Train.speed_m_per_s = {self.speed_m_per_s} is invalid; allowed: > 0")
        if self.formation is not None and len(self.formation) != self.n_cars:
            raise ValueError(
                f"Train.formation has {len(self.formation)} cars, n_cars = {self.n_cars}"
            )
        first = self.vehicle.geometry
        for k, (car, length) in enumerate(self.cars):
            span = car.geometry.overall_axle_span_m
            if not length > span:
                raise ValueError(
                    f"car {k + 1}: car_length_m = {length} is invalid; allowed: > {span} m, "
                    f"the first-to-last axle distance of vehicle {car.name!r}"
                )
            for name in ("wheel_radius_m", "rolling_circle_half_distance_m"):
                if getattr(car.geometry, name) != getattr(first, name):
                    raise ValueError(
                        f"car {k + 1} ({car.name!r}): geometry.{name} = "
                        f"{getattr(car.geometry, name)} differs from the first car's "
                        f"{getattr(first, name)}; allowed: one wheel geometry for the train"
                    )

    @cached_property
    def cars(self) -> tuple[tuple[Vehicle, float], ...]:
        """(vehicle, car length) of every car, from the front."""
        if self.formation is not None:
            return self.formation
        return ((self.vehicle, self.car_length_m),) * self.n_cars

    @property
    def uniform(self) -> bool:
        """All cars are the same vehicle (the equations then share one set of matrices)."""
        return all(car is self.vehicle or car == self.vehicle for car, _ in self.cars)

    @cached_property
    def dofs(self) -> TrainDofs:
        """Integer DOF map of the whole train."""
        return train_dofs(self.n_cars)

    @cached_property
    def static(self) -> StaticEquilibrium:
        """Static equilibrium of the first car (of every car, if the train is uniform)."""
        return static_equilibrium(self.vehicle, GRAVITY_M_PER_S2)

    @cached_property
    def car_statics(self) -> tuple[StaticEquilibrium, ...]:
        """Static equilibrium of each car (computed once per distinct vehicle)."""
        solved: list[tuple[Vehicle, StaticEquilibrium]] = [(self.vehicle, self.static)]
        out = []
        for car, _ in self.cars:
            found = next((st for v, st in solved if v == car), None)
            if found is None:
                found = static_equilibrium(car, GRAVITY_M_PER_S2)
                solved.append((car, found))
            out.append(found)
        return tuple(out)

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
        if self.formation is None:
            return -lead - self.car_length_m * np.arange(self.n_cars)
        lengths = np.array([length for _, length in self.cars])
        spacing = 0.5 * (lengths[:-1] + lengths[1:])
        return -lead - np.concatenate([[0.0], np.cumsum(spacing)])

    @cached_property
    def axle_offsets_m(self) -> np.ndarray:
        """x of each axle relative to the leading axle (n_cars, 4); axle 1 of car 1 is 0."""
        axle_x = np.stack([body_positions(car)[3:, 0] for car, _ in self.cars])
        offsets = self.car_centre_offsets_m[:, None] + axle_x
        offsets.setflags(write=False)
        return offsets

    @cached_property
    def bogie_half_distances_m(self) -> np.ndarray:
        """Half the bogie-centre distance of each car (n_cars,)."""
        return np.array([car.geometry.bogie_half_distance_m for car, _ in self.cars])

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
        """Static vertical wheel loads (n_cars, 4, 2) on rigid level track, each car's own."""
        if self.formation is None:
            return np.broadcast_to(self.static.wheel_loads_N, (self.n_cars, 4, 2))
        return np.stack([st.wheel_loads_N for st in self.car_statics])

    @property
    def static_wheelset_forces(self) -> np.ndarray:
        """Static generalised rail-on-wheelset forces (n_cars, 4, 5), f_wr,static."""
        if self.formation is None:
            return np.broadcast_to(self.static.wheelset_forces, (self.n_cars, 4, 5))
        return np.stack([st.wheelset_forces for st in self.car_statics])

    @property
    def weight_N(self) -> float:
        """Total weight of the train."""
        return float(sum(st.weight_N for st in self.car_statics))


def make_formation(cars, speed_m_per_s: float) -> Train:
    """A train of different cars: ``cars`` is (vehicle, count, car length) per group, in
    order from the front, e.g. two power cars, six trailers."""
    formation = tuple(
        (vehicle, float(length)) for vehicle, count, length in cars for _ in range(int(count))
    )
    if not formation:
        raise ValueError("a formation needs at least one car")
    first, length = formation[0]
    return Train(first, len(formation), speed_m_per_s, length, formation)


def moving_forces_from_train(train: Train) -> MovingForceTrain:
    """The static axle loads of a full train as moving forces (same axle positions)."""
    return MovingForceTrain(
        name=f"{train.vehicle.name}_moving_force",
        axle_offsets_m=tuple(train.axle_offsets_m.ravel()),
        axle_loads_N=tuple(np.asarray(train.static_wheel_loads_N).sum(axis=2).ravel()),
    )
