"""The indicator registry: one table of every scalar summary a run reports (DESIGN §3.8, §5).

Each :class:`Indicator` names its summary variable (``max_*``), the result variables it
reduces, the reduction, its SI units and long name, how tables show it (label, short column
name, display scale and units) and the limit shown beside it. Everything that reports a
summary reads this table: :func:`railbridge.results.add_summaries` (the ``max_*`` variables
of every result file), the ``railbridge run`` table (:func:`indicator_table`), the study's
Table 4 and sensitivity table (:mod:`railbridge.study.report`) and the study figures
(:mod:`railbridge.study.figures`). Combining a study reads the summaries the case files
already hold.

Adding an indicator is one row here (and its source variable in the result). Functions
take ``indicators=`` so that a caller (or a test) can pass an extended table without a
global registry.

Limits are the values the tables have always shown: Q/P 0.8 and ΔP/P 0.6 (TB 10621-2014 /
EN 14363 style safety limits, parameters.md §6), carbody 1.3 m/s² vertical and 1.0 m/s²
lateral (comfort, parameters.md §6), deck acceleration 5 m/s² (EN 1990 A2.4.4.2.1, direct
fastening). The case's own limits (deck acceleration by track type, wheelset lateral force
by axle load) and the verdicts are :func:`case_limits` and :func:`case_verdicts`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np
import xarray as xr

from railbridge.indices import STANDARD_GRAVITY

__all__ = [
    "INDICATORS",
    "Group",
    "Indicator",
    "Reduction",
    "by_group",
    "case_limits",
    "case_verdicts",
    "find_indicator",
    "indicator_table",
    "summarise",
    "train_verdict_attrs",
    "verdict_attrs",
    "without_not_produced",
]


class Reduction(StrEnum):
    """How an indicator reduces its source histories to one number (NaNs skipped)."""

    MAX = "max"
    ABSMAX = "absmax"
    MIN = "min"


class Group(StrEnum):
    """What an indicator speaks about."""

    TRAIN = "train"
    BRIDGE = "bridge"


@dataclass(frozen=True)
class Indicator:
    """One scalar summary of a run (module docstring)."""

    name: str
    sources: tuple[str, ...]
    reduction: Reduction
    units: str
    long_name: str
    label: str
    short: str
    group: Group
    display_scale: float = 1.0
    display_units: str = ""
    limit: float | None = None  # in display units
    in_g: bool = False  # an acceleration the seed's Table 4 gives in g

    @property
    def quantity(self) -> str:
        """What is measured, e.g. "carbody vertical acceleration" (the long name without
        "maximum (absolute)"), for table rows and figure titles."""
        return self.long_name.removeprefix("maximum ").removeprefix("absolute ")

    @property
    def table_units(self) -> str:
        """Units of the displayed value ("1" when dimensionless)."""
        return self.display_units or self.units

    def value(self, ds: xr.Dataset) -> float:
        """The reduced value of ``ds`` (NaN when no source value is finite)."""
        parts = [np.asarray(ds[s].values, dtype=float).ravel() for s in self.sources]
        values = np.concatenate(parts) if parts else np.empty(0)
        if self.reduction is Reduction.ABSMAX:
            values = np.abs(values)
        if not np.any(np.isfinite(values)):
            return float("nan")
        return float(np.nanmin(values) if self.reduction is Reduction.MIN else np.nanmax(values))


#: The registry, in the order of the ``railbridge run`` table.
INDICATORS: tuple[Indicator, ...] = (
    Indicator(
        "max_derailment_factor",
        ("derailment_factor",),
        Reduction.MAX,
        "1",
        "maximum derailment factor",
        "derailment factor Q/P",
        "Q/P",
        Group.TRAIN,
        limit=0.8,
    ),
    Indicator(
        "max_wheel_unloading_rate",
        ("wheel_unloading_rate",),
        Reduction.MAX,
        "1",
        "maximum wheel unloading rate",
        "wheel unloading rate",
        "ΔP/P",
        Group.TRAIN,
        limit=0.6,
    ),
    Indicator(
        "max_wheelset_lateral_force",
        ("wheelset_lateral_force",),
        Reduction.ABSMAX,
        "N",
        "maximum absolute wheelset lateral force",
        "wheelset lateral force",
        "H",
        Group.TRAIN,
        display_scale=1e-3,
        display_units="kN",
    ),
    Indicator(
        "max_carbody_vertical_acceleration",
        ("carbody_vertical_acceleration",),
        Reduction.ABSMAX,
        "m/s2",
        "maximum absolute carbody vertical acceleration",
        "carbody vertical acc.",
        "carbody vert.",
        Group.TRAIN,
        display_units="m/s2",
        limit=1.3,
        in_g=True,
    ),
    Indicator(
        "max_carbody_lateral_acceleration",
        # both bogie positions, as the summary has always been computed
        ("carbody_lateral_acceleration", "carbody_lateral_acceleration_rear"),
        Reduction.ABSMAX,
        "m/s2",
        "maximum absolute carbody lateral acceleration",
        "carbody lateral acc.",
        "carbody lat.",
        Group.TRAIN,
        display_units="m/s2",
        limit=1.0,
    ),
    Indicator(
        "max_carbody_vertical_acceleration_cog",
        ("carbody_vertical_acceleration_cog",),
        Reduction.ABSMAX,
        "m/s2",
        "maximum absolute carbody vertical acceleration at its centre of gravity",
        "carbody vert. acc. at CoG",
        "carbody vert. CoG",
        Group.TRAIN,
        display_units="m/s2",
        limit=1.3,
    ),
    Indicator(
        "max_carbody_lateral_acceleration_cog",
        ("carbody_lateral_acceleration_cog",),
        Reduction.ABSMAX,
        "m/s2",
        "maximum absolute carbody lateral acceleration at its centre of gravity",
        "carbody lat. acc. at CoG",
        "carbody lat. CoG",
        Group.TRAIN,
        display_units="m/s2",
        limit=1.0,
    ),
    Indicator(
        "max_midspan_vertical_displacement",
        ("bridge_midspan_vertical_displacement",),
        Reduction.ABSMAX,
        "m",
        "maximum absolute mid-span vertical displacement",
        "mid-span vertical disp.",
        "vert. disp.",
        Group.BRIDGE,
        display_scale=1e3,
        display_units="mm",
    ),
    Indicator(
        "max_midspan_vertical_acceleration",
        ("bridge_midspan_vertical_acceleration",),
        Reduction.ABSMAX,
        "m/s2",
        "maximum absolute mid-span vertical acceleration",
        "mid-span vertical acc.",
        "vert. acc.",
        Group.BRIDGE,
        display_units="m/s2",
        limit=5.0,
    ),
    Indicator(
        "max_midspan_lateral_displacement",
        ("bridge_midspan_lateral_displacement",),
        Reduction.ABSMAX,
        "m",
        "maximum absolute mid-span lateral displacement",
        "mid-span lateral disp.",
        "lat. disp.",
        Group.BRIDGE,
        display_scale=1e3,
        display_units="mm",
    ),
    Indicator(
        "max_midspan_lateral_acceleration",
        ("bridge_midspan_lateral_acceleration",),
        Reduction.ABSMAX,
        "m/s2",
        "maximum absolute mid-span lateral acceleration",
        "mid-span lateral acc.",
        "lat. acc.",
        Group.BRIDGE,
        display_units="m/s2",
    ),
)


def find_indicator(name: str, indicators: Sequence[Indicator] = INDICATORS) -> Indicator:
    """The indicator called ``name``; KeyError listing the known names otherwise.

    Examples
    --------
    >>> ind = find_indicator("max_midspan_vertical_displacement")
    >>> ind.units, ind.display_units, ind.quantity
    ('m', 'mm', 'mid-span vertical displacement')
    """
    for ind in indicators:
        if ind.name == name:
            return ind
    raise KeyError(f"unknown indicator {name!r}; known: {', '.join(i.name for i in indicators)}")


def by_group(group: Group, indicators: Sequence[Indicator] = INDICATORS) -> tuple[Indicator, ...]:
    """The indicators of one group, in registry order."""
    return tuple(i for i in indicators if i.group is group)


def summarise(
    ds: xr.Dataset, indicators: Sequence[Indicator] = INDICATORS
) -> dict[str, xr.DataArray]:
    """Every indicator whose sources are all in ``ds``, as scalar DataArrays with attrs."""
    return {
        ind.name: xr.DataArray(
            ind.value(ds), attrs={"units": ind.units, "long_name": ind.long_name}
        )
        for ind in indicators
        if all(s in ds for s in ind.sources)
    }


#: Deck-acceleration limits of EN 1990 A2.4.4.2.1(4), m/s²: ballasted track, and direct
#: fastening (slab track; a bare girder is taken as such).
DECK_ACCELERATION_LIMIT_BALLASTED = 3.5
DECK_ACCELERATION_LIMIT_DIRECT = 5.0


def case_limits(
    ballasted: bool, min_static_axle_load_N: float, indicators: Sequence[Indicator] = INDICATORS
) -> dict[str, float | None]:
    """The limit of each indicator for one case, in display units (None: no limit).

    As the registry's, except the deck acceleration, 3.5 m/s² on ballasted track and 5.0
    m/s² otherwise (EN 1990 A2.4.4.2.1(4); ``ballasted``: the track builder's
    ``BALLASTED``), and the wheelset lateral force, 10 + P₀/3 kN with P₀ the static axle
    load in kN (Prud'homme, EN 14363; the lightest axle's, which gives the lowest limit).
    """
    limits: dict[str, float | None] = {ind.name: ind.limit for ind in indicators}
    limits["max_midspan_vertical_acceleration"] = (
        DECK_ACCELERATION_LIMIT_BALLASTED if ballasted else DECK_ACCELERATION_LIMIT_DIRECT
    )
    limits["max_wheelset_lateral_force"] = 10.0 + min_static_axle_load_N / 1e3 / 3.0
    return limits


def case_verdicts(
    ds: xr.Dataset,
    ballasted: bool,
    not_produced: Sequence[str],
    indicators: Sequence[Indicator] = INDICATORS,
) -> dict[str, tuple[float | None, str]]:
    """(limit, verdict) of each indicator: "pass", "fail", "n/a" (in ``not_produced``: the
    train model's own list, ``TrainModelEntry.not_produced``) or "-" (no limit). Limits in
    display units (:func:`case_limits`)."""
    wheel = np.asarray(ds["static_wheel_load"].values, dtype=float)
    axle = wheel.reshape(-1, 2).sum(axis=1) if wheel.size % 2 == 0 else wheel
    limits = case_limits(ballasted, float(axle.min()), indicators)
    out: dict[str, tuple[float | None, str]] = {}
    for ind in indicators:
        if ind.name not in ds:
            continue
        limit = limits.get(ind.name)
        if ind.name in not_produced:
            out[ind.name] = (limit, "n/a")
        elif limit is None:
            out[ind.name] = (None, "-")
        else:
            value = float(ds[ind.name]) * ind.display_scale
            out[ind.name] = (limit, "pass" if value <= limit else "fail")
    return out


def without_not_produced(
    ds: xr.Dataset, train_model: str, not_produced: Sequence[str]
) -> xr.Dataset:
    """``ds`` with every indicator the train model cannot produce (``not_produced``, its
    entry's list) set to NaN: its history holds zeros (or round-off), and a stored 0 would
    read as a value."""
    names = [n for n in not_produced if n in ds]
    if not names:
        return ds
    out = ds.copy()
    for name in names:
        comment = f"not produced by train.model = {train_model!r} (n/a): NaN"
        out[name] = xr.DataArray(np.nan, attrs={**ds[name].attrs, "comment": comment})
        per_train = f"{name}_by_train"  # a run of several trains (solver.multi_train)
        if per_train in ds:
            out[per_train] = xr.full_like(ds[per_train], np.nan).assign_attrs(comment=comment)
    return out


def verdict_attrs(
    ds: xr.Dataset, ballasted: bool, not_produced: Sequence[str]
) -> dict[str, object]:
    """Result attrs: ``limit_<name>`` (display units) and ``verdict_<name>`` per indicator,
    and ``verdict`` = "fail" if any indicator fails, else "pass"."""
    attrs: dict[str, object] = {}
    verdicts = case_verdicts(ds, ballasted, not_produced)
    for name, (limit, verdict) in verdicts.items():
        if limit is not None:
            attrs[f"limit_{name}"] = float(limit)
        attrs[f"verdict_{name}"] = verdict
    attrs["verdict"] = "fail" if any(v == "fail" for _, v in verdicts.values()) else "pass"
    return attrs


def train_verdict_attrs(
    ds: xr.Dataset, indicators: Sequence[Indicator] = INDICATORS
) -> dict[str, object]:
    """Per train of a run with several (:mod:`railbridge.solver.multi_train`):
    ``verdict_train<k>`` = "fail" if any of its train indicators (``*_by_train``) exceeds
    the case's limit (``limit_*`` attrs, :func:`verdict_attrs`), else "pass"; and
    ``failing_train<k>``, the indicators that fail. Nothing for a single train."""
    if "train" not in ds.dims:
        return {}
    attrs: dict[str, object] = {}
    for i, k in enumerate(ds["train"].values):
        failing = []
        for ind in by_group(Group.TRAIN, indicators):
            name, limit = f"{ind.name}_by_train", ds.attrs.get(f"limit_{ind.name}")
            if name not in ds or limit is None:
                continue
            value = float(ds[name].values[i]) * ind.display_scale
            if np.isfinite(value) and value > float(limit):
                failing.append(ind.name)
        attrs[f"verdict_train{k}"] = "fail" if failing else "pass"
        attrs[f"failing_train{k}"] = ", ".join(failing)
    return attrs


def indicator_table(ds: xr.Dataset, indicators: Sequence[Indicator] = INDICATORS) -> str:
    """The ``railbridge run`` table: label, value in display units, unit, limit, verdict.

    Limits and verdicts are the case's (``limit_*`` / ``verdict_*`` attrs of the result,
    :func:`verdict_attrs`); a result without them shows the registry's limits.
    """
    head = f"{'indicator':28s} {'value':>12s}  {'unit':5s} {'limit':>7s}  verdict"
    lines = [head]
    for ind in indicators:
        if ind.name not in ds:
            continue
        verdict = str(ds.attrs.get(f"verdict_{ind.name}", ""))
        limit = ds.attrs.get(f"limit_{ind.name}", ind.limit if not verdict else None)
        lim = f"{float(limit):.4g}" if limit is not None else "-"
        if verdict == "n/a":
            lines.append(f"{ind.label:28s} {'n/a':>12s}  {ind.display_units:5s} {lim:>7s}  n/a")
            continue
        value = float(ds[ind.name]) * ind.display_scale
        lines.append(
            f"{ind.label:28s} {value:12.5g}  {ind.display_units:5s} {lim:>7s}  {verdict}".rstrip()
        )
        if ind.in_g:
            g = float(ds[ind.name]) / STANDARD_GRAVITY
            lines.append(f"{'  (' + ind.label.removesuffix(' acc.') + ', in g)':28s} {g:12.5g}  g")
    lines += _train_blocks(ds, indicators)
    if "verdict" in ds.attrs:
        lines.append(f"verdict: {ds.attrs['verdict']} (limits of this case: docs/solver.md)")
    return "\n".join(lines)


def _train_blocks(ds: xr.Dataset, indicators: Sequence[Indicator]) -> list[str]:
    """Per train of a run with several (:mod:`railbridge.solver.multi_train`), its train
    indicators against the case's limits; the rows above are the maxima over all trains."""
    if "train" not in ds.dims:
        return []
    lines = []
    for i, k in enumerate(ds["train"].values):
        d = "+x" if int(ds["train_direction"].values[i]) > 0 else "-x"
        speed = float(ds["train_speed"].values[i]) * 3.6
        verdict = ds.attrs.get(f"verdict_train{k}")
        shown = f": {verdict}" if verdict else ""
        lines.append(
            f"train {k} (track {int(ds['train_track'].values[i])}, {d}, {speed:g} km/h){shown}"
        )
        for ind in by_group(Group.TRAIN, indicators):
            name = f"{ind.name}_by_train"
            if name not in ds:
                continue
            value = float(ds[name].values[i]) * ind.display_scale
            limit = ds.attrs.get(f"limit_{ind.name}")
            lim = f"{float(limit):.4g}" if limit is not None else "-"
            if not np.isfinite(value):
                verdict, shown = "n/a", "n/a"
            else:
                verdict = "-" if limit is None else ("pass" if value <= limit else "fail")
                shown = f"{value:12.5g}"
            label = "  " + ind.label
            lines.append(
                f"{label:28s} {shown:>12s}  {ind.display_units:5s} {lim:>7s}  {verdict}".rstrip()
            )
    return lines
