"""Limits that fit the case and a verdict per indicator (issue 14 item 3)."""

from __future__ import annotations

import pytest

from railbridge.indicators import case_limits, indicator_table
from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario


def test_case_limits_follow_the_track_and_the_axle_load():
    slab = case_limits(False, 150e3)
    ballasted = case_limits(True, 150e3)
    # EN 1990 A2.4.4.2.1(4): 3.5 m/s² on ballasted track, 5.0 m/s² with direct fastening
    assert slab["max_midspan_vertical_acceleration"] == 5.0
    assert ballasted["max_midspan_vertical_acceleration"] == 3.5
    # Prud'homme: 10 + P0/3 kN, P0 the axle load in kN
    assert slab["max_wheelset_lateral_force"] == pytest.approx(60.0)
    assert slab["max_derailment_factor"] == 0.8 and slab["max_wheel_unloading_rate"] == 0.6


def test_a_moving_force_run_shows_na_where_it_has_no_vehicle_and_a_verdict_elsewhere():
    # one car's axle loads on ballasted track (its 3.5 m/s² deck limit): what is shown
    # depends on the train model and the track, not on the train's length
    sc = scenario_from_dict(
        {
            "train": {"model": "moving_force", "vehicle": "seed_crh380b", "n_cars": 1},
            "track": {"model": "ballasted"},
            "irregularity": {"spectrum": "none"},
            "run": {"run_out_time_s": 0.0},
        }
    )
    ds = run_scenario(sc)
    assert ds.attrs["verdict_max_derailment_factor"] == "n/a"
    assert ds.attrs["verdict_max_carbody_vertical_acceleration"] == "n/a"
    assert ds.attrs["limit_max_midspan_vertical_acceleration"] == 3.5
    assert ds.attrs["verdict_max_midspan_vertical_acceleration"] in ("pass", "fail")
    assert ds.attrs["verdict_max_midspan_vertical_displacement"] == "-"  # no limit
    table = indicator_table(ds)
    row = next(line for line in table.splitlines() if line.startswith("derailment factor"))
    assert "n/a" in row and "0.8" in row
    assert table.splitlines()[-1].startswith("verdict: ")


def test_each_train_of_a_run_with_several_gets_its_own_verdict():
    """Issue 28: the verdict names the train. Train 2 unloads its wheels beyond the limit,
    train 1 does not; the table says which."""
    import xarray as xr

    from railbridge.indicators import indicator_table, train_verdict_attrs

    ds = xr.Dataset(
        {
            "max_wheel_unloading_rate": ((), 0.7),
            "max_wheel_unloading_rate_by_train": (("train",), [0.3, 0.7]),
            "max_derailment_factor_by_train": (("train",), [0.2, 0.1]),
            "train_direction": (("train",), [1, -1]),
            "train_track": (("train",), [1, 2]),
            "train_speed": (("train",), [350 / 3.6, 300 / 3.6]),
        },
        coords={"train": [1, 2]},
        attrs={"limit_max_wheel_unloading_rate": 0.6, "limit_max_derailment_factor": 0.8},
    )
    attrs = train_verdict_attrs(ds)
    assert attrs["verdict_train1"] == "pass" and attrs["failing_train1"] == ""
    assert attrs["verdict_train2"] == "fail"
    assert attrs["failing_train2"] == "max_wheel_unloading_rate"
    ds.attrs.update(attrs)
    table = indicator_table(ds)
    assert "train 2 (track 2, -x, 300 km/h): fail" in table
    assert "train 1 (track 1, +x, 350 km/h): pass" in table
