"""The indicator registry drives every summary and table (issue 10): one row adds one."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from railbridge.indicators import (
    INDICATORS,
    Group,
    Indicator,
    Reduction,
    find_indicator,
    indicator_table,
)
from railbridge.params import default_scenario, scenario_to_toml
from railbridge.results import REQUIRED_SUMMARIES, REQUIRED_VARIABLES, make_result
from railbridge.study.report import sensitivity, sensitivity_markdown

#: A trivial new indicator: the smallest wheel load of the run, in kN.
MIN_WHEEL_LOAD = Indicator(
    "min_wheel_rail_vertical_force",
    ("wheel_rail_vertical_force",),
    Reduction.MIN,
    "N",
    "minimum wheel-rail vertical force",
    "smallest wheel load",
    "P min",
    Group.TRAIN,
    display_scale=1e-3,
    display_units="kN",
)


def _result(indicators=INDICATORS) -> xr.Dataset:
    wheels = [f"axle{a}.{s}" for a in (1, 2) for s in ("left", "right")]
    sizes = {"span": 1, "car": 1, "wheel": len(wheels), "time": 20}
    rng = np.random.default_rng(3)
    data = {
        name: rng.standard_normal(tuple(sizes[d] for d in dims))
        for name, (dims, _, _) in REQUIRED_VARIABLES.items()
    }
    data["wheel_rail_vertical_force"] = 7e4 + 1e4 * rng.standard_normal((len(wheels), 20))
    return make_result(
        time_s=np.arange(20) * 1e-3,
        n_spans=1,
        n_cars=1,
        wheel_labels=wheels,
        data=data,
        scenario_toml=scenario_to_toml(default_scenario()),
        seed=1,
        indicators=indicators,
    )


def test_the_registry_holds_the_contract_summaries_once_each():
    names = [i.name for i in INDICATORS]
    assert len(names) == len(set(names))
    assert set(REQUIRED_SUMMARIES) <= set(names)
    for ind in INDICATORS:
        assert ind.name.startswith("max_") and ind.units and ind.long_name


def test_every_summary_of_a_result_comes_from_the_registry():
    ds = _result()
    scalars = {name for name, var in ds.data_vars.items() if var.ndim == 0}
    # the fake result has no wheelset force or rear-bogie records: those rows are absent
    present = {i.name for i in INDICATORS if all(s in ds for s in i.sources)}
    assert scalars == present
    disp = np.abs(ds.bridge_midspan_vertical_displacement.values).max()
    assert float(ds.max_midspan_vertical_displacement) == disp  # a max is exact


def test_a_new_indicator_through_the_registry_reaches_result_run_table_and_sensitivity():
    extended = (*INDICATORS, MIN_WHEEL_LOAD)
    ds = _result(extended)
    expected = ds.wheel_rail_vertical_force.values.min()
    assert float(ds.min_wheel_rail_vertical_force) == expected
    assert ds.min_wheel_rail_vertical_force.attrs["units"] == "N"
    table = indicator_table(ds, extended)
    row = next(line for line in table.splitlines() if line.startswith("smallest wheel load"))
    assert f"{expected * 1e-3:.5g}" in row and "kN" in row
    # a two-case damage study of it: intact, then one damaged case 10 % lower
    study = xr.Dataset(
        coords={
            "case": ("case", [1, 2]),
            "damage_rate": ("case", [0.0, 0.4]),
            "case_label": ("case", ["a", "b"]),
            "case_hash": ("case", ["a", "b"]),
            "case_status": ("case", ["ok", "ok"]),
            "case_error": ("case", ["", ""]),
        }
    )
    study["min_wheel_rail_vertical_force"] = ("case", [5e4, 4.5e4], {"units": "N"})
    change = sensitivity(study, extended)
    assert change["min_wheel_rail_vertical_force"].tolist() == pytest.approx([0.0, -0.1])
    assert "| P min |" in sensitivity_markdown(study, change, extended)


def test_find_indicator_names_the_known_ones():
    with pytest.raises(KeyError, match="max_derailment_factor"):
        find_indicator("max_speed")
