"""The EN checks on a sweep's envelopes: one row per check, each with its clause.

:func:`assessment_checks` reads the stacked envelopes of :func:`railbridge.assess.sweep.
stack_trains` and an :class:`AssessBasis` (the structure's frequencies, spans, LM71 and the
code's factors) and returns a dataset over ``check`` with the governing value, the limit,
the margin (limit − value, in the value's units; value − limit for a lower bound such as a
bearing's least reaction), the governing train and speed, the clause
and a verdict: ``pass`` / ``fail`` for limits, ``covered`` / ``governs`` for the dynamic
enhancement against Φ·LM71 (EN 1991-2 §6.4.6.5(3): the larger of the two is designed for),
``info`` where the code sets no limit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railbridge.assess import en_rules
from railbridge.assess.sweep import peak_speeds

__all__ = ["CHECK_FIELDS", "AssessBasis", "assessment_checks", "resonance_table"]


@dataclass(frozen=True)
class AssessBasis:
    """What the checks need besides the envelopes (per span where it varies)."""

    f1_Hz: float
    f3_Hz: float
    band_max_Hz: float
    span_length_m: NDArray
    ballasted: bool
    line_speed_m_per_s: float
    lm71_midspan_deflection_m: NDArray  # α × LM71 static, per span
    dynamic_factor: NDArray  # Φ₂ or Φ₃ per span
    dynamic_factor_name: str
    irregularity_share: NDArray  # φ''/2 or φ'' per span
    irregularity_label: str  # "φ''/2" (careful maintenance) or "φ''" (standard)
    alpha: float
    coach_length_m: dict[str, float | None]  # per train label (HSLM: D)


#: Fields of a check row, in table order.
CHECK_FIELDS = (
    "quantity",
    "clause",
    "value",
    "limit",
    "margin",
    "units",
    "train",
    "speed",
    "verdict",
)


def _governing(da: xr.DataArray) -> tuple[float, str, float]:
    """Largest value of ``da`` (NaN skipped) with its train and speed."""
    stacked = da.max([d for d in da.dims if d not in ("train", "speed")]) if da.ndim > 2 else da
    flat = np.nan_to_num(stacked.values, nan=-np.inf)
    i, j = np.unravel_index(int(np.argmax(flat)), flat.shape)
    return float(flat[i, j]), str(stacked.train.values[i]), float(stacked.speed.values[j])


def _row(quantity, clause, value, limit, units, train, speed, verdict=None, lower=False) -> dict:
    """One check; ``lower``: the limit is a lower bound (value ≥ limit passes)."""
    if limit is None:
        margin = np.nan
    else:
        margin = value - limit if lower else limit - value
    if verdict is None:
        verdict = "info" if limit is None else ("pass" if margin >= 0.0 else "fail")
    return {
        "quantity": quantity,
        "clause": clause,
        "value": value,
        "limit": np.nan if limit is None else float(limit),
        "margin": margin,
        "units": units,
        "train": train,
        "speed": speed,
        "verdict": verdict,
    }


def _limit_row(quantity: str, clause: str, da: xr.DataArray, limit, units: str) -> dict:
    value, train, speed = _governing(da)
    return _row(quantity, clause, value, limit, units, train, speed)


def _dynamic_rows(env: xr.Dataset, basis: AssessBasis) -> list[dict]:
    """(1 + φ'dyn + φ''/2) × the train's static effect against Φ × LM71 at mid-span (φ''
    whole with standard maintenance: ``basis.irregularity_share``)."""
    phi_dyn = xr.apply_ufunc(
        en_rules.dynamic_enhancement, env.midspan_deflection, env.static_midspan_deflection
    )
    effect = (1.0 + phi_dyn + xr.DataArray(basis.irregularity_share, dims="span")) * (
        env.static_midspan_deflection
    )
    static = xr.DataArray(basis.dynamic_factor * basis.lm71_midspan_deflection_m, dims="span")
    ratio = effect / static
    value, train, speed = _governing(ratio)
    worst_phi, phi_train, phi_speed = _governing(phi_dyn)
    verdict = "covered" if value <= 1.0 else "governs"
    return [
        _row(
            "dynamic enhancement φ'dyn of mid-span deflection",
            "EN 1991-2 6.4.6.5(3) eq. (6.14)",
            worst_phi,
            None,
            "1",
            phi_train,
            phi_speed,
        ),
        _row(
            f"(1 + φ'dyn + {basis.irregularity_label}) HSLM / ({basis.dynamic_factor_name} LM71), "
            "mid-span deflection",
            "EN 1991-2 6.4.6.5(3) eq. (6.15)",
            value,
            1.0,
            "1",
            train,
            speed,
            verdict,
        ),
    ]


def assessment_checks(env: xr.Dataset, basis: AssessBasis) -> xr.Dataset:
    """The check table of an assessment (module docstring)."""
    limit_acc = en_rules.deck_acceleration_limit_m_per_s2(basis.ballasted)
    track = "ballasted track" if basis.ballasted else "direct fastening"
    rows = [
        _limit_row(
            f"peak deck acceleration, {track}, up to {basis.band_max_Hz:.4g} Hz",
            "EN 1990 A2.4.4.2.1(4)P",
            env.deck_acceleration,
            limit_acc,
            "m/s2",
        ),
        *_dynamic_rows(env, basis),
        _limit_row(
            "deck twist over 3 m (HSLM, dynamic)",
            "EN 1990 A2.4.4.2.2 Table A2.7",
            env.twist,
            en_rules.twist_limit_m_per_3m(basis.line_speed_m_per_s),
            "m",
        ),
    ]
    deflection = basis.dynamic_factor * basis.lm71_midspan_deflection_m
    worst = int(np.argmax(deflection / basis.span_length_m))
    rows.append(
        _row(
            f"mid-span deflection, {basis.dynamic_factor_name} × α LM71 (α = {basis.alpha:g}), "
            f"span {worst + 1}",
            "EN 1990 A2.4.4.2.3(1)",
            float(deflection[worst]),
            en_rules.deflection_limit_m(float(basis.span_length_m[worst])),
            "m",
            "LM71",
            np.nan,
        )
    )
    rows.append(
        _row(
            "deck deflection (HSLM, dynamic)",
            "informative (comfort limits of EN 1990 A2.4.4.3 not applied)",
            _governing(env.deck_deflection)[0],
            None,
            "m",
            *_governing(env.deck_deflection)[1:],
        )
    )
    rows.append(
        _row(
            "girder end rotation (HSLM, dynamic)",
            "informative (no limit applied)",
            _governing(env.end_rotation)[0],
            None,
            "rad",
            *_governing(env.end_rotation)[1:],
        )
    )
    rows += _bearing_rows(env)
    table = {name: [r[name] for r in rows] for name in CHECK_FIELDS}
    ds = xr.Dataset(
        {
            name: ("check", np.asarray(values, dtype=float if name in _FLOATS else str))
            for name, values in table.items()
        },
        coords={
            "check": (
                "check",
                np.arange(1, len(rows) + 1),
                {"units": "1", "long_name": "check number"},
            )
        },
    )
    for name in CHECK_FIELDS:
        ds[name].attrs.update(units=_UNITS.get(name, "1"), long_name=_LONG_NAMES[name])
    verdicts = set(table["verdict"])
    ds.attrs["verdict"] = "fail" if "fail" in verdicts else "pass"
    return ds


_FLOATS = ("value", "limit", "margin", "speed")
#: value, limit and margin are in each row's own units (``check_units``): one CF ``units``
#: cannot hold them, so the attribute names the variable that does
_UNITS = {"speed": "m/s", "value": "check_units", "limit": "check_units", "margin": "check_units"}
_LONG_NAMES = {
    "quantity": "checked quantity",
    "clause": "EN clause of the check",
    "value": "governing value (in the row's check_units)",
    "limit": "limit (in the row's check_units; NaN: informative)",
    "margin": "margin: limit - value (value - limit for a lower bound), in check_units",
    "units": "units of the row's value and limit",
    "train": "train that governs",
    "speed": "speed that governs",
    "verdict": "pass | fail | info (no limit applied)",
}


def _bearing_rows(env: xr.Dataset) -> list[dict]:
    """Per vertical bearing spring: the least reaction (uplift if below 0), and the largest."""
    rows = []
    labels = [str(b) for b in env.bearing.values]
    vertical = [b for b in labels if b.endswith(".z")]
    for label in vertical:
        # force z < 0 is compression: the reaction is −force
        least = -env.bearing_force_max.sel(bearing=label)
        value, train, speed = _governing(-least)  # smallest reaction = largest force
        rows.append(
            _row(
                f"least vertical reaction, bearing {label.removesuffix('.z')}",
                "no uplift (bearing: EN 1337)",
                -value,
                0.0,
                "N",
                train,
                speed,
                lower=True,
            )
        )
    for label in vertical:
        most = -env.bearing_force_min.sel(bearing=label)
        value, train, speed = _governing(most)
        rows.append(
            _row(
                f"largest vertical reaction, bearing {label.removesuffix('.z')}",
                "informative (bearing design: EN 1337)",
                value,
                None,
                "N",
                train,
                speed,
            )
        )
    return rows


def resonance_table(env: xr.Dataset, basis: AssessBasis, max_order: int = 3) -> list[dict]:
    """Per train with a coach length D: the resonance speeds v_i = f₁ D / i within the
    swept range, and the nearest local maximum of the train's peak deck acceleration."""

    lo, hi = float(env.speed.min()), float(env.speed.max())
    out = []
    for label in env.train.values:
        coach = basis.coach_length_m.get(str(label))
        if coach is None:
            continue
        curve = env.deck_acceleration.sel(train=label).max("span")
        ok = np.isfinite(curve.values)
        peaks = peak_speeds(env.speed.values[ok], curve.values[ok], fraction=0.0)
        for i, v in enumerate(
            en_rules.resonance_speeds_m_per_s(basis.f1_Hz, coach, max_order=max_order)
        ):
            if not lo <= v <= hi:
                continue
            near = float(peaks[np.argmin(np.abs(peaks - v))]) if peaks.size else np.nan
            out.append(
                {
                    "train": str(label),
                    "order": i + 1,
                    "coach_length_m": coach,
                    "speed": float(v),
                    "peak_speed": near,
                }
            )
    return out
