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
    and travels ``travel_m`` until the last axle has left the last girder.

    ``car_length_m`` is the coupler-to-coupler length the bearings' loop law takes its
    loading frequency from (2π v / L_car); ``n_cars`` the number of car records a run keeps.
    """

    consist: Consist
    speed_m_per_s: float
    car_length_m: float
    n_cars: int
    start_m: float
    travel_m: float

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
        """x of the leading axle at ``time_s``: x₀ + v t."""
        return self.start_m + self.speed_m_per_s * np.asarray(time_s, dtype=float)
