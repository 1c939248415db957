"""Legend labels of the carbody figure: a run of several trains names each car's train."""

from __future__ import annotations

import numpy as np
import xarray as xr

from railbridge.plot.results import _car_labels


def test_cars_are_counted_within_their_train():
    one = xr.Dataset(coords={"car": [1, 2, 3]})
    assert _car_labels(one) == ["car 1", "car 2", "car 3"]
    two = xr.Dataset(coords={"car": [1, 2, 3], "car_train": ("car", np.array([1, 1, 2]))})
    assert _car_labels(two) == ["train 1 car 1", "train 1 car 2", "train 2 car 1"]
