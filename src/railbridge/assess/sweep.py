"""Speed sweeps of moving-force trains: a coarse grid, refined around every peak.

EN 1991-2 §6.4.6.2 asks for the dynamic analysis at speeds from 40 m/s up to 1.2 × the
line's maximum speed "in small steps, refined near resonance". :func:`sweep_train` runs one
train over :func:`speed_grid` (step ≤ 10 km/h), finds the local maxima of the peak deck
acceleration and of the mid-span deflection (:func:`peak_speeds`) and fills the speeds
within one coarse step of each, and of each expected resonance speed v = f₁ D / i, with the
fine step (≤ 2 km/h). It returns one labelled
dataset per train (dims ``speed``, ``span``, ``bearing``), so the trains can run apart
(in parallel, cached) and be stacked afterwards (:func:`stack_trains`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railbridge.assess.engine import Engine, TrainCase, case_peaks

__all__ = [
    "PEAK_FRACTION",
    "VARIABLES",
    "SweepOptions",
    "peak_speeds",
    "speed_grid",
    "stack_trains",
    "sweep_train",
]

#: Local maxima below this fraction of a train's largest value are not refined: they do
#: not govern any check.
PEAK_FRACTION = 0.3

#: Envelope variables: (dims besides train and speed, units, long name).
VARIABLES: dict[str, tuple[tuple[str, ...], str, str]] = {
    "deck_acceleration": (
        ("span",),
        "m/s2",
        "peak vertical deck acceleration at the track, EN 1990 A2.4.4.2.1 band",
    ),
    "deck_deflection": (("span",), "m", "largest downward deck displacement at the track"),
    "midspan_deflection": (
        ("span",),
        "m",
        "largest downward deck displacement at the track at mid-span",
    ),
    "twist": ((), "m", "largest track twist over 3 m (gauge 1.435 m) from the deck's torsion"),
    "twist_x_m": ((), "m", "start of the 3 m window of the largest twist"),
    "end_rotation": (("span",), "rad", "largest rotation of the girder ends about y"),
    "bearing_force_min": (
        ("bearing",),
        "N",
        "least total bearing force, own weight included (z < 0: compression)",
    ),
    "bearing_force_max": (
        ("bearing",),
        "N",
        "largest total bearing force, own weight included (z < 0: compression)",
    ),
}


@dataclass(frozen=True)
class SweepOptions:
    """Speed range and steps of a sweep (m/s)."""

    min_speed_m_per_s: float
    max_speed_m_per_s: float
    step_m_per_s: float
    refine_step_m_per_s: float

    def __post_init__(self) -> None:
        if not 0 < self.min_speed_m_per_s < self.max_speed_m_per_s:
            raise ValueError("speeds: need 0 < min < max")
        if not 0 < self.refine_step_m_per_s <= self.step_m_per_s:
            raise ValueError("speed steps: need 0 < refine step <= step")


def speed_grid(low: float, high: float, step: float) -> NDArray:
    """low, low + step, … and high itself (the last step may be shorter)."""
    n = int(np.floor((high - low) / step + 1e-9))
    grid = low + step * np.arange(n + 1)
    if high - grid[-1] > 1e-9 * high:
        grid = np.append(grid, high)
    return grid


def peak_speeds(speeds: NDArray, values: NDArray, fraction: float = PEAK_FRACTION) -> NDArray:
    """Speeds of the local maxima of ``values`` (ends included) that reach ``fraction`` of
    the largest value."""
    v = np.asarray(values, float)
    if v.size == 0 or not np.isfinite(v).any():
        return np.empty(0)
    padded = np.concatenate([[-np.inf], v, [-np.inf]])
    local = (padded[1:-1] >= padded[:-2]) & (padded[1:-1] >= padded[2:])
    return np.asarray(speeds)[local & (v >= fraction * np.nanmax(v))]


def _refined(speeds: NDArray, results: dict, opts: SweepOptions, resonances: NDArray) -> NDArray:
    """Fine-step speeds within one coarse step of every peak and of every expected
    resonance speed (a lightly damped resonance can be narrower than the coarse step and
    hide between its points), not yet computed."""
    order = np.argsort(speeds)
    s = speeds[order]
    centres = [
        v
        for v in np.asarray(resonances, float)
        if opts.min_speed_m_per_s <= v <= opts.max_speed_m_per_s
    ]
    for name in ("deck_acceleration", "midspan_deflection"):
        curve = np.array([results[v][name].max() for v in s])
        centres.extend(peak_speeds(s, curve))
    new = []
    for peak in centres:
        lo = max(opts.min_speed_m_per_s, peak - opts.step_m_per_s)
        hi = min(opts.max_speed_m_per_s, peak + opts.step_m_per_s)
        new.extend(speed_grid(lo, hi, opts.refine_step_m_per_s))
    have = np.asarray(list(results))
    return np.array(sorted({round(v, 9) for v in new if np.min(np.abs(have - v)) > 1e-6 * v}))


def sweep_train(
    engine: Engine,
    case: TrainCase,
    opts: SweepOptions,
    progress: Callable[[int], None] | None = None,
    resonances: NDArray = (),
) -> xr.Dataset:
    """Peaks of one train over the coarse grid and the refinements (module docstring).

    ``resonances``: speeds refined whatever the coarse grid shows (v = f₁ D / i).
    ``progress(n)`` is called after every n speeds computed.
    """
    results: dict[float, dict] = {}

    def run(speeds: NDArray) -> None:
        for v in speeds:
            results[float(v)] = case_peaks(engine, case, float(v))
            if progress is not None:
                progress(1)

    run(speed_grid(opts.min_speed_m_per_s, opts.max_speed_m_per_s, opts.step_m_per_s))
    run(_refined(np.asarray(list(results)), results, opts, np.asarray(resonances, float)))
    speeds = np.array(sorted(results))
    structure = engine.structure
    coords = {
        "speed": ("speed", speeds, {"units": "m/s", "long_name": "train speed"}),
        "span": (
            "span",
            np.arange(1, structure.midspan_vertical_dof.size + 1),
            {"units": "1", "long_name": "span"},
        ),
        "bearing": (
            "bearing",
            list(structure.bearing_labels),
            {"units": "1", "long_name": "span.bearing.direction"},
        ),
    }
    data = {}
    for name, (dims, units, long_name) in VARIABLES.items():
        values = np.stack([np.asarray(results[v][name], float) for v in speeds])
        data[name] = (("speed", *dims), values, {"units": units, "long_name": long_name})
    ds = xr.Dataset(data, coords=coords)
    ds["static_midspan_deflection"] = (
        ("span",),
        case.static_peaks["midspan_deflection"],
        {"units": "m", "long_name": "largest static downward mid-span displacement"},
    )
    ds["refined"] = (
        ("speed",),
        ~np.isin(
            speeds,
            speed_grid(opts.min_speed_m_per_s, opts.max_speed_m_per_s, opts.step_m_per_s),
        ),
        {"units": "1", "long_name": "speed added by the refinement around a peak"},
    )
    ds.attrs.update(train=case.passage.vehicle.name, car_length_m=case.car_length_m)
    return ds


def stack_trains(per_train: dict[str, xr.Dataset]) -> xr.Dataset:
    """Stack per-train sweeps over a new ``train`` dim on the union of their speeds; a
    train not run at a speed holds NaN there (``refined`` False)."""
    labels = list(per_train)
    speeds = np.unique(np.concatenate([ds.speed.values for ds in per_train.values()]))
    aligned = []
    for label in labels:
        ds = (
            per_train[label].drop_attrs() if hasattr(xr.Dataset, "drop_attrs") else per_train[label]
        )
        ds = ds.reindex(speed=speeds)
        ds["refined"] = ds["refined"].fillna(False).astype(bool)
        aligned.append(ds.expand_dims(train=[label]))
    out = xr.concat(aligned, dim="train", combine_attrs="drop")
    out["train"].attrs.update(units="1", long_name="train")
    out["speed"].attrs.update(units="m/s", long_name="train speed")
    first = per_train[labels[0]]
    for name in out.variables:  # variables and coordinates (span, bearing) keep their own
        if name in first.variables:
            out[name].attrs.update(first[name].attrs)
    return out
