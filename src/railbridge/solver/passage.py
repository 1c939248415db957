"""A train's passage over the bridge: its vehicles, axles, speed, start and travel.

The one home of what every user of a train needs (DESIGN §4): the coupled run, its
preflight, the design assessment's moving forces and the identification's forward model
all take a :class:`Passage` from :func:`railbridge.solver.setup.resolve`, so the speed is
converted from km/h once (``TrainConfig.speed_m_per_s``) and the axles are laid out by the
train model's own entry (:data:`railbridge.solver.trains.TRAIN_MODELS`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = ["Consist", "Passage"]


@dataclass(frozen=True)
class Consist:
    """The train as its model runs it: the vehicle object (a ``Train`` of 35-DOF cars, a
    ``MovingForceTrain`` or a ``SprungMass``), the axle offsets behind the leading axle
    (≤ 0) and the static load of each axle."""

    vehicle: Any
    axle_offsets_m: NDArray
    axle_loads_N: NDArray


@dataclass(frozen=True)
class Passage:
    """A consist moving at constant speed: the leading axle stands at ``start_m`` at t = 0
    and travels ``travel_m`` until the last axle has left the last girder it crosses.

    ``car_length_m`` is the coupler-to-coupler length the bearings' loop law takes its
    loading frequency from (2π v / L_car); ``n_cars`` the number of car records a run keeps.
    """

    consist: Consist
    speed_m_per_s: float
    car_length_m: float
    n_cars: int
    start_m: float
    travel_m: float
    #: +1: along +x (from the first girder to the last); −1: the other way
    direction: int = 1
    #: the track it runs on (1, or 2 on a double-track deck)
    track: int = 1

    @property
    def vehicle(self) -> Any:
        """The consist's vehicle object."""
        return self.consist.vehicle

    @property
    def axle_offsets_m(self) -> NDArray:
        """Axle offsets behind the leading axle (≤ 0)."""
        return self.consist.axle_offsets_m

    @property
    def axle_loads_N(self) -> NDArray:
        """Static load of each axle."""
        return self.consist.axle_loads_N

    @property
    def length_m(self) -> float:
        """Leading to last axle."""
        return -float(np.min(self.axle_offsets_m))

    def leading_axle_m(self, time_s: NDArray | float) -> NDArray:
        """x of the leading axle at ``time_s``: x₀ ± v t (the sign: ``direction``)."""
        return self.start_m + self.direction * self.speed_m_per_s * np.asarray(time_s, float)

    def axle_x_m(self, time_s: float) -> NDArray:
        """x of every axle at ``time_s`` (the offsets lie behind the leading axle)."""
        return self.start_m + self.direction * (self.speed_m_per_s * time_s + self.axle_offsets_m)

    def path_at(self, time_s: float) -> tuple[float, float]:
        """The x range (low, high) the train occupies at ``time_s``, leading to last axle."""
        front = float(self.leading_axle_m(time_s))
        rear = front - self.direction * self.length_m
        return (min(front, rear), max(front, rear))

    def path_m(self, end_time_s: float) -> tuple[float, float]:
        """The x range its axles cover from t = 0 to ``end_time_s`` (low, high)."""
        a = self.start_m + self.direction * self.axle_offsets_m.min()  # last axle at t = 0
        b = self.leading_axle_m(end_time_s)
        return (min(a, float(b)), max(a, float(b)))
