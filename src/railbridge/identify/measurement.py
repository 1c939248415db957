"""A measured train passage: the file ``railbridge identify`` reads.

A measurement is a NetCDF file with a ``time`` coordinate (s) and any subset of the result
variables of :data:`railbridge.identify.table.CHANNEL_VARIABLES`, with the names, units and
dims ``railbridge run`` writes (``span`` or ``bearing`` and ``time``). Optional:

* dataset attr ``train_exit_time_s``: when the last axle left the bridge (the free decay
  starts then); a ``railbridge run`` result gives it from its stored scenario instead
  (end of record − ``run.run_out_time_s``);
* dataset attr ``train_speed_km_per_h`` (the loop law's bearing damping depends on it;
  default: the identification scenario's speed);
* dataset attr ``train_n_cars``: the number of cars of the passing train, of the
  identification scenario's vehicle (the quasi-static features need the axles' positions
  and loads; default: the scenario's);
* variable attr ``noise_sd``: the sensor's noise standard deviation, in the variable's units
  (default: none given; the channels are then weighed by their RMS).

Variables of other names are ignored and listed; the channels of a variable are the values
along its non-time dim (span 1 …, bearing labels). A channel that is NaN throughout is not
measured (the variables of one file share the ``bearing`` dim, so a force at one bearing
and deformations at others fill each other's gaps with NaN).
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railbridge.errors import InputError
from railbridge.identify.table import CHANNEL_VARIABLES, Channel
from railbridge.outputs import note_input

__all__ = ["MIN_FREE_DECAY_S", "Measurement", "read_measurement"]

#: Shortest free decay an identification accepts: five periods of the lowest family
#: (3.9 Hz) and the ≈ 1 s the first vertical mode needs to decay by e (ζ 2.9 %, 5.2 Hz).
MIN_FREE_DECAY_S = 1.0
#: The free decay starts this long after the last axle leaves: the rail's last deflection
#: under the leaving axle passes.
SETTLE_S = 0.05
#: What a measurement may say of its train: the scenario's own bounds (params.scenario).
SPEED_RANGE_KM_PER_H = (1e-3, 600.0)
N_CARS_RANGE = (1, 64)


@dataclass(frozen=True)
class Measurement:
    """The channels of a measurement file and what it says of the passage."""

    path: Path
    time_s: NDArray
    channels: tuple[Channel, ...]
    data: NDArray  # (n_channels, n_time)
    noise_sd: NDArray  # (n_channels,), NaN where not given
    exit_time_s: float
    speed_km_per_h: float | None
    ignored: tuple[str, ...]
    n_cars: int | None = None

    def select(self, labels: tuple[str, ...]) -> Measurement:
        """The same measurement with only the channels of these labels (``variable[index]``),
        to ask what a smaller sensor set would have told."""
        have = [ch.label for ch in self.channels]
        missing = [lab for lab in labels if lab not in have]
        if missing:
            raise InputError(f"{self.path}: no channel {missing[0]}; allowed: {', '.join(have)}")
        idx = [have.index(lab) for lab in labels]
        return replace(
            self,
            channels=tuple(self.channels[i] for i in idx),
            data=self.data[idx],
            noise_sd=self.noise_sd[idx],
        )

    def free_decay(self) -> tuple[NDArray, NDArray]:
        """Time and channels from :data:`SETTLE_S` after the train's exit."""
        keep = self.time_s >= self.exit_time_s + SETTLE_S
        return self.time_s[keep], self.data[:, keep]


def _exit_from_scenario(
    path: Path, ds: xr.Dataset
) -> tuple[float | None, float | None, int | None]:
    text = ds.attrs.get("scenario")
    if not isinstance(text, str):
        return None, None, None
    try:
        data = tomllib.loads(text)
        run_out = float(data["run"]["run_out_time_s"])
        speed = float(data["train"]["speed_km_per_h"])
        n_cars = int(data["train"]["n_cars"])
    except (tomllib.TOMLDecodeError, KeyError, TypeError, ValueError) as exc:
        raise InputError(f"{path}: its stored scenario cannot be read ({exc})") from None
    return float(ds["time"].values[-1]) - run_out, speed, n_cars


def _channels_of(path: Path, ds: xr.Dataset) -> tuple[list[Channel], list[NDArray], list[float]]:
    channels, rows, noise = [], [], []
    for name in CHANNEL_VARIABLES:
        if name not in ds:
            continue
        var = ds[name]
        if var.dims[-1] != "time" or var.ndim != 2:
            raise InputError(
                f"{path}: {name} has dims {var.dims}; allowed: (span, time) or (bearing, time)"
            )
        if var.dtype.kind not in "iuf":  # text, dates, booleans: not a sensor's signal
            raise InputError(f"{path}: {name} holds {var.dtype} values; allowed: numbers")
        try:
            sd = float(var.attrs.get("noise_sd", np.nan))
        except (TypeError, ValueError):
            sd = -1.0  # refused just below, with the value shown
        if not (np.isnan(sd) or sd >= 0.0):
            shown = var.attrs.get("noise_sd")
            raise InputError(f"{path}: {name}.noise_sd = {shown!r}; allowed: a number ≥ 0")
        dim = var.dims[0]
        if dim not in ("span", "bearing"):
            raise InputError(
                f"{path}: {name} has dims {var.dims}; allowed: (span, time) or (bearing, time)"
            )
        for value in var[dim].values:
            index = int(value) if dim == "span" else str(value)
            row = np.asarray(var.sel({dim: value}).values, float)
            if np.all(np.isnan(row)):
                continue  # not measured (variables of one file share the bearing dim)
            if not np.all(np.isfinite(row)):
                raise InputError(f"{path}: {name}[{index}] holds NaN or inf; allowed: finite")
            if np.ptp(row) == 0.0:  # a dead sensor: no mode, no weight's response
                raise InputError(
                    f"{path}: {name}[{index}] is constant ({row[0]:g}) over the record; "
                    "allowed: a measured signal (leave a dead channel out of the file)"
                )
            channels.append(Channel(name, index))
            rows.append(row)
            noise.append(sd)
    return channels, rows, noise


def _number_attr(
    path: Path, ds: xr.Dataset, name: str, kind: type, low: float, high: float, unit: str = ""
) -> float | int:
    """The dataset attribute ``name`` as one finite number of ``kind`` in [low, high]."""
    value = np.asarray(ds.attrs[name]).ravel()  # a netCDF attr: 0-d or (1,)
    shown = value.tolist()[0] if value.size == 1 else value.tolist()
    what = "an integer" if kind is int else "a finite number"
    if np.isfinite(low) or np.isfinite(high):
        what += f" from {low:g} to {high:g}" + (f" {unit}" if unit else "")
    ok_type = value.size == 1 and value.dtype.kind in ("iu" if kind is int else "iuf")
    if not ok_type or not np.isfinite(shown) or not low <= shown <= high:
        raise InputError(f"{path}: {name} = {shown!r}; allowed: {what}")
    return kind(shown)


def _check_timing(path: Path, t: NDArray, exit_s: float) -> None:
    """The train leaves within the record and a free decay of :data:`MIN_FREE_DECAY_S`
    follows: otherwise the features would be taken from the wrong part of the record."""
    if not np.isfinite(exit_s):
        raise InputError(f"{path}: train_exit_time_s = {exit_s!r}; allowed: a finite number")
    if exit_s < t[0]:
        raise InputError(
            f"{path}: train_exit_time_s = {exit_s:g} s is before the record begins "
            f"({t[0]:g} s); allowed: the time within the record when the last axle left"
        )
    if exit_s > t[-1]:
        raise InputError(
            f"{path}: train_exit_time_s = {exit_s:g} s is after the record ends ({t[-1]:g} s); "
            "allowed: the time within the record when the last axle left"
        )
    free = t[-1] - exit_s - SETTLE_S
    if free < MIN_FREE_DECAY_S:
        raise InputError(
            f"{path}: the record ends {max(free, 0.0):.2f} s after the train left "
            f"(train_exit_time_s = {exit_s:g}); allowed: ≥ {MIN_FREE_DECAY_S:g} s of free "
            "vibration (for a simulated one, run.run_out_time_s ≥ 2)"
        )


def read_measurement(path: str | Path) -> Measurement:
    """Read and check a measurement file (module docstring).

    Raises
    ------
    InputError
        Missing or unreadable file, no known channel, no time, or a free decay shorter
        than :data:`MIN_FREE_DECAY_S` — one line naming the file and what is allowed.
    """
    path = Path(path)
    note_input(path)
    if not path.is_file():
        raise InputError(f"{path}: measurement file not found")
    try:
        with xr.open_dataset(path, engine="h5netcdf") as opened:
            ds = opened.load()
    except (OSError, ValueError) as exc:
        raise InputError(f"{path}: not a NetCDF measurement file ({exc})") from None
    if "time" not in ds.coords or ds["time"].size < 16:
        raise InputError(f"{path}: no 'time' coordinate of ≥ 16 samples")
    t = np.asarray(ds["time"].values, float)
    if np.any(np.diff(t) <= 0.0) or np.ptp(np.diff(t)) > 1e-6 * np.median(np.diff(t)) + 1e-12:
        raise InputError(f"{path}: time is not uniformly increasing; allowed: a uniform sampling")
    channels, rows, noise = _channels_of(path, ds)
    if not channels:
        raise InputError(
            f"{path}: no channel railbridge identify reads; allowed variables: "
            + ", ".join(CHANNEL_VARIABLES)
        )
    exit_s, speed, n_cars = _exit_from_scenario(path, ds)
    if "train_exit_time_s" in ds.attrs:
        exit_s = _number_attr(path, ds, "train_exit_time_s", float, -np.inf, np.inf, "s")
    if "train_speed_km_per_h" in ds.attrs:
        speed = _number_attr(path, ds, "train_speed_km_per_h", float, *SPEED_RANGE_KM_PER_H, "km/h")
    if "train_n_cars" in ds.attrs:
        n_cars = _number_attr(path, ds, "train_n_cars", int, *N_CARS_RANGE)
    if exit_s is None:
        raise InputError(
            f"{path}: when the train left the bridge is not given; allowed: the attribute "
            "train_exit_time_s (s) or a railbridge result's stored scenario"
        )
    _check_timing(path, t, exit_s)
    ignored = tuple(str(v) for v in ds.data_vars if v not in CHANNEL_VARIABLES)
    return Measurement(
        path=path,
        time_s=t,
        channels=tuple(channels),
        data=np.vstack(rows),
        noise_sd=np.asarray(noise, float),
        exit_time_s=float(exit_s),
        speed_km_per_h=speed,
        ignored=ignored,
        n_cars=n_cars,
    )
