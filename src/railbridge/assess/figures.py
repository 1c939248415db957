"""Figures of an assessment (Matplotlib, no pyplot state): one function per figure.

Each takes the stacked envelopes (and the intact ones, with ``--compare-intact``) and
returns a :class:`matplotlib.figure.Figure`; :func:`assessment_figures` makes them all.
Speeds are shown in km/h, accelerations in m/s², lengths in mm, forces in kN.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import xarray as xr
from matplotlib.figure import Figure

from railbridge.assess import en_rules
from railbridge.assess.checks import AssessBasis
from railbridge.params.units import km_per_h

__all__ = ["FIGURES", "Intact", "assessment_figures", "over_trains"]

_SIZE = (8.0, 4.4)


def _axes(title: str, ylabel: str):
    fig = Figure(figsize=_SIZE, layout="constrained")
    ax = fig.add_subplot()
    ax.set_title(title, fontsize=11)
    ax.set_xlabel("speed (km/h)")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _per_train(ax, env: xr.Dataset, values: xr.DataArray, scale: float = 1.0) -> None:
    colours = [f"C{i % 10}" for i in range(env.train.size)]
    for label, colour in zip(env.train.values, colours, strict=True):
        y = values.sel(train=label).values * scale
        ok = np.isfinite(y)
        ax.plot(km_per_h(env.speed.values[ok]), y[ok], color=colour, lw=1.2, label=str(label))


def _legend(ax) -> None:
    ax.legend(fontsize=7, ncol=2, loc="best", framealpha=0.85)


def over_trains(da: xr.DataArray, reduce=np.max) -> np.ndarray:
    """``reduce`` over the trains of (train, speed) values, each train's curve interpolated
    linearly between its own speeds first: trains are refined at different speeds, and a
    plain max over NaN-holed rows would dip wherever only one train was run."""
    speeds = da.speed.values
    rows = []
    for label in da.train.values:
        y = da.sel(train=label).values
        ok = np.isfinite(y)
        rows.append(
            np.interp(speeds, speeds[ok], y[ok]) if ok.any() else np.full(speeds.size, np.nan)
        )
    return reduce(np.vstack(rows), axis=0)


class Intact(NamedTuple):
    """The intact bridge's envelopes and basis (``--compare-intact``)."""

    envelopes: xr.Dataset
    basis: AssessBasis


def _intact(ax, intact: Intact | None, values, scale: float = 1.0) -> None:
    """The intact envelope, largest over the trains; ``values(envelopes, basis)``."""
    if intact is None:
        return
    env = intact.envelopes
    y = over_trains(values(env, intact.basis)) * scale
    ax.plot(km_per_h(env.speed.values), y, "k:", lw=1.4, label="intact (all trains)")


def deck_acceleration_figure(env, basis: AssessBasis, intact=None) -> Figure:
    """Peak deck acceleration against speed, one line per train, with the limit."""
    fig, ax = _axes(
        f"Peak deck acceleration, EN band up to {basis.band_max_Hz:.3g} Hz (EN 1990 A2.4.4.2.1)",
        "acceleration (m/s²)",
    )
    _per_train(ax, env, env.deck_acceleration.max("span"))
    _intact(ax, intact, lambda d, _: d.deck_acceleration.max("span"))
    limit = en_rules.deck_acceleration_limit_m_per_s2(basis.ballasted)
    ax.axhline(limit, color="red", ls="--", lw=1.2, label=f"limit {limit:g} m/s²")
    ax.set_ylim(0.0, max(limit, float(env.deck_acceleration.max())) * 1.08)
    _legend(ax)
    return fig


def dynamic_enhancement_figure(env, basis: AssessBasis, intact=None) -> Figure:
    """φ'dyn of the mid-span deflection against speed, one line per train. No limit line:
    φ'dyn is weighed against Φ × LM71 through eq. (6.15), the next figure."""
    fig, ax = _axes(
        "Dynamic enhancement φ'dyn = y_dyn / y_stat − 1 (EN 1991-2 6.4.6.5)", "φ'dyn (−)"
    )
    phi = (env.midspan_deflection / env.static_midspan_deflection - 1.0).max("span")
    _per_train(ax, env, phi)
    _intact(
        ax,
        intact,
        lambda d, _: (d.midspan_deflection / d.static_midspan_deflection - 1).max("span"),
    )
    _legend(ax)
    return fig


def _ratio_615(env: xr.Dataset, basis: AssessBasis) -> xr.DataArray:
    """(1 + φ'dyn + φ'') y_stat(train) / (Φ y(α LM71)) at mid-span, largest over spans."""
    share = xr.DataArray(basis.irregularity_share, dims="span")
    static = xr.DataArray(basis.dynamic_factor * basis.lm71_midspan_deflection_m, dims="span")
    effect = (env.midspan_deflection / env.static_midspan_deflection + share) * (
        env.static_midspan_deflection
    )
    return (effect / static).max("span")


def dynamic_against_static_figure(env, basis: AssessBasis, intact=None) -> Figure:
    """The eq. (6.15) comparison against speed: above 1 the dynamic effects govern."""
    fig, ax = _axes(
        f"(1 + φ'dyn + {basis.irregularity_label}) HSLM / ({basis.dynamic_factor_name} α LM71), "
        "mid-span (EN 1991-2 6.4.6.5)",
        "ratio (−)",
    )
    _per_train(ax, env, _ratio_615(env, basis))
    _intact(ax, intact, _ratio_615)  # the intact bridge's own LM71 deflection and Φ
    ax.axhline(1.0, color="red", ls="--", lw=1.2, label=f"1: {basis.dynamic_factor_name} × LM71")
    _legend(ax)
    return fig


def deflection_figure(env, basis: AssessBasis, intact=None) -> Figure:
    """Mid-span deflection at the track against speed (HSLM, dynamic, no φ''), and Φ × LM71
    at mid-span, the same point."""
    fig, ax = _axes("Mid-span deflection at the track (HSLM, dynamic)", "deflection (mm)")
    _per_train(ax, env, env.midspan_deflection.max("span"), 1e3)
    _intact(ax, intact, lambda d, _: d.midspan_deflection.max("span"), 1e3)
    lm71 = float((basis.dynamic_factor * basis.lm71_midspan_deflection_m).max()) * 1e3
    ax.axhline(
        lm71,
        color="0.3",
        ls="-.",
        lw=1.2,
        label=f"{basis.dynamic_factor_name} × LM71 {lm71:.2f} mm",
    )
    _legend(ax)
    return fig


def twist_figure(env, basis: AssessBasis, intact=None) -> Figure:
    """Largest deck twist over 3 m against speed, with the limit."""
    fig, ax = _axes("Deck twist over 3 m (EN 1990 A2.4.4.2.2)", "twist (mm / 3 m)")
    _per_train(ax, env, env.twist, 1e3)
    _intact(ax, intact, lambda d, _: d.twist, 1e3)
    limit = en_rules.twist_limit_m_per_3m(basis.line_speed_m_per_s) * 1e3
    ax.axhline(limit, color="red", ls="--", lw=1.2, label=f"limit {limit:g} mm/3 m")
    ax.set_ylim(0.0, max(limit, float(env.twist.max()) * 1e3) * 1.08)
    _legend(ax)
    return fig


def bearing_figure(env, basis: AssessBasis, intact=None) -> Figure:
    """Least and largest vertical reaction of every bearing against speed (all trains)."""
    fig, ax = _axes("Vertical bearing reactions, own weight included (all trains)", "reaction (kN)")
    vertical = [str(b) for b in env.bearing.values if str(b).endswith(".z")]
    for i, label in enumerate(vertical):
        least = over_trains(-env.bearing_force_max.sel(bearing=label), np.min) / 1e3
        most = over_trains(-env.bearing_force_min.sel(bearing=label)) / 1e3
        name = label.removesuffix(".z")
        ax.plot(km_per_h(env.speed), least, color=f"C{i}", lw=1.2, label=f"{name} least")
        ax.plot(km_per_h(env.speed), most, color=f"C{i}", lw=1.2, ls="--", label=f"{name} largest")
        if intact is not None:
            ref = intact.envelopes
            y = over_trains(-ref.bearing_force_max.sel(bearing=label), np.min) / 1e3
            ax.plot(
                km_per_h(ref.speed), y, color=f"C{i}", lw=1.0, ls=":", label=f"{name} least, intact"
            )
    ax.axhline(0.0, color="red", ls="--", lw=1.0, label="uplift")
    ax.legend(fontsize=7, ncol=2, loc="best", frameon=False)
    return fig


#: Figure name → function, in report order.
FIGURES = {
    "deck_acceleration": deck_acceleration_figure,
    "dynamic_enhancement": dynamic_enhancement_figure,
    "dynamic_against_static": dynamic_against_static_figure,
    "midspan_deflection": deflection_figure,
    "twist": twist_figure,
    "bearing_reactions": bearing_figure,
}


def assessment_figures(
    env: xr.Dataset, basis: AssessBasis, intact: Intact | None = None
) -> dict[str, Figure]:
    """Every figure of the report, by name."""
    return {name: make(env, basis, intact) for name, make in FIGURES.items()}
