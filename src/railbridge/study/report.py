"""Tables from a combined study result: the case summary and the seed's Table 4.

Compute and format are separate: :func:`table4` returns a DataFrame, the ``write_*``
functions write it (atomically) as CSV or Markdown.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
import xarray as xr

from railbridge import outputs
from railbridge.indicators import INDICATORS, Group, Indicator, by_group, find_indicator
from railbridge.indices import STANDARD_GRAVITY
from railbridge.outputs import atomic_path
from railbridge.study.statistics import (
    CONFIDENCE,
    SEED_COORD,
    cell_keys,
    cell_statistics,
    has_seeds,
    paired_changes,
    t_interval,
)

__all__ = [
    "TABLE4_INDICATORS",
    "case_summary",
    "is_mpd",
    "is_spd",
    "sensitivity",
    "sensitivity_indicators",
    "sensitivity_markdown",
    "sensitivity_statistics",
    "statistics_dataset",
    "table4",
    "table4_markdown",
    "write_csv",
    "write_statistics",
    "write_text",
]

#: Table 4 rows, in the seed's order (names of the indicator registry).
TABLE4_INDICATORS: tuple[str, ...] = (
    "max_derailment_factor",
    "max_carbody_vertical_acceleration",
    "max_wheel_unloading_rate",
    "max_wheelset_lateral_force",
)
_META = ("case_label", "case_hash", "case_status", "case_error")


def sensitivity_indicators(
    indicators: Sequence[Indicator] = INDICATORS,
) -> tuple[Indicator, ...]:
    """Indicators of the sensitivity table: the bridge's first, then the train's."""
    return (*by_group(Group.BRIDGE, indicators), *by_group(Group.TRAIN, indicators))


def _table4_scale(ind: Indicator) -> tuple[str, float]:
    """Unit and scale of a Table 4 row: accelerations in g as in the seed, else display."""
    if ind.in_g:
        return "g", 1.0 / STANDARD_GRAVITY
    return ind.table_units, ind.display_scale


def _parameter_coords(ds: xr.Dataset) -> list[str]:
    return [
        name
        for name, c in ds.coords.items()
        if c.dims == ("case",) and name != "case" and name not in _META
    ]


def _non_seed(ds: xr.Dataset) -> list[str]:
    return [p for p in _parameter_coords(ds) if p != SEED_COORD]


def is_spd(ds: xr.Dataset) -> bool:
    """True if the study varies exactly (damage_case, damage_rate), and perhaps the seed: a
    single-point study."""
    return sorted(_non_seed(ds)) == ["damage_case", "damage_rate"]


def is_mpd(ds: xr.Dataset) -> list[str] | None:
    """The two ``rate_case<N>`` coordinates if the study is a two-case rate grid, else None."""
    params = _non_seed(ds)
    if len(params) == 2 and all(p.startswith("rate_case") for p in params):
        return params
    return None


def case_summary(ds: xr.Dataset) -> pd.DataFrame:
    """One row per case: parameters, label, status, hash and every scalar summary."""
    params = _parameter_coords(ds)
    data = {name: ds[name].values for name in ("case", *params, *_META)}
    for name, var in ds.data_vars.items():
        if var.dims == ("case",):
            data[name] = var.values
    return pd.DataFrame(data)


def table4(ds: xr.Dataset, indicators: Sequence[Indicator] = INDICATORS) -> pd.DataFrame:
    """The seed's Table 4 from a single-point study: indicator x damage case x damage rate.

    Columns: ``indicator``, ``unit``, ``damage_case``, then one column per damage rate
    (``rate_0``, ``rate_0.2``, ...). Values are the maxima over the run (carbody
    acceleration in g with g = 9.80665 m/s²; wheelset lateral force in kN); a failed case
    is NaN. Over several seeds a cell holds the mean over them, and a column ``hw_<rate>``
    beside each rate the half-width of its 95 % interval (:func:`railbridge.study.
    statistics.t_interval`).

    Raises
    ------
    ValueError
        ``ds`` is not a single-point study (no ``damage_case``/``damage_rate`` grid).
    """
    if not is_spd(ds):
        raise ValueError("Table 4 needs a single-point study (damage_case x damage_rate)")
    cases = sorted(set(ds.damage_case.values.tolist()))
    rates = sorted(set(ds.damage_rate.values.tolist()))
    seeds = has_seeds(ds)
    rows = []
    for ind in (find_indicator(name, indicators) for name in TABLE4_INDICATORS):
        var = ind.name
        if var not in ds:
            continue
        unit, scale = _table4_scale(ind)
        for case in cases:
            row = {"indicator": ind.quantity, "unit": unit, "damage_case": int(case)}
            for rate in rates:
                sel = (ds.damage_case == case) & (ds.damage_rate == rate)
                values = np.asarray(ds[var].values[sel.values], dtype=float) * scale
                if not seeds:
                    row[f"rate_{rate:g}"] = float(values[0]) if values.size else math.nan
                    continue
                mean, half, _ = t_interval(values)
                row[f"rate_{rate:g}"] = float(mean) if values.size else math.nan
                row[f"hw_{rate:g}"] = float(half) if values.size else math.nan
            rows.append(row)
    return pd.DataFrame(rows)


def _rate_coords(ds: xr.Dataset) -> list[str]:
    return [p for p in _parameter_coords(ds) if p == "damage_rate" or p.startswith("rate_case")]


def _sensitivity_groups(ds: xr.Dataset) -> tuple[list[str], list[str], np.ndarray]:
    """(rate coordinates, other varied coordinates, index of each case's intact case or -1).

    A case's intact case has every damage rate 0 and the same values of the other varied
    parameters (speed, spectrum, ...); the damage case number of a single-point study is not
    one of them, since its rate-0 cases are one and the same scenario.
    """
    rates = _rate_coords(ds)
    if not rates:
        raise ValueError("a sensitivity table needs damage-rate coordinates")
    others = [p for p in _parameter_coords(ds) if p not in rates and p != "damage_case"]
    keys = (
        list(zip(*(ds[p].values.tolist() for p in others), strict=True)) or [()] * ds.sizes["case"]
    )
    intact = np.logical_and.reduce([ds[r].values == 0.0 for r in rates])
    intact &= ds.case_status.values == "ok"
    first: dict[tuple, int] = {}
    for i in np.flatnonzero(intact):
        first.setdefault(keys[i], int(i))
    reference = np.array([first.get(k, -1) for k in keys], dtype=np.int64)
    if (reference < 0).all():
        raise ValueError("no finished intact case (all damage rates 0) in the study")
    return rates, others, reference


def sensitivity(ds: xr.Dataset, indicators: Sequence[Indicator] = INDICATORS) -> pd.DataFrame:
    """Relative change of every indicator against the intact case, one row per case.

    .. math:: \\delta = (y_\\text{case} - y_\\text{intact}) / y_\\text{intact}

    The intact case has every damage rate (``damage_rate`` or each ``rate_case<N>``) 0 and
    the same other varied parameters (e.g. the same speed); the seed's conclusions
    (§5.2-5.3) are statements about the sign and size of these changes. Columns: the case
    parameters, then one column per indicator of :func:`sensitivity_indicators` present in
    ``ds`` (NaN for a failed case, one without an intact case, or an intact value of 0).

    Raises
    ------
    ValueError
        ``ds`` has no damage-rate coordinate, or no finished case with all rates 0.
    """
    _, _, reference = _sensitivity_groups(ds)
    params = _parameter_coords(ds)
    data: dict[str, np.ndarray] = {name: ds[name].values for name in params}
    has_ref = reference >= 0
    for var in (ind.name for ind in sensitivity_indicators(indicators)):
        if var in ds:
            values = np.asarray(ds[var].values, dtype=float)
            change = np.full(values.shape, np.nan)
            intact = values[reference[has_ref]]
            # a relative change from 0 (e.g. no lateral force on a verification case) is
            # undefined: NaN, not a division warning or an infinity
            with np.errstate(divide="ignore", invalid="ignore"):
                change[has_ref] = np.where(intact != 0.0, values[has_ref] / intact - 1.0, np.nan)
            data[var] = change
    return pd.DataFrame(data)


def sensitivity_statistics(
    ds: xr.Dataset, table: pd.DataFrame, indicators: Sequence[Indicator] = INDICATORS
) -> pd.DataFrame:
    """Over seeds: per cell (every varied parameter but the seed) and indicator, the mean of
    the paired relative changes, its 95 % interval and whether it excludes 0.

    ``table`` is :func:`sensitivity`'s, whose changes are against the intact run of the same
    seed (the seed is one of the "other" parameters an intact case must share). Columns: the
    cell's parameters, ``n_seeds``, then ``<indicator>_mean``, ``_low``, ``_high`` and
    ``_significant`` per indicator.
    """
    params = _parameter_coords(ds)
    cells, cell = cell_keys(ds, params)
    names = [p for p in params if p != SEED_COORD]
    data: dict[str, object] = {p: [c[i] for c in cells] for i, p in enumerate(names)}
    seed = ds[SEED_COORD].values
    ok = ds.case_status.values == "ok"
    data["n_seeds"] = np.bincount(cell[ok], minlength=len(cells))
    for var in (ind.name for ind in sensitivity_indicators(indicators)):
        if var in table.columns:
            mean, _, lo, hi, sig = paired_changes(table[var].to_numpy(), cell, seed)
            data |= {f"{var}_mean": mean, f"{var}_low": lo, f"{var}_high": hi}
            data[f"{var}_significant"] = sig
    return pd.DataFrame(data)


def statistics_dataset(ds: xr.Dataset, changes: pd.DataFrame | None) -> xr.Dataset:
    """Per-seed values over (cell, seed) of every scalar summary with their means and
    half-widths (:func:`railbridge.study.statistics.cell_statistics`), and the paired
    relative changes ``change_<indicator>`` over (cell, seed) with ``_mean``, ``_low``,
    ``_high`` and ``_significant`` per cell."""

    params = _parameter_coords(ds)
    scalars = [
        str(n) for n, v in ds.data_vars.items() if v.dims == ("case",) and v.dtype.kind == "f"
    ]
    out = cell_statistics(ds, params, scalars)
    if changes is not None:
        _, cell = cell_keys(ds, params)
        seed = ds[SEED_COORD].values
        order = np.searchsorted(out.seed.values, seed)
        for var in (c for c in changes.columns if c in scalars):
            per_seed = np.full((out.sizes["cell"], out.sizes["seed"]), np.nan)
            per_seed[cell, order] = changes[var].to_numpy()
            mean, _, lo, hi, sig = paired_changes(changes[var].to_numpy(), cell, seed)
            attrs = {
                "units": "1",
                "long_name": f"relative change of {var} against the intact run of the same seed",
            }
            out[f"change_{var}"] = (("cell", "seed"), per_seed, attrs)
            out[f"change_{var}_mean"] = (
                "cell",
                mean,
                attrs | {"long_name": f"mean {attrs['long_name']}"},
            )
            out[f"change_{var}_low"] = (
                "cell",
                lo,
                {"units": "1", "long_name": f"{CONFIDENCE:.0%} interval, low"},
            )
            out[f"change_{var}_high"] = (
                "cell",
                hi,
                {"units": "1", "long_name": f"{CONFIDENCE:.0%} interval, high"},
            )
            out[f"change_{var}_significant"] = (
                "cell",
                sig.astype(np.int8),
                {"units": "1", "long_name": "1: the interval excludes 0"},
            )
    for name in out.coords:
        out[name].attrs.setdefault("units", "1")
    out.attrs.update(
        confidence=CONFIDENCE,
        method="Student-t interval of the mean over seeds; changes paired by seed",
    )
    return out


def write_statistics(ds: xr.Dataset, changes: pd.DataFrame | None, path: str | Path) -> Path:
    """Write :func:`statistics_dataset` as NetCDF atomically."""
    path = Path(path)
    with atomic_path(path) as tmp:
        statistics_dataset(ds, changes).to_netcdf(tmp, engine="h5netcdf")
    return path


def _seed_markdown(ds: xr.Dataset, table: pd.DataFrame, present, indicators) -> str:
    """The sensitivity table over seeds: intact means ± half-widths, then every shown cell's
    mean change with its 95 % interval, "n.s." where the interval contains 0."""
    stats = sensitivity_statistics(ds, table, indicators)
    rates = _rate_coords(ds)
    params = _non_seed(ds)
    intact = np.logical_and.reduce([stats[r].to_numpy() == 0.0 for r in rates])
    shown = ~intact
    if is_spd(ds):
        shown &= stats["damage_rate"].to_numpy() == stats["damage_rate"].max()
    groups = [p for p in params if p not in rates and p != "damage_case"]
    n = int(stats["n_seeds"].max())
    headers = [*params, *(name for _, name in present)]
    lines = [
        f"Over {n} track samples (seeds): mean and {CONFIDENCE:.0%} interval of the change "
        "against the intact run of the same seed; n.s.: the interval contains 0.",
        "",
        "| " + " | ".join(headers) + " |",
        "|" + "---|" * len(headers),
    ]
    keys = list(zip(*(stats[g].tolist() for g in groups), strict=True)) or [()] * len(stats)
    ok = ds.case_status.values == "ok"
    for key in dict.fromkeys(keys):
        in_group = np.array([k == key for k in keys])
        # the intact runs of this group, one per seed: their mean ± half-width. A
        # single-point study lists the intact run once per damage case: count it once
        sel = ok & np.logical_and.reduce([ds[r].values == 0.0 for r in rates])
        for g, v in zip(groups, key, strict=True):
            sel &= ds[g].values == v
        _, first = np.unique(ds.case_hash.values, return_index=True)
        sel &= np.isin(np.arange(sel.size), first)
        cells = ["intact" if i == 0 else "" for i in range(len(params))]
        for j, g in enumerate(params):
            if g in groups:
                cells[j] = _cell(key[groups.index(g)])
        for var, _ in present:
            mean, half, _ = t_interval(np.asarray(ds[var].values[sel], dtype=float))
            units = ds[var].attrs.get("units", "")
            cells.append(f"{_si(float(mean), units)} ± {float(half):.2g}")
        lines.append("| " + " | ".join(cells) + " |")
        for i in np.flatnonzero(shown & in_group):
            row = stats.iloc[int(i)]
            cells = [_cell(row[p]) for p in params]
            for var, _ in present:
                m, lo, hi = (100 * row[f"{var}_{k}"] for k in ("mean", "low", "high"))
                if not np.isfinite(m):
                    cells.append("failed")
                    continue
                mark = "" if row[f"{var}_significant"] else " n.s."
                cells.append(f"{m:+.1f} % [{lo:+.1f}, {hi:+.1f}]{mark}")
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def sensitivity_markdown(
    ds: xr.Dataset, table: pd.DataFrame, indicators: Sequence[Indicator] = INDICATORS
) -> str:
    """The sensitivity table in per cent, each group led by its intact values.

    For a single-point study only the highest damage rate is shown (one row per damage case);
    otherwise every damaged case is. Over seeds: means and 95 % intervals
    (:func:`sensitivity_statistics`).
    """
    if has_seeds(ds):
        present = [
            (ind.name, ind.short)
            for ind in sensitivity_indicators(indicators)
            if ind.name in table.columns
        ]
        return _seed_markdown(ds, table, present, indicators)
    rates, others, reference = _sensitivity_groups(ds)
    present = [
        (ind.name, ind.short)
        for ind in sensitivity_indicators(indicators)
        if ind.name in table.columns
    ]
    params = [p for p in _parameter_coords(ds) if p in table.columns]
    damaged = np.logical_or.reduce([table[r].to_numpy() > 0.0 for r in rates])
    shown = damaged.copy()
    if is_spd(ds):
        shown &= table["damage_rate"].to_numpy() == table["damage_rate"].max()
    headers = [*params, *(name for _, name in present)]
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    for ref in dict.fromkeys(int(r) for r in reference if r >= 0):
        label = iter(["intact", *[""] * len(params)])
        cells = [_cell(ds[p].values[ref]) if p in others else next(label) for p in params]
        cells += [_si(float(ds[v].values[ref]), ds[v].attrs.get("units", "")) for v, _ in present]
        lines.append("| " + " | ".join(cells) + " |")
        for i in np.flatnonzero(shown & (reference == ref)):
            row = table.iloc[int(i)]
            cells = [_cell(row[p]) for p in params]
            cells += [
                "failed" if not np.isfinite(row[v]) else f"{100 * row[v]:+.1f} %"
                for v, _ in present
            ]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _cell(value: object) -> str:
    return f"{value:g}" if _is_num(value) else str(value)


def _is_num(value: object) -> bool:
    return isinstance(value, int | float | np.integer | np.floating)


def _si(value: float, units: str) -> str:
    shown = "" if units in ("", "1") else units  # dimensionless: no unit shown
    return f"{value:.4g} {shown}".strip()


def _mean_cell(row: pd.Series, col: str, digits: int) -> str:
    """A Table 4 cell: the value, or over seeds ``mean ± half-width``."""
    if not np.isfinite(row[col]):
        return "failed"
    hw = row.get("hw_" + col.removeprefix("rate_"))
    text = f"{row[col]:.{digits}g}"
    return text if hw is None or not np.isfinite(hw) else f"{text} ± {hw:.2g}"


def table4_markdown(table: pd.DataFrame, *, digits: int = 5) -> str:
    """Table 4 as a Markdown table laid out like the seed's (rates as per-cent headers);
    over seeds each cell is ``mean ± half-width of the 95 % interval``."""
    rate_cols = [c for c in table.columns if c.startswith("rate_")]
    headers = ["indicator", "damage case", *(f"{float(c[5:]):.0%}" for c in rate_cols)]
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    previous = None
    for _, row in table.iterrows():
        name = f"{row['indicator']} ({row['unit']})"
        shown = name if name != previous else ""
        previous = name
        cells = [_mean_cell(row, c, digits) for c in rate_cols]
        lines.append("| " + " | ".join([shown, f"#{row['damage_case']}", *cells]) + " |")
    return "\n".join(lines) + "\n"


def write_csv(table: pd.DataFrame, path: str | Path) -> Path:
    """Write ``table`` as CSV atomically, floats to ten significant digits."""
    return outputs.write_csv(table, path, float_format="%.10g")


def write_text(text: str, path: str | Path) -> Path:
    """Write ``text`` atomically."""
    path = Path(path)
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return path
