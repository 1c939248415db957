"""Figures of the bearing-model studies (seed Figs 2, 5, 6, 8, 9, 10), drawn from datasets.

Each function takes the dataset computed by :mod:`railbridge.bearing` and a folder, writes one
PNG and returns its path. The object-oriented Matplotlib API is used so no global pyplot
state is touched and no display is needed.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from pathlib import Path

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from railbridge.plot.save import save_figure

__all__ = [
    "computed_damage_rate",
    "plot_compare_peaks",
    "plot_compare_spectra",
    "plot_compare_time",
    "plot_force_vs_displacement",
    "plot_impact",
    "plot_loops",
]


def plot_loops(ds: xr.Dataset, out_dir: Path) -> Path:
    """Hysteresis loops F(d) per law, one line per damage rate (seed Fig 2b)."""
    laws = list(ds.law.values)
    fig = Figure(figsize=(4.2 * len(laws), 3.8), layout="constrained")
    axes = fig.subplots(1, len(laws), squeeze=False)[0]
    for ax, law in zip(axes, laws, strict=True):
        for mu in ds.damage_rate.values:
            sel = ds.sel(law=law, damage_rate=mu)
            ax.plot(
                sel.displacement * 1e3,
                sel.force * 1e-3,
                label=f"μ = {mu:.0%}, A = {float(sel.loop_area):.3g} J",
            )
        ax.set_title(f"{law} law")
        ax.set_xlabel("relative displacement d [mm]")
        ax.set_ylabel("bearing force F [kN]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(
        f"Bearing hysteresis loops, K₀ = {ds.attrs['intact_stiffness_N_per_m']:.3g} N/m, "
        f"ω = {ds.attrs['frequency_rad_per_s']:.3g} rad/s, d_m = {ds.attrs['amplitude_m']:.3g} m"
    )
    return save_figure(fig, out_dir / "bearing_loops.png")


def plot_force_vs_displacement(ds: xr.Dataset, out_dir: Path, proposed: str = "loop") -> Path:
    """Bearing force against d, proposed law vs linear law, per damage rate (seed Fig 6)."""
    rates = ds.damage_rate.values
    fig = Figure(figsize=(3.2 * len(rates), 3.4), layout="constrained")
    axes = fig.subplots(1, len(rates), squeeze=False, sharey=True)[0]
    for ax, mu in zip(axes, rates, strict=True):
        for law, style in ((proposed, "-"), ("linear", "--")):
            if law not in ds.law.values:
                continue
            sel = ds.sel(law=law, damage_rate=mu)
            ax.plot(sel.displacement * 1e3, sel.force * 1e-3, style, label=law)
        ax.set_title(f"μ = {mu:.0%}")
        ax.set_xlabel("d [mm]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("bearing force [kN]")
    axes[0].legend(fontsize=8)
    fig.suptitle("Bearing force with change of d: proposed vs linear model")
    return save_figure(fig, out_dir / "bearing_force_vs_displacement.png")


def plot_impact(ds: xr.Dataset, out_dir: Path) -> Path:
    """Impact response per damage rate, and frequency / attenuation vs μ (seed Fig 5)."""
    fig = Figure(figsize=(12, 3.8), layout="constrained")
    ax_t, ax_f, ax_r = fig.subplots(1, 3)
    t_ms = ds.time.values * 1e3
    for mu in ds.damage_rate.values:
        ax_t.plot(t_ms, ds.displacement.sel(damage_rate=mu) * 1e3, lw=0.8, label=f"μ = {mu:.0%}")
    ax_t.set_xlim(0.0, min(t_ms[-1], 40.0))
    ax_t.set_xlabel("time [ms]")
    ax_t.set_ylabel("displacement [mm]")
    ax_t.legend(fontsize=7)
    ax_t.grid(True, alpha=0.3)
    mu_pct = ds.damage_rate.values * 100
    for ax, name, label in (
        (ax_f, "frequency_Hz", "vibration frequency [Hz]"),
        (ax_r, "attenuation_rate", "attenuation rate 1 − x_(i+1)/x_i"),
    ):
        ax.plot(mu_pct, ds[f"closed_form_{name}"], "k-", label="closed form (SDOF)")
        ax.plot(mu_pct, ds[f"simulated_{name}"], "o", label="simulated signal")
        ax.set_xlabel("damage rate μ [%]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Impact on a damaged rubber bearing ({ds.attrs['law']} law)")
    return save_figure(fig, out_dir / "bearing_impact.png")


def computed_damage_rate(rates: Iterable[float], damage_rate: float) -> float:
    """The one of the computed damage ``rates`` equal to ``damage_rate`` (to round-off).

    The CLI checks its ``--plot-damage-rate`` with this before computing; the compare figures
    check their argument with it against ``ds.damage_rate``.

    Raises
    ------
    ValueError
        If ``damage_rate`` is not one of ``rates``; the message lists them. (A nearest-rate
        pick would silently draw another case than the one asked for.)
    """
    rates = [float(mu) for mu in rates]
    for mu in rates:
        if math.isclose(mu, damage_rate, rel_tol=1e-9, abs_tol=1e-12):
            return mu
    allowed = ", ".join(f"{mu:g}" for mu in rates)
    raise ValueError(
        f"damage_rate = {damage_rate:g}; allowed: one of the computed damage rates {allowed}"
    )


def plot_compare_time(ds: xr.Dataset, out_dir: Path, damage_rate: float) -> Path:
    """Time histories at B and support forces, proposed vs linear (seed Fig 8).

    Raises
    ------
    ValueError
        If ``damage_rate`` is not one of the computed rates (:func:`computed_damage_rate`).
    """
    mu = computed_damage_rate(ds.damage_rate.values, damage_rate)
    fig = Figure(figsize=(11, 7), layout="constrained")
    axes = fig.subplots(2, 2).ravel()
    panels = (
        ("displacement_B", 1e3, "displacement at B [mm]"),
        ("acceleration_B", 1.0, "acceleration at B [m/s²]"),
        ("force_A", 1e-3, "F_A [kN]"),
        ("force_C", 1e-3, "F_C [kN]"),
    )
    for ax, (name, scale, label) in zip(axes, panels, strict=True):
        for law, style in zip(ds.law.values, ("-", "--"), strict=False):
            ax.plot(
                ds.time, ds[name].sel(law=law, damage_rate=mu) * scale, style, lw=0.8, label=law
            )
        ax.set_xlabel("time [s]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Beam on two bearings, F₀ sin ωt at B, μ = {mu:.0%}: time domain")
    return save_figure(fig, out_dir / "bearing_compare_time.png")


def plot_compare_spectra(ds: xr.Dataset, out_dir: Path, damage_rate: float) -> Path:
    """Amplitude spectra, proposed vs linear (seed Fig 9); log scale shows the free vibration.

    Raises
    ------
    ValueError
        If ``damage_rate`` is not one of the computed rates (:func:`computed_damage_rate`).
    """
    mu = computed_damage_rate(ds.damage_rate.values, damage_rate)
    fig = Figure(figsize=(13, 3.8), layout="constrained")
    axes = fig.subplots(1, 3)
    panels = (
        (("displacement_B",), "displacement at B [m]"),
        (("acceleration_B",), "acceleration at B [m/s²]"),
        (("force_A", "force_C"), "support forces [N]"),
    )
    freq = ds.frequency.values
    keep = freq > 0.0
    for ax, (names, label) in zip(axes, panels, strict=True):
        for name in names:
            for law, style in zip(ds.law.values, ("-", "--"), strict=False):
                spec = ds[f"{name}_spectrum"].sel(law=law, damage_rate=mu).values
                ax.semilogy(
                    freq[keep], np.maximum(spec[keep], 1e-30), style, lw=0.8, label=f"{name} {law}"
                )
        ax.set_xlim(0.0, min(float(freq[-1]), 30.0))
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude of {label}")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"Beam on two bearings, μ = {mu:.0%}: frequency domain")
    return save_figure(fig, out_dir / "bearing_compare_spectra.png")


def plot_compare_peaks(ds: xr.Dataset, out_dir: Path) -> Path:
    """Peak values against damage rate, proposed vs linear (seed Fig 10)."""
    fig = Figure(figsize=(13, 3.6), layout="constrained")
    axes = fig.subplots(1, 4)
    panels = (
        ("peak_displacement_B", 1e3, "peak |displacement at B| [mm]"),
        ("peak_acceleration_B", 1.0, "peak |acceleration at B| [m/s²]"),
        ("peak_force_A", 1e-3, "peak |F_A| [kN]"),
        ("peak_force_C", 1e-3, "peak |F_C| [kN]"),
    )
    mu_pct = ds.damage_rate.values * 100
    for ax, (name, scale, label) in zip(axes, panels, strict=True):
        for law, style in zip(ds.law.values, ("o-", "s--"), strict=False):
            ax.plot(mu_pct, ds[name].sel(law=law) * scale, style, label=law)
        ax.set_xlabel("damage rate μ [%]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle("Peak responses against damage rate")
    return save_figure(fig, out_dir / "bearing_compare_peaks.png")
