"""Formations of different cars (issue 13 item 3): ``[[train.cars]]``."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner

from railbridge.cli import main
from railbridge.params import load_scenario, scenario_from_dict
from railbridge.params.vehicle_schema import load_vehicle_file
from railbridge.solver.run import run_scenario
from railbridge.vehicle import train_from_config, vehicle_by_name
from railbridge.vehicle.definitions import vehicle_from_spec
from railbridge.vehicle.static import GRAVITY_M_PER_S2, static_equilibrium

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"
POWER = vehicle_from_spec(load_vehicle_file(EXAMPLES / "vehicles" / "power_car.toml"))
TRAILER = vehicle_by_name("seed_crh380b")


def test_a_mixed_formations_static_wheel_loads_are_each_cars_own():
    sc = load_scenario(EXAMPLES / "formation.toml")
    assert sc.train.n_cars == 8  # 1 + 6 + 1, set by the loader
    train = train_from_config(sc.train)
    expected = [POWER] + [TRAILER] * 6 + [POWER]
    for k, vehicle in enumerate(expected):
        own = static_equilibrium(vehicle, GRAVITY_M_PER_S2).wheel_loads_N
        np.testing.assert_array_equal(train.static_wheel_loads_N[k], own)
    # the heavier end cars carry more: (48000 - 38884) kg more carbody on 8 wheels
    extra = (48000.0 - 38884.0) * GRAVITY_M_PER_S2 / 8
    assert float(train.static_wheel_loads_N[0].mean() - train.static_wheel_loads_N[1].mean()) == (
        pytest.approx(extra, rel=1e-9)
    )
    # car centres (L_k + L_k+1)/2 apart: 25.675 m power cars, 24.775 m trailers
    spacing = -np.diff(train.car_centre_offsets_m)
    np.testing.assert_allclose(spacing, [25.225] + [24.775] * 5 + [25.225], rtol=1e-12)


@pytest.mark.slow
def test_a_formation_of_identical_cars_equals_the_simple_form_bit_for_bit():
    base = {
        "run": {"lead_in_length_m": 2.0, "run_out_time_s": 0.0},
        "track": {"model": "none"},
        "irregularity": {"spectrum": "none"},
    }
    simple = scenario_from_dict({**base, "train": {"n_cars": 2}})
    cars = scenario_from_dict(
        {**base, "train": {"cars": [{"vehicle": "seed_crh380b", "count": 2}]}}
    )
    a, b = run_scenario(simple), run_scenario(cars)
    for var in a.data_vars:
        np.testing.assert_array_equal(a[var].values, b[var].values, err_msg=var)


def test_a_mixed_formation_runs_and_its_contact_forces_carry_each_cars_weight(tmp_path):
    """Smooth track, bare girder (as test_full_run's static balance): the time mean of each
    car's contact forces is its own weight."""
    shutil.copytree(EXAMPLES / "vehicles", tmp_path / "vehicles")
    sc = scenario_from_dict(
        {
            "train": {
                "cars": [
                    {"vehicle": "vehicles/power_car.toml", "count": 1, "car_length_m": 25.675},
                    {"vehicle": "seed_crh380b_bilinear_lateral", "count": 1},
                ]
            },
            "track": {"model": "none"},
            "bearings": {
                "law": "linear",
                "vertical_stiffness_N_per_m": 1e13,
                "lateral_stiffness_N_per_m": 1e13,
                "longitudinal_stiffness_N_per_m": 1e13,
            },
            "irregularity": {"spectrum": "none"},
            "run": {"lead_in_length_m": 2.0, "run_out_time_s": 0.0},
        },
        base_dir=tmp_path,
    )
    ds = run_scenario(sc)
    for car, vehicle in ((1, POWER), (2, vehicle_by_name("seed_crh380b_bilinear_lateral"))):
        wheels = [w for w in ds.wheel.values if str(w).startswith(f"car{car}.")]
        total = ds.wheel_rail_vertical_force.sel(wheel=wheels).sum("wheel")
        weight = static_equilibrium(vehicle, GRAVITY_M_PER_S2).weight_N
        # as test_schema_and_static_balance: bounded momentum, small start/end transient
        assert float(total.mean()) == pytest.approx(weight, rel=2e-3), car
    assert np.all(np.isfinite(ds.carbody_lateral_acceleration.values))
    assert ds.car.size == 2


def test_a_formation_of_different_wheel_geometry_is_refused(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text(
        'schema_version = 1\n[[train.cars]]\nvehicle = "seed_crh380b"\ncount = 1\n'
        '[[train.cars]]\nvehicle = "manchester_benchmark_1"\ncount = 1\n'
    )
    result = CliRunner().invoke(main, ["scenario", "check", str(path)])
    assert result.exit_code == 2
    assert "rolling_circle_half_distance_m = 0.75 differs from the first car's" in result.stderr


def test_a_formation_needs_full_vehicles(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('schema_version = 1\n[[train.cars]]\nvehicle = "hslm_a1"\ncount = 1\n')
    result = CliRunner().invoke(main, ["scenario", "check", str(path)])
    assert result.exit_code == 2 and "allowed: full vehicles" in result.stderr


def test_run_scenario_takes_a_formation_of_objects():
    base = {
        "run": {"lead_in_length_m": 2.0, "run_out_time_s": 0.0},
        "track": {"model": "none"},
        "irregularity": {"spectrum": "none"},
    }
    sc = scenario_from_dict(base)
    ds = run_scenario(sc, vehicle=[(POWER, 1, 25.675), (TRAILER, 1)])
    assert ds.car.size == 2 and "illustrative_power_car" in ds.attrs["scenario"]
    loads = ds.static_wheel_load.values.reshape(2, 8)
    assert loads[0].sum() > loads[1].sum()
