"""Every file under examples/ is run and gives a number it should (issue 26, "Examples as
tests", as scikit-fem runs its docs/examples).

``tests/unit/test_examples.py`` only checks the files (``scenario check``); here they run,
through the command line only (``railbridge run``, ``assess``, ``vehicle modes`` and
``vehicle show``), so that moving a module inside the package does not touch these tests.
Each number comes from outside the run: a closed form, a file's own masses and springs, an
EN rule. Cheap settings are written into a copy of the example in ``tmp_path``, beside a
copy of ``examples/vehicles`` so that its relative vehicle paths resolve.

The verification-beam example and the sprung-mass, single-axle and twelve-axle vehicle files
run against verification.md §1-2 in ``tests/validation/vehicle/test_vehicle_files.py``; their
file names are left out here so that ``tests/unit/test_examples.py``'s check that every
example is named by a running test looks there.
"""

from __future__ import annotations

import math
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import tomli_w
import xarray as xr
from click.testing import CliRunner, Result

from railbridge.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
#: the model's gravity: a sprung mass of 5750 kg stands on 2 x 28203.75 N (verification.md §1)
GRAVITY_M_PER_S2 = 9.81


def _cli(*args: str) -> Result:
    result = CliRunner().invoke(main, list(args))
    assert result.exit_code == 0, result.output
    return result


def _example_copy(tmp_path: Path, name: str, overrides: dict) -> Path:
    """``examples/name`` with ``overrides`` merged table by table, written into ``tmp_path``."""
    scenario = tomllib.loads((EXAMPLES / name).read_text("utf-8"))
    for table, values in overrides.items():
        scenario.setdefault(table, {}).update(values)
    shutil.copytree(EXAMPLES / "vehicles", tmp_path / "vehicles", dirs_exist_ok=True)
    path = tmp_path / name
    path.write_text(tomli_w.dumps(scenario), "utf-8")
    return path


def _run(scenario: Path) -> xr.Dataset:
    out = scenario.with_suffix(".nc")
    _cli("run", str(scenario), "-o", str(out), "--quiet")
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        return ds.load()


def _vehicle(name: str) -> dict:
    """A vehicle file's keys: a path under examples/, or a library name through ``vehicle show``."""
    path = EXAMPLES / name
    text = path.read_text("utf-8") if path.is_file() else _cli("vehicle", "show", name).stdout
    return tomllib.loads(text)


def _car_weight_n(car: dict) -> float:
    masses = car["carbody"]["mass_kg"] + 2 * car["bogie_frame"]["mass_kg"]
    return (masses + 4 * car["wheelset"]["mass_kg"]) * GRAVITY_M_PER_S2


def _axle_offsets_m(car: dict) -> np.ndarray:
    """Axles behind the leading one: two bogies 2 a_b apart, each of wheelbase 2 a_w."""
    a_b, a_w = car["geometry"]["bogie_half_distance_m"], car["geometry"]["half_wheelbase_m"]
    return np.array([0.0, -2 * a_w, -2 * a_b, -2 * a_b - 2 * a_w])


@pytest.mark.slow
def test_dipped_joint_gives_its_largest_wheel_force_on_the_dip(tmp_path):
    # nothing happens after the last axle has passed the dip: no run-out (≈ 20 s, not 33 s)
    ds = _run(_example_copy(tmp_path, "dipped_joint.toml", {"run": {"run_out_time_s": 0.0}}))
    sc = tomllib.loads(ds.attrs["scenario"])
    (dip,) = sc["irregularity"]["defect"]
    car = _vehicle(sc["train"]["vehicle"])
    speed = sc["train"]["speed_km_per_h"] / 3.6
    start = -max(sc["run"]["lead_in_length_m"], sc["track"]["fe_approach_length_m"])
    x0, length, depth = dip["position_m"], dip["wavelength_m"], dip["depth_m"]

    t = ds.time.values
    axle = [int(w.split(".")[1].removeprefix("axle")) - 1 for w in ds.wheel.values]
    x = start + speed * t[None, :] + _axle_offsets_m(car)[axle][:, None]  # (wheel, time)
    static = _car_weight_n(car) / 8
    dp = (ds.wheel_rail_vertical_force.values - static) / static
    peak_x = np.take_along_axis(x, np.abs(dp).argmax(axis=1)[:, None], axis=1)[:, 0]
    # the dip is the track's only defect: every wheel's largest ΔP is met on it
    # (found 0.81-0.88 λ into it, past the rigid-track maximum at λ/2)
    assert np.all((peak_x >= x0) & (peak_x <= x0 + length)), peak_x

    # following z = -(d/2)(1 - cos 2πs/λ) on rigid track takes ±m_w (d/2)(2πv/λ)² = ±2.3 P0
    # per wheel (m_w: half a wheelset): more than the static load, so the wheel unloads fully
    rigid = car["wheelset"]["mass_kg"] / 2 * depth / 2 * (2 * math.pi * speed / length) ** 2
    assert rigid > static
    assert float(ds.max_wheel_unloading_rate) == 1.0
    assert np.abs(dp).max() > 1.0  # the dip's ΔP is more than the static load (found 2.0)
    # before the leading axle reaches it the track is smooth: the bridge's curvature gives
    # v² π² w/L² ≈ 0.6 % of g; a tenth of the dip's ΔP leaves room for the rail seats and the
    # start on the approach rails (found 1.5 %)
    smooth = t < (x0 - start) / speed
    assert np.abs(dp[:, smooth]).max() < 0.1 * np.abs(dp).max()


def test_formation_carries_each_cars_own_weight_over_its_own_length(tmp_path):
    # moving forces on the girder (no track): the formation's cars, lengths and static axle
    # loads are all there, at ≈ 3 s instead of ≈ 60 s for the 8 full cars on slab track
    cheap = {
        "run": {"run_out_time_s": 0.0},
        "train": {"model": "moving_force"},
        "track": {"model": "none"},
        "irregularity": {"spectrum": "none"},
    }
    ds = _run(_example_copy(tmp_path, "formation.toml", cheap))
    sc = tomllib.loads(ds.attrs["scenario"])
    entries = tomllib.loads((EXAMPLES / "formation.toml").read_text("utf-8"))["train"]["cars"]
    cars, lengths = [], []
    for entry in entries:
        cars += [_vehicle(entry["vehicle"])] * entry["count"]
        lengths += [entry.get("car_length_m", sc["train"]["car_length_m"])] * entry["count"]
    assert ds.wheel.size == 8 * len(cars)

    # a symmetric car (no CoG offset) stands equally on its 8 wheels: exact up to round-off
    loads = ds.static_wheel_load.values.reshape(len(cars), 8)
    expected = np.array([_car_weight_n(car) / 8 for car in cars])[:, None]
    np.testing.assert_allclose(loads, np.broadcast_to(expected, loads.shape), rtol=1e-12)

    # first to last axle: consecutive car centres (L_k + L_k+1)/2 apart, and each end car's
    # outer axle a_b + a_w from its centre (194.2 m); the span is crossed in (L_g + that) / v
    geometry = [car["geometry"] for car in cars]
    half_spans = [g["bogie_half_distance_m"] + g["half_wheelbase_m"] for g in geometry]
    train_m = (sum(lengths) - (lengths[0] + lengths[-1]) / 2) + half_spans[0] + half_spans[-1]
    crossing = float(ds.span_exit_time[0] - ds.span_entry_time[0])
    speed = sc["train"]["speed_km_per_h"] / 3.6
    assert crossing == pytest.approx((sc["bridge"]["girder_length_m"] + train_m) / speed, rel=1e-9)


@pytest.mark.slow
def test_assess_damaged_resonates_at_f1_d_and_rocks_on_the_damaged_bearings_diagonal(tmp_path):
    # HSLM-A1 (coach length D = 18 m, verification.md §6) over 320-348 km/h, which holds its
    # first resonance f1 D ≈ 337.5 km/h; with the intact bridge beside it (≈ 13 s)
    out = tmp_path / "out"
    _cli("assess", str(EXAMPLES / "assess_damaged.toml"), "-o", str(out), "--trains",
         "hslm_a1", "--min-speed-km-per-h", "320", "--line-speed-km-per-h", "290",
         "--compare-intact", "--quiet")  # fmt: skip
    with xr.open_dataset(out / "assessment.nc", engine="h5netcdf") as ds:
        ds = ds.load()
    sc = tomllib.loads(ds.attrs["scenario"])
    assert [(d["case"], d["rate"]) for d in sc["damage"]] == [(3, 0.6)]
    # EN 1991-2 Table 6.6: prestressed concrete, L >= 20 m
    assert ds.attrs["damping_ratio"] == 0.01

    # Euler beam f1 = (π / 2L²) √(EI/m) (5.13 Hz); the slab track's mass and stiffness, the
    # bearings' and piers' flexibility and shear each move it by a few percent (found +1.6 %)
    bridge = sc["bridge"]
    ei = bridge["youngs_modulus_Pa"] * bridge["vertical_second_moment_m4"]
    euler = (
        math.pi
        / (2 * bridge["span_length_m"] ** 2)
        * math.sqrt(ei / bridge["mass_per_length_kg_per_m"])
    )
    f1 = ds.attrs["f1_Hz"]
    assert f1 == pytest.approx(euler, rel=0.05)

    # loads 18 m apart resonate at v = f1 D (verification.md §1): the sweep's peak is there,
    # to its resolution near a peak, the refinement step
    peak = float(ds.speed[ds.deck_acceleration.isel(train=0, span=0).values.argmax()]) * 3.6
    assert peak == pytest.approx(f1 * 18.0 * 3.6, abs=2.0)
    # a softer support lowers every eigenvalue (Rayleigh quotient): so the resonance speed
    intact = ds.intact_deck_acceleration.isel(train=0, span=0)
    assert float(ds.intact_speed[intact.values.argmax()]) * 3.6 >= peak

    # a soft corner of a girder on four bearings: the one redundant force is self-equilibrated,
    # +X on one diagonal, -X on the other (docs/assess.md: xy-sliding is the fixed bearing's
    # diagonal partner); its least and largest reactions both follow
    least = -ds.bearing_force_max.isel(train=0).max("speed")
    largest = -ds.bearing_force_min.isel(train=0).min("speed")
    intact_least = -ds.intact_bearing_force_max.isel(train=0).max("intact_speed")
    intact_largest = -ds.intact_bearing_force_min.isel(train=0).min("intact_speed")
    for bearing, sign in [("fixed", -1), ("xy_sliding", -1), ("x_sliding", 1), ("y_sliding", 1)]:
        name = f"span1.{bearing}.z"
        for damaged, healthy in [(least, intact_least), (largest, intact_largest)]:
            change = float(damaged.sel(bearing=name) - healthy.sel(bearing=name))
            assert np.sign(change) == sign, (name, change)

    # EN 1990 A2.4.4.2.1: 5 m/s² on direct fastening (the slab track); found 1.8 m/s²
    (row,) = np.flatnonzero(ds.check_quantity.str.startswith("peak deck acceleration").values)
    assert float(ds.check_limit[row]) == 5.0
    assert float(ds.check_value[row]) < 5.0 and str(ds.check_verdict[row].values) == "pass"


def _vertical_plane_frequencies_hz(car: dict) -> dict[str, np.ndarray]:
    """Carbody bounce and pitch, each with its bogie bounce, with the wheelsets held.

    The carbody (m_c, I_c) stands on 2 air springs k_s per bogie at ±a_b; each bogie (m_b) on
    4 primary springs k_p. Bounce: (z_c, z_b both) with M = diag(m_c, 2 m_b),
    K = [[4k_s, -4k_s], [-4k_s, 4k_s + 8k_p]]; pitch: (β_c, z_b anti-phase) with
    M = diag(I_c, 2 m_b), K = [[4k_s a_b², -4k_s a_b], [-4k_s a_b, 4k_s + 8k_p]].
    """
    k_s = car["secondary"]["vertical_stiffness_N_per_m"]
    k_p = car["primary"]["vertical_stiffness_N_per_m"]
    m_b, a_b = car["bogie_frame"]["mass_kg"], car["geometry"]["bogie_half_distance_m"]
    out = {}
    carbody = car["carbody"]
    for motion, inertia, arm in [
        ("bounce", carbody["mass_kg"], 1.0),
        ("pitch", carbody["pitch_inertia_kg_m2"], a_b),
    ]:
        k = np.array([[4 * k_s * arm**2, -4 * k_s * arm], [-4 * k_s * arm, 4 * k_s + 8 * k_p]])
        omega2 = scipy.linalg.eigh(k, np.diag([inertia, 2 * m_b]), eigvals_only=True)
        out[motion] = np.sqrt(omega2) / (2 * math.pi)
    return out


@pytest.mark.parametrize("name", ["vehicles/my_crh380b.toml", "vehicles/power_car.toml"])
def test_a_full_vehicle_files_vertical_modes_follow_from_its_own_springs(name, tmp_path):
    out = tmp_path / "modes.nc"
    _cli("vehicle", "modes", str(EXAMPLES / name), "-o", str(out))
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        frequency, description = ds.frequency_Hz.values, ds.description.values.astype(str)
    modes = _vertical_plane_frequencies_hz(_vehicle(name))
    named = {
        "carbody bounce": modes["bounce"][0],
        "bogie bounce (in phase)": modes["bounce"][1],
        "carbody pitch": modes["pitch"][0],
        "bogie bounce (anti-phase)": modes["pitch"][1],
    }
    for mode, expected in named.items():
        i = np.abs(frequency - expected).argmin()
        # a symmetric car (no CoG offset; longitudinal elements act through yaw only,
        # docs/vehicle.md) decouples these exactly: only round-off differs (found 1e-13)
        assert frequency[i] == pytest.approx(expected, rel=1e-9), mode
        assert description[i] == mode


def test_double_track_meeting_puts_the_fronts_together_at_mid_span(tmp_path):
    # moving forces of two-car trains on the girders (no track): the layout, not the vehicles
    cheap = {
        "run": {"run_out_time_s": 0.0},
        "train": {"model": "moving_force", "n_cars": 2},
        "track": {"model": "none"},
        "irregularity": {"spectrum": "none"},
    }
    ds = _run(_example_copy(tmp_path, "double_track_meeting.toml", cheap))
    sc = tomllib.loads(ds.attrs["scenario"])
    (other,) = sc["trains"]
    speed = sc["train"]["speed_km_per_h"] / 3.6
    # train 1 starts its lead-in before the girder (no FE approach without rails)
    t_meet = (other["meet_at_m"] + sc["run"]["lead_in_length_m"]) / speed
    front_2 = float(ds.train_leading_axle_start[1]) - other["speed_km_per_h"] / 3.6 * t_meet
    assert front_2 == pytest.approx(other["meet_at_m"], abs=1e-9)
    assert list(ds.train_track.values) == [1, 2] and list(ds.train_direction.values) == [1, -1]
    assert set(ds.wheel_train.values) == {1, 2} and ds.wheel.size == 2 * 2 * 8
    # two trains load the girder at once: deeper than either train's own passage could be,
    # so the deepest mid-span deflection comes while both are on the span
    both_on = (ds.time >= ds.train_span_entry_time.max("train")) & (
        ds.time <= ds.train_span_exit_time.min("train")
    )
    deepest = float(ds.time[ds.bridge_midspan_vertical_displacement.isel(span=0).argmin("time")])
    assert bool(both_on.sel(time=deepest))
