"""Figures of a coupled-run result file (``railbridge plot``): compute is done, only drawing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from railbridge.plot.save import save_figure

__all__ = ["plot_result"]


def _spectrum(x: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    n = x.size
    amp = 2.0 * np.abs(np.fft.rfft(x - x.mean())) / n
    return np.fft.rfftfreq(n, dt), amp


def plot_result(ds: xr.Dataset, out_dir: Path) -> list[Path]:
    """Mid-span histories and spectra, wheel–rail forces, carbody accelerations (PNG)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    t = ds.time.values
    dt = float(t[1] - t[0]) if t.size > 1 else 1.0
    paths = []

    fig = Figure(figsize=(12, 7), layout="constrained")
    axes = fig.subplots(2, 2)
    panels = (
        ("bridge_midspan_vertical_displacement", 1e3, "vertical displacement [mm]"),
        ("bridge_midspan_vertical_acceleration", 1.0, "vertical acceleration [m/s²]"),
        ("bridge_midspan_lateral_displacement", 1e3, "lateral displacement [mm]"),
        ("bridge_midspan_lateral_acceleration", 1.0, "lateral acceleration [m/s²]"),
    )
    for ax, (name, scale, label) in zip(axes.ravel(), panels, strict=True):
        for span in ds.span.values:
            ax.plot(t, ds[name].sel(span=span) * scale, lw=0.8, label=f"span {span}")
        ax.set_xlabel("time [s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Bridge mid-span response (z up, y left)")
    paths.append(save_figure(fig, out_dir / "midspan_time.png"))

    fig = Figure(figsize=(12, 7), layout="constrained")
    axes = fig.subplots(2, 2)
    for ax, (name, _, label) in zip(axes.ravel(), panels, strict=True):
        for span in ds.span.values:
            f, a = _spectrum(ds[name].sel(span=span).values, dt)
            ax.semilogy(f[1:], np.maximum(a[1:], 1e-30), lw=0.8, label=f"span {span}")
        ax.set_xlim(0.0, min(50.0, 0.5 / dt))
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude of {label}")
        ax.grid(True, alpha=0.3)
    fig.suptitle("Bridge mid-span amplitude spectra")
    paths.append(save_figure(fig, out_dir / "midspan_spectra.png"))

    fig = Figure(figsize=(12, 7), layout="constrained")
    axes = fig.subplots(2, 2)
    lead = [w for w in ds.wheel.values[:2]]
    for wheel in lead:
        axes[0, 0].plot(
            t, ds.wheel_rail_vertical_force.sel(wheel=wheel) * 1e-3, lw=0.7, label=str(wheel)
        )
        axes[0, 1].plot(
            t, ds.wheel_rail_lateral_force.sel(wheel=wheel) * 1e-3, lw=0.7, label=str(wheel)
        )
        axes[1, 0].plot(t, ds.derailment_factor.sel(wheel=wheel), lw=0.7, label=str(wheel))
        axes[1, 1].plot(t, ds.wheel_unloading_rate.sel(wheel=wheel), lw=0.7, label=str(wheel))
    for ax, label in zip(axes.ravel(), ("P [kN]", "Q [kN]", "Q/P", "ΔP/P"), strict=True):
        ax.set_xlabel("time [s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle("Wheel–rail forces of the leading wheelset")
    paths.append(save_figure(fig, out_dir / "wheel_rail_forces.png"))

    fig = Figure(figsize=(12, 4), layout="constrained")
    axes = fig.subplots(1, 2)
    for car, label in zip(ds.car.values, _car_labels(ds), strict=True):
        axes[0].plot(t, ds.carbody_vertical_acceleration.sel(car=car), lw=0.6, label=label)
        axes[1].plot(t, ds.carbody_lateral_acceleration.sel(car=car), lw=0.6, label=label)
    for ax, label in zip(axes, ("vertical [m/s²]", "lateral [m/s²]"), strict=True):
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"carbody acceleration, {label}")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=6, ncol=2)
    fig.suptitle("Carbody accelerations above the front bogie")
    paths.append(save_figure(fig, out_dir / "carbody_accelerations.png"))
    return paths


def _car_labels(ds) -> list[str]:
    """``car k``; in a run of several trains ``train j car k``, k counted within the train
    (the ``car`` coordinate numbers the cars on through the trains)."""
    if "car_train" not in ds.coords:
        return [f"car {car}" for car in ds.car.values]
    trains = ds.car_train.values
    first = {int(j): int(ds.car.values[trains == j].min()) for j in set(trains.tolist())}
    return [
        f"train {int(j)} car {int(car) - first[int(j)] + 1}"
        for car, j in zip(ds.car.values, trains, strict=True)
    ]
