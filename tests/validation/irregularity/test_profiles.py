"""Measured profiles from CSV files and local defects (issue 13 item 6)."""

from __future__ import annotations

import tomllib
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.integrate import solve_ivp

from railbridge.cli import main
from railbridge.irregularity.build import track_irregularity
from railbridge.irregularity.profiles import defect_components, read_profile
from railbridge.params import scenario_from_dict
from railbridge.params.scenario import DefectEntry
from railbridge.solver.run import run_scenario
from railbridge.vehicle import quarter_car_by_name, quarter_car_rates, quarter_car_transfer

SPEED = 350 / 3.6


def _write_csv(path: Path, x, columns: dict) -> Path:
    lines = [",".join(["x_m", *columns])]
    for i, xi in enumerate(x):
        lines.append(",".join([repr(float(xi)), *(repr(float(v[i])) for v in columns.values())]))
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.slow
@pytest.mark.parametrize("wavelength_m", [100.0, 40.0, 15.0])
def test_a_sinusoid_from_a_profile_file_reproduces_the_quarter_car_transfer(tmp_path, wavelength_m):
    """The quarter-car |H(ω)| test of tests/validation/vehicle, driven through the file path:
    CSV → read_profile → track_irregularity → cubic-Hermite evaluation."""
    model = quarter_car_by_name("seed_crh380b")
    amplitude = 1e-3
    t_end = 16.0 + 2 * wavelength_m / SPEED
    x = np.arange(0.0, SPEED * t_end + 20.0, wavelength_m / 40.0)
    profile = amplitude * np.cos(2 * np.pi * x / wavelength_m)
    path = _write_csv(
        tmp_path / "p.csv", x, {"vertical_left_m": profile, "vertical_right_m": profile}
    )
    config = scenario_from_dict(
        {"irregularity": {"spectrum": "file", "file": str(path), "min_wavelength_m": 1.0}}
    ).irregularity
    sample = track_irregularity(config, seed=0, x0_m=0.0, length_m=SPEED * t_end + 10.0)
    assert sample is not None
    omega = 2 * np.pi * SPEED / wavelength_m

    def rate(t, state):
        (vals, slopes) = sample.at(np.array([SPEED * t]))
        return quarter_car_rates(model, state, vals[0, 0], slopes[0, 0] * SPEED)

    t = np.linspace(16.0, t_end, 801)
    solution = solve_ivp(
        rate, (0.0, t_end), [amplitude, amplitude, 0.0, 0.0], method="DOP853",
        rtol=1e-10, atol=1e-14, t_eval=t,
    )  # fmt: skip
    h_body, h_bogie = quarter_car_transfer(model, omega)
    phasor = amplitude * np.exp(1j * omega * t)
    for response, h in ((solution.y[0], h_body), (solution.y[1], h_bogie)):
        scale = max(1.0, abs(h)) * amplitude
        # the resampled profile (spline of 40 points a wave, then the grid's Hermite) is the
        # sinusoid to ~1e-6 of its amplitude: 1e-5 of the scale covers it and the integration
        np.testing.assert_allclose(response, (h * phasor).real, rtol=0, atol=1e-5 * scale)
        np.testing.assert_allclose(np.abs(response).max(), abs(h) * amplitude, rtol=1e-4)


def test_rails_become_the_components_of_the_samples_module(tmp_path):
    x = np.linspace(0.0, 10.0, 11)
    cols = {
        "vertical_left_m": 1e-3 * np.ones(11),
        "vertical_right_m": -1e-3 * np.ones(11),
        "lateral_left_m": 2e-3 * np.ones(11),
    }
    prof = read_profile(_write_csv(tmp_path / "p.csv", x, cols))
    # z_v = (zL + zR)/2, y_a = (yL + yR)/2, c = zL - zR, g = yL - yR
    np.testing.assert_allclose(prof.components[:, 0], [0.0, 1e-3, 2e-3, 2e-3], atol=1e-15)


def test_cosine_dip_and_bump_on_one_or_both_rails():
    x = np.linspace(-1.0, 6.0, 701)
    dip = DefectEntry(kind="dip", wavelength_m=4.0, depth_m=2e-3, position_m=0.0)
    bump = DefectEntry(kind="bump", wavelength_m=4.0, depth_m=2e-3, position_m=0.0, rail="left")
    vals, slopes = defect_components([dip], x)
    expected = np.where((x >= 0) & (x <= 4), -1e-3 * (1 - np.cos(2 * np.pi * x / 4)), 0.0)
    np.testing.assert_allclose(vals[0], expected, atol=1e-18)
    assert np.min(vals[0]) == pytest.approx(-2e-3, rel=1e-6)  # the depth, at mid-defect
    # central differences on a 1 cm grid: error ≈ Δx · (curvature jump d k²/2) / 2 ≈ 1.2e-5
    # at the defect's two ends, ~1e-7 inside
    np.testing.assert_allclose(slopes[0], np.gradient(expected, x), atol=2e-5)
    assert np.all(vals[2] == 0.0)  # both rails: no cross-level
    vals, _ = defect_components([bump], x)
    # left rail only: z_v = z_L / 2, c = z_L
    assert np.max(vals[0]) == pytest.approx(1e-3, rel=1e-6)
    assert np.max(vals[2]) == pytest.approx(2e-3, rel=1e-6)


SHORT = {
    "train": {"n_cars": 1, "speed_km_per_h": 300.0},
    "run": {"lead_in_length_m": 0.0, "run_out_time_s": 0.0},
    "track": {"rail_element_length_m": 0.325, "fe_approach_length_m": 5.0},
    "bridge": {"girder_length_m": 12.0, "span_length_m": 11.0},
    "irregularity": {"spectrum": "german_low", "min_wavelength_m": 2.0},
}


def _with(irregularity: dict) -> dict:
    return {**SHORT, "irregularity": {**SHORT["irregularity"], **irregularity}}


def test_a_profile_file_of_a_random_sample_runs_as_the_sample(tmp_path):
    """Model hierarchy: the random sample written to CSV at 5 cm and read back gives the
    same run as the sample itself, to the resampling error."""
    from railbridge.solver.preflight import irregularity_path
    from railbridge.solver.setup import resolve

    sc = scenario_from_dict(SHORT)
    setup = resolve(sc)
    offsets, plan = setup.passage.axle_offsets_m, setup.plan
    x0, length = irregularity_path(plan, offsets, sc.train.speed_m_per_s)
    sample = track_irregularity(sc.irregularity, seed=sc.run.seed, x0_m=x0, length_m=length)
    x = np.arange(x0, x0 + length, 0.05)
    rails = sample.rails(x)
    path = _write_csv(
        tmp_path / "measured.csv",
        x,
        {
            "vertical_left_m": rails.z_left_m,
            "vertical_right_m": rails.z_right_m,
            "lateral_left_m": rails.y_left_m,
            "lateral_right_m": rails.y_right_m,
        },
    )
    random_run = run_scenario(sc)
    file_run = run_scenario(scenario_from_dict(_with({"spectrum": "file", "file": str(path)})))
    names = ("max_wheel_unloading_rate", "max_derailment_factor")
    names += ("max_carbody_vertical_acceleration", "max_midspan_vertical_displacement")
    for name in names:
        # 5 cm rows of waves ≥ 2 m: the spline's error is ~1e-5 of the profile
        assert float(file_run[name]) == pytest.approx(float(random_run[name]), rel=1e-3), name
    assert "file_sha256" in file_run.attrs["scenario"]


@pytest.mark.slow
def test_a_cosine_dip_on_smooth_track_loads_the_wheels_where_it_is(tmp_path):
    from railbridge.solver.setup import resolve

    smooth = run_scenario(scenario_from_dict(_with({"spectrum": "none"})))
    dip = {"kind": "dip", "wavelength_m": 1.0, "depth_m": 1e-3, "position_m": 6.0}
    sc = scenario_from_dict(_with({"spectrum": "none", "defect": [dip]}))
    dipped = run_scenario(sc)
    p = dipped.wheel_rail_vertical_force.sel(wheel="car1.axle1.left").values
    p_smooth = smooth.wheel_rail_vertical_force.sel(wheel="car1.axle1.left").values
    p0 = float(dipped.static_wheel_load.sel(wheel="car1.axle1.left"))
    # where the leading axle is at each output time
    start = resolve(sc).passage.start_m
    x_lead = start + sc.train.speed_m_per_s * dipped.time.values
    before = x_lead < 6.0 - 0.1  # an output interval (8 cm) before the dip
    # until the leading wheel reaches the dip every wheel runs on the same smooth track
    np.testing.assert_allclose(p[before], p_smooth[before], rtol=0, atol=1e-6 * p0)
    assert np.max(np.abs(p[~before] - p_smooth[~before])) > 0.2 * p0  # a 1 mm dip: a large P2
    assert np.max(p) > np.max(p_smooth) + 0.2 * p0


BAD_PROFILES = [
    ("y_m,vertical_left_m\n0,0\n1,0\n2,0\n3,0\n", "allowed: x_m and at least one of"),
    ("x_m,vertical_left_m,bogus\n0,0,0\n1,0,0\n2,0,0\n3,0,0\n", "header x_m,vertical_left_m,bogus"),
    ("x_m,vertical_left_m\n0,0\n2,0\n1,0\n3,0\n", "row 4, x_m = 1 after 2; allowed: strictly"),
    ("x_m,vertical_left_m\n0,0\n1,nan\n2,0\n3,0\n", "row 3, vertical_left_m = 'nan'"),
    ("x_m,vertical_left_m\n0,0\n1,abc\n2,0\n3,0\n", "vertical_left_m = 'abc'; allowed: a finite"),
    ("x_m,vertical_left_m\n0,0\n1,0\n", "2 data rows; allowed: 4 to"),
    ("x_m,vertical_left_m\n0,0\n1,0\n2,0\n3,0\n", "the profile covers x = 0 … 3 m"),
    ("x_m,vertical_left_m\n" + "".join(f"{x},0\n" for x in range(-50, 200)), "rows up to 1 m"),
]


@pytest.mark.parametrize(("text", "needle"), BAD_PROFILES, ids=[b[1] for b in BAD_PROFILES])
def test_a_bad_profile_file_gives_exit_2_and_one_line(tmp_path, text, needle):
    (tmp_path / "p.csv").write_text(text)
    path = tmp_path / "s.toml"
    path.write_text(
        'schema_version = 1\n[train]\nn_cars = 1\n[irregularity]\nspectrum = "file"\n'
        'file = "p.csv"\nmin_wavelength_m = 2.0\n'
    )
    result = CliRunner().invoke(main, ["scenario", "check", str(path)])
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.exit_code == 2 and len(lines) == 1, result.output
    assert lines[0].startswith("railbridge: error: ") and needle in lines[0], lines[0]


def test_a_missing_profile_file_and_a_file_without_its_spectrum_are_refused(tmp_path):
    path = tmp_path / "s.toml"
    path.write_text('schema_version = 1\n[irregularity]\nspectrum = "file"\nfile = "no.csv"\n')
    result = CliRunner().invoke(main, ["scenario", "check", str(path)])
    assert result.exit_code == 2 and "not found" in result.stderr
    (tmp_path / "p.csv").write_text("x_m,vertical_left_m\n0,0\n1,0\n2,0\n3,0\n")
    path.write_text('schema_version = 1\n[irregularity]\nfile = "p.csv"\n')
    result = CliRunner().invoke(main, ["scenario", "check", str(path)])
    assert result.exit_code == 2 and "spectrum = 'file' together with file" in result.stderr


def test_defects_need_the_full_model():
    from railbridge.errors import InputError
    from railbridge.solver.preflight import preflight

    dip = {"kind": "dip", "wavelength_m": 1.0, "depth_m": 1e-3, "position_m": 6.0}
    sc = scenario_from_dict({"train": {"model": "moving_force"}, "irregularity": {"defect": [dip]}})
    with pytest.raises(InputError, match=r"need train\.model = 'full'"):
        preflight(sc)


def test_a_changed_profile_file_is_refused_for_a_stored_scenario(tmp_path):
    from railbridge.errors import InputError
    from railbridge.params import scenario_to_toml

    x = np.arange(-40.0, 120.0, 0.25)
    path = _write_csv(tmp_path / "p.csv", x, {"vertical_left_m": np.zeros(x.size)})
    sc = scenario_from_dict(_with({"spectrum": "file", "file": str(path)}))
    stored = tomllib.loads(scenario_to_toml(sc))
    assert scenario_from_dict(stored) == sc  # unchanged file: the stored scenario stands
    _write_csv(path, x, {"vertical_left_m": 1e-4 * np.ones(x.size)})
    with pytest.raises(InputError, match="has changed since this scenario was resolved"):
        scenario_from_dict(stored)
