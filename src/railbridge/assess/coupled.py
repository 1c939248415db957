"""Coupled runs beside the fast path: the scenario's own train, coupled, against its
moving forces by modes.

``railbridge assess --coupled SPEEDS`` runs the scenario's own train coupled at a few speeds
(a study: the command composes it, see :mod:`railbridge.assess.cli`); :func:`compare_coupled`
sets the fast path's moving forces of the same train, with the structure's Rayleigh damping
the coupled runs integrate, beside each run: the peak mid-span deck acceleration (EN band)
and deflection, with the coupled run's vehicle indicators. :func:`comparison_rows` is the
report's table of it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from railbridge.assess.assessment import Assessment
from railbridge.assess.engine import moving_force_history, prepare, train_case
from railbridge.params.scenario import TrainModel
from railbridge.params.units import m_per_s
from railbridge.solver.setup import resolve

__all__ = ["compare_coupled", "comparison_rows"]

#: The coupled run's indicators shown as they are (result variable names).
_VEHICLE_INDICATORS = (
    "max_derailment_factor",
    "max_wheel_unloading_rate",
    "max_carbody_vertical_acceleration",
)


def _check_runs(coupled: xr.Dataset, speeds_km_per_h: np.ndarray) -> None:
    """One coupled run per speed, in order, along the runs' dimension (a study's ``case``)."""
    dim = coupled.max_midspan_vertical_displacement.dims[0]
    if coupled.sizes[dim] != speeds_km_per_h.size:
        raise ValueError(
            f"coupled: {coupled.sizes[dim]} runs along {dim!r} for "
            f"{speeds_km_per_h.size} speeds; allowed: one run per speed, in order"
        )
    given = coupled.coords.get("train_speed_km_per_h")
    if given is not None and not np.array_equal(given.values, speeds_km_per_h):
        raise ValueError(
            f"coupled: the runs' train_speed_km_per_h {given.values.tolist()} are not the "
            f"speeds {speeds_km_per_h.tolist()}"
        )


def _column(values, units: str, long_name: str) -> tuple:
    return ("speed", np.asarray(values, dtype=float), {"units": units, "long_name": long_name})


def compare_coupled(
    result: Assessment, coupled: xr.Dataset, speeds_km_per_h: Sequence[float]
) -> xr.Dataset:
    """The fast path's moving forces of the scenario's own train beside its coupled runs.

    Parameters
    ----------
    result
        The assessment: its scenario (whose train ran coupled) and its structure.
    coupled
        The coupled runs' scalar summaries along one dimension, one run per speed in order
        (the combined result of a study over ``train.speed_km_per_h``; a
        ``train_speed_km_per_h`` coordinate, if present, must equal the speeds).
    speeds_km_per_h
        The runs' train speeds.

    Returns
    -------
    xarray.Dataset
        Along ``speed`` (m/s; coordinate ``speed_km_per_h`` as given): the peak mid-span
        deck acceleration (EN band) and downward deflection of the coupled runs and of the
        moving forces, and the coupled runs' ``max_derailment_factor``,
        ``max_wheel_unloading_rate`` and ``max_carbody_vertical_acceleration``.

    Raises
    ------
    ValueError
        If ``coupled`` does not hold one run per speed.
    """
    speeds_km_per_h = np.asarray(speeds_km_per_h, dtype=float)
    speeds = m_per_s(speeds_km_per_h)
    _check_runs(coupled, speeds_km_per_h)
    base = result.scenario
    moving = base.model_copy(
        update={"train": base.train.model_copy(update={"model": TrainModel.MOVING_FORCE})}
    )
    setup = resolve(moving)
    # the coupled runs integrate the structure's Rayleigh damping: so does this comparison
    engine = prepare(
        base,
        structure=result.engine.structure,
        damping="rayleigh",
        min_speed_m_per_s=float(speeds.min()),
    )
    case = train_case(engine, setup.passage, setup.plan, base.train.car_length_m)
    acceleration, deflection = [], []
    for v in speeds:
        fast = moving_force_history(engine, case, v)
        acceleration.append(np.abs(fast["midspan_acceleration"]).max())
        deflection.append(-fast["midspan_displacement"].min())
    data = {
        "coupled_midspan_acceleration": _column(
            coupled.max_midspan_vertical_acceleration.values,
            "m/s2",
            "coupled run: peak mid-span vertical deck acceleration",
        ),
        "moving_force_midspan_acceleration": _column(
            acceleration, "m/s2", "moving forces: peak mid-span deck acceleration, EN band"
        ),
        "coupled_midspan_deflection": _column(
            coupled.max_midspan_vertical_displacement.values,
            "m",
            "coupled run: largest mid-span vertical displacement",
        ),
        "moving_force_midspan_deflection": _column(
            deflection, "m", "moving forces: largest downward mid-span displacement"
        ),
        **{
            name: ("speed", coupled[name].values, dict(coupled[name].attrs))
            for name in _VEHICLE_INDICATORS
        },
    }
    coords = {
        "speed": ("speed", speeds, {"units": "m/s", "long_name": "train speed"}),
        "speed_km_per_h": ("speed", speeds_km_per_h, {"units": "km/h", "long_name": "train speed"}),
    }
    return xr.Dataset(data, coords=coords)


def comparison_rows(comparison: xr.Dataset) -> list[dict[str, str]]:
    """The report's table of :func:`compare_coupled`: one row of text cells per speed."""
    rows = []
    for i in range(comparison.sizes["speed"]):
        one = comparison.isel(speed=i)
        rows.append(
            {
                "speed (km/h)": f"{float(one.speed_km_per_h):g}",
                "deck acc. coupled (m/s²)": f"{float(one.coupled_midspan_acceleration):.3f}",
                "deck acc. moving forces (m/s²)": (
                    f"{float(one.moving_force_midspan_acceleration):.3f}"
                ),
                "deflection coupled (mm)": f"{1e3 * float(one.coupled_midspan_deflection):.3f}",
                "deflection moving forces (mm)": (
                    f"{1e3 * float(one.moving_force_midspan_deflection):.3f}"
                ),
                "Q/P": f"{float(one.max_derailment_factor):.3f}",
                "ΔP/P": f"{float(one.max_wheel_unloading_rate):.3f}",
                "carbody acc. (m/s²)": f"{float(one.max_carbody_vertical_acceleration):.3f}",
            }
        )
    return rows
