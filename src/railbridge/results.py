"""The result schema of a coupled run (DESIGN §5): names, dimensions, units, summaries, I/O.

A result is an :class:`xarray.Dataset` with coordinates ``time`` (s), ``span`` (1..n),
``car`` (1..n) and ``wheel`` (labels like ``car1.axle1.left``); the variables below with
fixed names and dimensions; every variable with ``units`` and ``long_name``; dataset attrs
``railbridge_version`` and ``scenario`` (the full resolved TOML) and ``seed``. More variables
are welcome; these are the contract.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from railbridge import __version__
from railbridge.errors import InputError
from railbridge.indicators import INDICATORS, Indicator, summarise
from railbridge.indices import (
    Axis,
    derailment_factor,
    lowpass,
    sperling_index,
    wheel_unloading_rate,
    wheelset_lateral_force,
)
from railbridge.outputs import atomic_path, note_input
from railbridge.params.loading import scenario_from_dict, scenario_to_toml
from railbridge.params.scenario import Scenario

__all__ = [
    "DECK_FILTER_ORDER",
    "FLIGHT_FRACTION",
    "FLIGHT_SHARE_WARNING",
    "OVERLOAD_WARNING",
    "REQUIRED_SUMMARIES",
    "REQUIRED_VARIABLES",
    "DeckBand",
    "RunHistory",
    "add_summaries",
    "assemble_result",
    "check_schema",
    "decimate",
    "deck_acceleration_band",
    "interval_mean",
    "make_result",
    "read_result",
    "schema_problems",
    "stored_scenario",
    "validity_warnings",
    "write_result",
]

#: name -> (dims, units, long_name)
REQUIRED_VARIABLES: dict[str, tuple[tuple[str, ...], str, str]] = {
    "bridge_midspan_vertical_displacement": (
        ("span", "time"),
        "m",
        "mid-span vertical displacement of the girder (z up)",
    ),
    "bridge_midspan_vertical_acceleration": (
        ("span", "time"),
        "m/s2",
        "mid-span vertical acceleration of the girder (z up)",
    ),
    "bridge_midspan_lateral_displacement": (
        ("span", "time"),
        "m",
        "mid-span lateral displacement of the girder (y left)",
    ),
    "bridge_midspan_lateral_acceleration": (
        ("span", "time"),
        "m/s2",
        "mid-span lateral acceleration of the girder (y left)",
    ),
    "wheel_rail_vertical_force": (
        ("wheel", "time"),
        "N",
        "vertical wheel-rail force P (wheel pressing on rail > 0)",
    ),
    "wheel_rail_lateral_force": (
        ("wheel", "time"),
        "N",
        "lateral wheel-rail force Q on the rail (y left)",
    ),
    "derailment_factor": (("wheel", "time"), "1", "derailment factor |Q|/P"),
    "wheel_unloading_rate": (("wheel", "time"), "1", "wheel unloading rate (P0 - P)/P0"),
    "carbody_vertical_acceleration": (
        ("car", "time"),
        "m/s2",
        "carbody vertical acceleration above the bogie centre",
    ),
    "carbody_lateral_acceleration": (
        ("car", "time"),
        "m/s2",
        "carbody lateral acceleration above the bogie centre",
    ),
}

#: Q/P is reported only where the wheel load is at least this fraction of its static value.
FLIGHT_FRACTION = 0.05
#: A run is flagged as outside the model's validity when a wheel is in flight (P below
#: FLIGHT_FRACTION P0) for more than this share of the record: the contact law has no
#: flange climbing or re-railing, and every running-safety limit is far exceeded by then.
FLIGHT_SHARE_WARNING = 0.10
#: ... or when a wheel-rail force exceeds this multiple of the static wheel load: beyond the
#: dynamic factors track and vehicles are designed for (≈ 1.5-2.5), where the linear track,
#: the Hertz law of small contact patches and the linearised wheel-rail geometry are
#: stretched past what they were verified for.
OVERLOAD_WARNING = 4.0


def validity_warnings(ds: xr.Dataset) -> tuple[str, ...]:
    """Sentences saying where a result leaves the model's validity (none: empty).

    Checks the wheel loads against :data:`FLIGHT_SHARE_WARNING` and
    :data:`OVERLOAD_WARNING`; the result holds the numbers either way.
    """
    if "wheel_rail_vertical_force" not in ds or "static_wheel_load" not in ds:
        return ()
    p = np.asarray(ds["wheel_rail_vertical_force"].values, dtype=float)
    p0 = np.asarray(ds["static_wheel_load"].values, dtype=float)[:, None]
    if p.size == 0 or not np.all(p0 > 0.0):
        return ()
    labels = [str(w) for w in ds["wheel"].values]
    out = []
    flight = np.mean(p < FLIGHT_FRACTION * p0, axis=1)
    worst = int(np.argmax(flight))
    if flight[worst] > FLIGHT_SHARE_WARNING:
        out.append(
            f"wheel {labels[worst]} is in flight for {flight[worst]:.0%} of the record (more "
            f"than {FLIGHT_SHARE_WARNING:.0%}): outside the contact model's validity"
        )
    ratio = np.max(p / p0, axis=1)
    worst = int(np.argmax(ratio))
    if ratio[worst] > OVERLOAD_WARNING:
        out.append(
            f"wheel {labels[worst]} carries {ratio[worst]:.1f} times its static load (more "
            f"than {OVERLOAD_WARNING:g}): outside the verified range of the track and contact "
            "models"
        )
    return tuple(out)


#: The summaries every result must hold (DESIGN §5); all summaries come from the indicator
#: registry :data:`railbridge.indicators.INDICATORS`.
REQUIRED_SUMMARIES: tuple[str, ...] = (
    "max_derailment_factor",
    "max_wheel_unloading_rate",
    "max_carbody_vertical_acceleration",
    "max_midspan_vertical_displacement",
    "max_midspan_vertical_acceleration",
    "max_midspan_lateral_displacement",
)


def add_summaries(ds: xr.Dataset, indicators: Sequence[Indicator] = INDICATORS) -> xr.Dataset:
    """Add the scalar summary of every registered indicator whose sources ``ds`` holds."""
    out = ds.copy()
    for name, value in summarise(ds, indicators).items():
        out[name] = value
    return out


def make_result(
    *,
    time_s: ArrayLike,
    n_spans: int,
    n_cars: int,
    wheel_labels: list[str],
    data: Mapping[str, ArrayLike],
    scenario_toml: str,
    seed: int,
    extra: Mapping[str, tuple[tuple[str, ...], ArrayLike, str, str]] | None = None,
    attrs: Mapping[str, Any] | None = None,
    coords_extra: Mapping[str, tuple] | None = None,
    indicators: Sequence[Indicator] = INDICATORS,
) -> xr.Dataset:
    """Assemble a schema-conforming result.

    Parameters
    ----------
    data
        Arrays of every name in :data:`REQUIRED_VARIABLES`, shaped by its dims.
    extra
        Further variables: name -> (dims, values, units, long_name).
    coords_extra
        Further coordinates: name -> (dim, values, attrs).
    indicators
        The indicator registry whose summaries are added.
    attrs
        Further dataset attributes (filters used, solver settings, ...).

    Raises
    ------
    ValueError
        A required variable is missing or has the wrong shape.
    """
    coords = {
        "time": ("time", np.asarray(time_s, dtype=float), {"units": "s", "long_name": "time"}),
        "span": ("span", np.arange(1, n_spans + 1), {"units": "1", "long_name": "span number"}),
        "car": ("car", np.arange(1, n_cars + 1), {"units": "1", "long_name": "car number"}),
        "wheel": (
            "wheel",
            np.asarray(wheel_labels, dtype=str),
            {"units": "1", "long_name": "wheel label car.axle.side"},
        ),
    }
    coords.update(coords_extra or {})
    ds = xr.Dataset(coords=coords)
    sizes = {name: len(c[1]) for name, c in coords.items()}
    for name, (dims, units, long_name) in REQUIRED_VARIABLES.items():
        if name not in data:
            raise ValueError(f"result variable {name!r} is missing")
        values = np.asarray(data[name], dtype=float)
        expected = tuple(sizes[d] for d in dims)
        if values.shape != expected:
            raise ValueError(f"{name} has shape {values.shape}; expected {expected} for {dims}")
        ds[name] = (dims, values, {"units": units, "long_name": long_name})
    for name, (dims, values, units, long_name) in (extra or {}).items():
        ds[name] = (dims, np.asarray(values), {"units": units, "long_name": long_name})
    ds.attrs.update(railbridge_version=__version__, scenario=scenario_toml, seed=int(seed))
    ds.attrs.update(attrs or {})
    return add_summaries(ds, indicators)


def check_schema(ds: xr.Dataset) -> None:
    """Raise ValueError if ``ds`` breaks the contract of DESIGN §5."""
    problems = schema_problems(ds)
    if problems:
        raise ValueError("result schema: " + "; ".join(problems))


def schema_problems(ds: xr.Dataset) -> list[str]:
    """Every way ``ds`` breaks the result contract of DESIGN §5 (empty: it conforms)."""
    problems = []
    for coord in ("time", "span", "car", "wheel"):
        if coord not in ds.coords:
            problems.append(f"coordinate {coord!r} missing")
    for name, (dims, _, _) in REQUIRED_VARIABLES.items():
        if name not in ds:
            problems.append(f"variable {name!r} missing")
        elif ds[name].dims != dims:
            problems.append(f"{name} has dims {ds[name].dims}, expected {dims}")
    for name in REQUIRED_SUMMARIES:
        if name not in ds or ds[name].ndim != 0:
            problems.append(f"scalar summary {name!r} missing")
    for name, var in ds.variables.items():
        if name not in ds.coords and not {"units", "long_name"} <= set(var.attrs):
            problems.append(f"{name} lacks units/long_name attrs")
    for attr in ("railbridge_version", "scenario", "seed"):
        if attr not in ds.attrs:
            problems.append(f"dataset attr {attr!r} missing")
    return problems


def write_result(ds: xr.Dataset, path: str | Path, *, atomic: bool = True) -> Path:
    """Write ``ds`` to NetCDF (h5netcdf), checked against the schema.

    ``atomic=True`` writes through :func:`railbridge.outputs.atomic_path` (no half-written
    file on failure); ``False`` writes ``path`` itself, for a caller that opened the
    temporary file itself before its run.
    """
    check_schema(ds)
    path = Path(path)
    if not atomic:
        ds.to_netcdf(path, engine="h5netcdf")
        return path
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    return path


def read_result(path: str | Path) -> xr.Dataset:
    """Open a result file into memory (an input of the current command: no output of it may
    replace the file)."""
    note_input(path)
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return ds.load()


@dataclass(frozen=True)
class RunHistory:
    """What a coupled simulation records at every integration step, whatever the train model.

    Structure arrays are the observation rows of
    :attr:`railbridge.structure.model.Structure.observation_rows`: mid-span vertical
    displacement of every span, then mid-span lateral, then the relative displacement
    girder − pier of every bearing spring.

    Attributes
    ----------
    time_s : (n_t,)
    observed_displacement, observed_velocity, observed_acceleration : (n_t, n_observed)
    wheel_vertical_force_N, wheel_lateral_force_N : (n_t, n_wheels), P on the rail (down
        > 0) and Q on the rail (y left)
    static_wheel_load_N : (n_wheels,) P0
    wheel_labels : n_wheels labels like ``car1.axle1.left``
    carbody_vertical_acceleration, carbody_lateral_acceleration : (n_t, n_cars, 3), above
        the front and the rear bogie centre and at the carbody's centre of gravity (m/s²)
    """

    time_s: NDArray
    observed_displacement: NDArray
    observed_velocity: NDArray
    observed_acceleration: NDArray
    wheel_vertical_force_N: NDArray
    wheel_lateral_force_N: NDArray
    static_wheel_load_N: NDArray
    wheel_labels: tuple[str, ...]
    carbody_vertical_acceleration: NDArray
    carbody_lateral_acceleration: NDArray

    @property
    def n_cars(self) -> int:
        """Number of cars (carbodies) recorded."""
        return int(self.carbody_vertical_acceleration.shape[1])


def interval_mean(x: NDArray, factor: int) -> NDArray:
    """Mean of ``x`` over the output interval centred on every ``factor``-th step (axis 0).

    The wheel–rail forces are decimated this way and not by :func:`decimate`: a contact
    force is ≥ 0 and jumps when a wheel lands after a flight, and a Butterworth filter rings
    below zero after such a jump (a negative wheel load, ΔP/P > 1). The mean over the
    interval is the impulse the wheel gave in it divided by its length: never below the
    smallest force in it, and still an anti-alias filter (a boxcar of the interval's
    length). The window is symmetric, with half weights on its two end steps when
    ``factor`` is even; the ends of the record repeat its first and last value.
    """
    if factor == 1:
        return x
    half = factor // 2
    weights = np.ones(2 * half + 1)
    if factor % 2 == 0:
        weights[[0, -1]] = 0.5
    weights /= weights.sum()
    padded = np.concatenate([np.repeat(x[:1], half, axis=0), x, np.repeat(x[-1:], half, axis=0)])
    picks = np.arange(0, x.shape[0], factor)
    out = np.zeros((picks.size, *x.shape[1:]))
    for j, w in enumerate(weights):
        out += w * padded[picks + j]
    return out


def decimate(x: NDArray, factor: int, dt: float) -> NDArray:
    """Anti-alias low-pass at 0.4 × the output rate along axis 0, then keep every factor-th."""
    if factor == 1:
        return x
    out_rate = 1.0 / (dt * factor)
    filtered = lowpass(np.moveaxis(x, 0, -1), dt, 0.4 * out_rate)
    return np.moveaxis(filtered, -1, 0)[::factor]


def _sperling(acc: NDArray, dt_out: float, axis: Axis) -> NDArray:
    """Sperling index per car of (n_t, n_cars) front-bogie accelerations (NaN if too short)."""
    return np.asarray(
        [
            sperling_index(acc[:, c], dt_out, axis) if acc.shape[0] > 8 else np.nan
            for c in range(acc.shape[1])
        ]
    )


#: Order of the deck-acceleration Butterworth filter (zero phase: applied forward and back).
DECK_FILTER_ORDER = 8
#: The filter's cutoff is f_max / DECK_PASS_RATIO, so that the zero-phase gain at f_max is
#: 1 / (1 + 0.75^16) = 0.990: the band up to f_max passes essentially unattenuated.
DECK_PASS_RATIO = 0.75
#: f3 / f2 of a simply supported Euler beam (9 / 4), the fallback when no mode is found.
SIMPLY_SUPPORTED_F3_OVER_F2 = 2.25


@dataclass(frozen=True)
class DeckBand:
    """The band over which the deck acceleration is evaluated (EN 1990 A2.4.4.2.1(4))."""

    f1_Hz: float
    f3_Hz: float
    max_Hz: float  # max(30 Hz, 1.5 f1, f3)
    cutoff_Hz: float  # of the low-pass filter
    f3_source: str = "its vertical mode"

    @property
    def description(self) -> str:
        """The filter as the result's attrs state it."""
        gain = 1.0 / (1.0 + DECK_PASS_RATIO ** (2 * DECK_FILTER_ORDER))
        return (
            f"zero-phase {DECK_FILTER_ORDER}th-order Butterworth low-pass at "
            f"{self.cutoff_Hz:.4g} Hz, chosen so that the band up to max(30 Hz, 1.5 f1, f3) = "
            f"{self.max_Hz:.4g} Hz (f1 = {self.f1_Hz:.4g} Hz, f3 = {self.f3_Hz:.4g} Hz, "
            f"{self.f3_source}; EN 1990 A2.4.4.2.1(4)) passes with a gain of at least {gain:.3f}"
        )


def deck_acceleration_band(structure: Any, mode: str) -> DeckBand | None:
    """The deck-acceleration band of ``structure``; None for ``mode = "none"`` (raw)."""
    if mode == "none":
        return None
    f1, f2 = (float(f) for f in structure.rayleigh_modes_Hz)
    try:
        f3, how = float(structure.third_vertical_mode_Hz), "its vertical mode"
    except RuntimeError:
        # a short girder under heavy track shares its third-order modes with the track (no
        # mode has half its energy in the girder): the simply supported ratio f3 = 2.25 f2
        f3, how = SIMPLY_SUPPORTED_F3_OVER_F2 * f2, "estimated as 2.25 f2 (no vertical mode)"
    f_max = max(30.0, 1.5 * f1, f3)
    return DeckBand(f1, f3, f_max, f_max / DECK_PASS_RATIO, how)


def _run_attrs(structure: Any, dt: float, k: int, deck: DeckBand | None) -> dict[str, Any]:
    """Dataset attrs of a run: the integration step, the filters used, the structure."""
    dt_out = dt * k
    return {
        "integration_time_step_s": dt,
        "output_filter": f"zero-phase 4th-order Butterworth low-pass at "
        f"{0.4 / dt_out:g} Hz before decimation to {dt_out:g} s"
        if k > 1
        else "none",
        "wheel_rail_force_filter": f"mean over each output interval of {dt_out:g} s "
        "(keeps P >= 0 where a Butterworth filter rings below zero after a landing)"
        if k > 1
        else "none",
        "deck_acceleration_filter": deck.description if deck is not None else "none (raw)",
        "carbody_acceleration_location": "above the front bogie centre (rear in *_rear, the "
        "carbody's centre of gravity in *_cog)",
        "derailment_factor_evaluation": f"NaN where P < {FLIGHT_FRACTION:g} P0 (flight)",
        "rayleigh_modes_Hz": list(structure.rayleigh_modes_Hz),
        "n_structure_dofs": structure.n_dofs,
    }


def _carbody_positions(cv_out: NDArray, cl_out: NDArray) -> dict[str, tuple]:
    """The carbody accelerations above the rear bogie and at the CoG (the front's are the
    schema's ``carbody_*_acceleration``)."""
    return {
        "carbody_vertical_acceleration_rear": (
            ("car", "time"),
            cv_out[:, :, 1].T,
            "m/s2",
            "carbody vertical acceleration above the rear bogie",
        ),
        "carbody_lateral_acceleration_rear": (
            ("car", "time"),
            cl_out[:, :, 1].T,
            "m/s2",
            "carbody lateral acceleration above the rear bogie",
        ),
        "carbody_vertical_acceleration_cog": (
            ("car", "time"),
            cv_out[:, :, 2].T,
            "m/s2",
            "carbody vertical acceleration at its centre of gravity",
        ),
        "carbody_lateral_acceleration_cog": (
            ("car", "time"),
            cl_out[:, :, 2].T,
            "m/s2",
            "carbody lateral acceleration at its centre of gravity",
        ),
    }


def assemble_result(
    history: RunHistory,
    structure: Any,
    scenario: Scenario,
    decimation: int,
    indicators: Sequence[Indicator] = INDICATORS,
) -> xr.Dataset:
    """The labelled result of a run (module docstring): filter, decimate, derive indicators.

    Every history is computed at the integration step and decimated by ``decimation`` after
    a zero-phase Butterworth low-pass at 0.4 × the output rate, except the wheel–rail
    forces, which are averaged over each output interval (:func:`interval_mean`: a wheel
    load stays ≥ 0); bridge accelerations are evaluated up to max(30 Hz, 1.5 f₁, f₃) (EN 1990
    A2.4.4.2.1(4); :func:`deck_acceleration_band`) unless ``run.deck_acceleration_filter``
    is "none". ``structure`` gives the
    observation layout, the bearing forces and f₁
    (:class:`railbridge.structure.model.Structure`).
    """
    dt = scenario.run.time_step_s
    k = decimation
    n_spans = scenario.bridge.n_spans
    n_mid = 2 * n_spans
    t_out = history.time_s[::k]
    deck = deck_acceleration_band(structure, scenario.run.deck_acceleration_filter)
    struct_u = history.observed_displacement[:, :n_mid]
    acc_f = history.observed_acceleration[:, :n_mid]
    if deck is not None:
        acc_f = lowpass(acc_f.T, dt, deck.cutoff_Hz, order=DECK_FILTER_ORDER).T
    u_out, a_out = decimate(struct_u, k, dt), decimate(acc_f, k, dt)
    p_out = interval_mean(history.wheel_vertical_force_N, k)
    q_out = interval_mean(history.wheel_lateral_force_N, k)
    cv_out = decimate(history.carbody_vertical_acceleration, k, dt)
    cl_out = decimate(history.carbody_lateral_acceleration, k, dt)
    p0 = history.static_wheel_load_N
    # Q/P is undefined while a wheel is (nearly) in flight: evaluated where P ≥ 5 % of P0
    qp = derailment_factor(q_out, p_out, FLIGHT_FRACTION * p0[None, :])
    data = {
        "bridge_midspan_vertical_displacement": u_out[:, :n_spans].T,
        "bridge_midspan_vertical_acceleration": a_out[:, :n_spans].T,
        "bridge_midspan_lateral_displacement": u_out[:, n_spans:].T,
        "bridge_midspan_lateral_acceleration": a_out[:, n_spans:].T,
        "wheel_rail_vertical_force": p_out.T,
        "wheel_rail_lateral_force": q_out.T,
        "derailment_factor": qp.T,
        "wheel_unloading_rate": wheel_unloading_rate(p_out, p0[None, :]).T,
        "carbody_vertical_acceleration": cv_out[:, :, 0].T,
        "carbody_lateral_acceleration": cl_out[:, :, 0].T,
    }
    dt_out = dt * k
    h = wheelset_lateral_force(q_out[:, 0::2], q_out[:, 1::2])
    extra = {
        **_carbody_positions(cv_out, cl_out),
        "sperling_index_vertical": (
            ("car",),
            _sperling(cv_out[:, :, 0], dt_out, Axis.VERTICAL),
            "1",
            "Sperling ride index, vertical, front bogie position",
        ),
        "sperling_index_lateral": (
            ("car",),
            _sperling(cl_out[:, :, 0], dt_out, Axis.LATERAL),
            "1",
            "Sperling ride index, lateral, front bogie position",
        ),
        "wheelset_lateral_force": (
            ("axle", "time"),
            h.T,
            "N",
            "wheelset lateral force H = Q_left + Q_right",
        ),
        "static_wheel_load": (("wheel",), p0, "N", "static wheel load P0"),
    }
    force = structure.bearing_forces_from_relative(
        history.observed_displacement[:, n_mid:], history.observed_velocity[:, n_mid:]
    )
    extra["bearing_force"] = (
        ("bearing", "time"),
        decimate(force, k, dt).T,
        "N",
        "bearing force K d + C dd/dt, d = girder - pier (z < 0: compression)",
    )
    # What a displacement transducer across the bearing reads: the quasi-static features of
    # the identification rest on it (railbridge.identify.quasistatic).
    extra["bearing_deformation"] = (
        ("bearing", "time"),
        decimate(history.observed_displacement[:, n_mid:], k, dt).T,
        "m",
        "bearing deformation d = girder - pier (z < 0: compression)",
    )
    return make_result(
        time_s=t_out,
        n_spans=n_spans,
        n_cars=history.n_cars,
        wheel_labels=list(history.wheel_labels),
        data=data,
        scenario_toml=scenario_to_toml(scenario),
        seed=scenario.run.seed,
        extra=extra,
        coords_extra={
            "bearing": (
                "bearing",
                list(structure.bearing_labels),
                {"units": "1", "long_name": "span.bearing.direction"},
            )
        },
        indicators=indicators,
        attrs=_run_attrs(structure, dt, k, deck),
    )


def stored_scenario(result: Path) -> Scenario:
    """The resolved scenario a result file stores (its ``scenario`` attribute), to re-run.

    Raises
    ------
    InputError
        A missing file, not a result, or a stored scenario that is missing, not TOML, or not
        a whole resolved scenario (one line naming the file).
    """
    if not result.is_file():
        raise InputError(f"{result}: result file not found")
    try:
        ds = read_result(result)
    except (OSError, ValueError) as exc:
        raise InputError(f"{result}: not a railbridge result file ({exc})") from None
    text = ds.attrs.get("scenario")
    if not isinstance(text, str):
        raise InputError(f"{result}: no stored scenario (attribute 'scenario' missing)")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{result}: its stored scenario is not valid TOML ({exc})") from None
    # a resolved scenario names its schema and every table: an empty or cut attribute would
    # otherwise run the built-in default case without a word
    if "schema_version" not in data:
        shown = "empty" if not text.strip() else "without schema_version"
        raise InputError(
            f"{result}: its stored scenario is {shown}; allowed: the full resolved scenario "
            "that railbridge run stores"
        )
    return scenario_from_dict(data, source=f"{result} (stored scenario)")
