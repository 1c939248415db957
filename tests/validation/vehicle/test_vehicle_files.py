"""Vehicle files (issue 13): each kind from a file through ``railbridge run`` against closed
forms, the ``vehicle show`` round trip, and bad files refused in one line.

The beam is verification.md §1-2's simply supported beam (L = 25 m, EI = 2.943e10 × 2.90,
m = 2303 kg/m) built by the full structure builder: no track, rigid piers, 1e13 N/m bearings
at the girder ends; the example scenario ``examples/beam_with_a_vehicle_file.toml``.
"""

from __future__ import annotations

import math
import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest
import tomli_w
import xarray as xr
from click.testing import CliRunner

from railbridge.cli import main
from railbridge.params import load_scenario, scenario_from_dict
from railbridge.solver.run import run_scenario
from railbridge.vehicle.catalog import LIBRARY_NAMES, resolve_vehicle, vehicle_show_text
from railbridge.vehicle.definitions import vehicle_definition, vehicle_from_spec

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"
L, E, I_M4, M_PER_L = 25.0, 2.943e10, 2.90, 2303.0
EI = E * I_M4


def _run_cli(tmp_path: Path, scenario: dict, vehicle: str) -> xr.Dataset:
    """``railbridge run`` of the example beam with ``scenario`` merged in and the vehicle file."""
    base = tomllib.loads((EXAMPLES / "beam_with_a_vehicle_file.toml").read_text())
    for table, values in scenario.items():
        base.setdefault(table, {}).update(values)
    base["train"]["vehicle"] = vehicle
    (tmp_path / "vehicles").mkdir(exist_ok=True)
    for name in ("sprung_mass.toml", "single_axle.toml", "twelve_axles.toml"):
        shutil.copy(EXAMPLES / "vehicles" / name, tmp_path / "vehicles" / name)
    path = tmp_path / "s.toml"
    path.write_text(tomli_w.dumps(base))
    out = tmp_path / "r.nc"
    result = CliRunner().invoke(main, ["run", str(path), "-o", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        return ds.load()


def _modal_midspan(offsets_m, loads_n, speed, t, n_modes: int = 15) -> np.ndarray:
    """Mid-span deflection of an undamped simply supported Euler beam under moving forces.

    Each mode q̈ + ω_n² q = (2/(m L)) Σ_k P_k sin(nπ x_k/L) while the axle is on the beam
    (Frýba 1999, *Vibration of solids and structures under moving loads*, §1.1): forced
    response A [sin Ω τ − (Ω/ω) sin ω τ], A = 2P / (m L (ω² − Ω²)), Ω = nπv/L, then free
    vibration from its state at the exit; superposed over axles (entry at t_k = −x_k / v).
    """
    w = np.zeros_like(t)
    for n in range(1, n_modes + 1):
        omega = (n * math.pi / L) ** 2 * math.sqrt(EI / M_PER_L)
        big = n * math.pi * speed / L
        shape = math.sin(n * math.pi / 2.0)
        if abs(shape) < 1e-12:
            continue
        for x0, p in zip(offsets_m, loads_n, strict=True):
            a = 2.0 * p / (M_PER_L * L * (omega**2 - big**2))
            tau = t - (-x0) / speed
            t_exit = L / speed
            on = (tau >= 0) & (tau <= t_exit)
            after = tau > t_exit
            q = np.zeros_like(t)
            q[on] = a * (np.sin(big * tau[on]) - big / omega * np.sin(omega * tau[on]))
            q_e = a * (math.sin(big * t_exit) - big / omega * math.sin(omega * t_exit))
            v_e = a * big * (math.cos(big * t_exit) - math.cos(omega * t_exit))
            s = tau[after] - t_exit
            q[after] = q_e * np.cos(omega * s) + v_e / omega * np.sin(omega * s)
            w += q * shape
    return w


def test_sprung_mass_from_a_file_matches_yang_and_yau(tmp_path):
    ds = _run_cli(tmp_path, {}, "vehicles/sprung_mass.toml")
    # verification.md §2 (converged 30-mode solution); issue 13 asks for 1 %
    peak = float(ds.max_midspan_vertical_displacement)
    assert peak == pytest.approx(2.230826e-4, rel=1e-2)
    assert float(ds.max_carbody_vertical_acceleration) == pytest.approx(1.627966e-2, rel=1e-2)


def test_single_axle_from_a_file_matches_the_modal_solution(tmp_path):
    speed = 0.1 * 2 * (math.pi / (2 * L**2) * math.sqrt(EI / M_PER_L)) * L  # α = 0.1
    ds = _run_cli(
        tmp_path,
        {"train": {"model": "moving_force", "speed_km_per_h": speed * 3.6}},
        "vehicles/single_axle.toml",
    )
    t = ds.time.values
    modal = _modal_midspan([0.0], [170e3], speed, t)
    peak = float(ds.max_midspan_vertical_displacement)
    # the FE beam against 15 modes: mesh and Newmark at ~400 steps per period give ~1e-4
    assert peak == pytest.approx(np.max(modal), rel=1e-2)
    # and the DAF of verification.md §1 at α = 0.1
    assert peak / (170e3 * L**3 / (48 * EI)) == pytest.approx(1.09645, rel=1e-2)


@pytest.mark.slow
def test_twelve_axle_train_from_a_file_matches_the_modal_superposition(tmp_path):
    speed = 200 / 3.6
    ds = _run_cli(
        tmp_path,
        {
            # Δt = 1.6e-4 s (400 steps per period of f1): at 5e-4 s the peak is 1.2 % low
            "train": {"model": "moving_force", "speed_km_per_h": 200.0},
        },
        "vehicles/twelve_axles.toml",
    )
    spec = tomllib.loads((EXAMPLES / "vehicles" / "twelve_axles.toml").read_text())
    t = ds.time.values
    modal = _modal_midspan(spec["axle_offsets_m"], spec["axle_loads_N"], speed, t)
    fe = -ds.bridge_midspan_vertical_displacement.isel(span=0).values
    # peak within 1 % (issue 13; found 0.16 %); the whole history within 1 % of the peak
    # (found 0.29 %: the FE mesh's consistent-load kinks and the time step)
    assert np.max(fe) == pytest.approx(np.max(modal), rel=1e-2)
    assert np.max(np.abs(fe - modal)) < 1e-2 * np.max(modal)
    assert ds.wheel.size == 24  # 12 axles, two wheels each: the file is the whole train


def _short(vehicle, model="full"):
    return {
        "train": {"model": model, "vehicle": vehicle, "n_cars": 1, "speed_km_per_h": 600.0},
        # moving forces on this 11 m span resolve its f3 (378 Hz) only with Δt ≤ 0.26 ms
        "run": {"lead_in_length_m": 0.0, "run_out_time_s": 0.0, "time_step_s": 2e-4},
        "track": {"rail_element_length_m": 0.325, "fe_approach_length_m": 5.0},
        "bridge": {"girder_length_m": 12.0, "span_length_m": 11.0},
        "irregularity": {"spectrum": "german_low", "min_wavelength_m": 2.0},
    }


@pytest.mark.parametrize("name", sorted(LIBRARY_NAMES))
def test_vehicle_show_reads_back_as_the_same_vehicle(name):
    text = vehicle_show_text(name)
    from railbridge.params.vehicle_schema import vehicle_spec_from_dict

    back = vehicle_from_spec(vehicle_spec_from_dict(tomllib.loads(text), source=name))
    assert back == resolve_vehicle(name)
    # and the definition of the object is the file's, number for number
    assert vehicle_definition(back)["name"] == name


@pytest.mark.slow
@pytest.mark.parametrize(("name", "model"), [("seed_crh380b", "full"), ("hslm_a3", "moving_force")])
def test_a_run_with_the_printed_file_equals_the_run_with_the_name(tmp_path, name, model):
    (tmp_path / "car.toml").write_text(vehicle_show_text(name))
    by_name = run_scenario(scenario_from_dict(_short(name, model)))
    by_file = run_scenario(scenario_from_dict(_short("car.toml", model), base_dir=tmp_path))
    assert by_file.attrs["scenario"] != by_name.attrs["scenario"]  # the file is stored inline
    for var in by_name.data_vars:
        np.testing.assert_array_equal(by_file[var].values, by_name[var].values, err_msg=var)


def test_the_resolved_scenario_holds_the_vehicle_and_reruns_from_the_result(tmp_path):
    """A result file alone re-runs its case: `scenario from` and `run --from`."""
    shutil.copytree(EXAMPLES / "vehicles", tmp_path / "vehicles")
    shutil.copy(EXAMPLES / "beam_with_a_vehicle_file.toml", tmp_path / "s.toml")
    runner = CliRunner()
    first = tmp_path / "a.nc"
    assert runner.invoke(main, ["run", str(tmp_path / "s.toml"), "-o", str(first)]).exit_code == 0
    shutil.rmtree(tmp_path / "vehicles")  # the vehicle file is gone; the result has it
    stored = runner.invoke(main, ["scenario", "from", str(first)])
    assert stored.exit_code == 0 and "[train.vehicle]" in stored.stdout
    assert 'name = "yang_yau_as_a_file"' in stored.stdout
    again = tmp_path / "b.nc"
    rerun = runner.invoke(main, ["run", "--from", str(first), "-o", str(again)])
    assert rerun.exit_code == 0, rerun.output
    a, b = xr.open_dataset(first, engine="h5netcdf"), xr.open_dataset(again, engine="h5netcdf")
    np.testing.assert_array_equal(
        a.bridge_midspan_vertical_displacement.values, b.bridge_midspan_vertical_displacement
    )
    assert a.attrs["scenario"] == b.attrs["scenario"]
    a.close()
    b.close()


def test_a_study_case_hash_follows_the_vehicle_content_not_its_file_name(tmp_path):
    from railbridge.params import scenario_to_toml
    from railbridge.study.plan import case_hash

    (tmp_path / "car.toml").write_text(vehicle_show_text("seed_crh380b"))
    one = scenario_to_toml(load_scenario(_write(tmp_path / "a.toml", "car.toml")))
    text = (tmp_path / "car.toml").read_text().replace("mass_kg = 38884.0", "mass_kg = 38000.0")
    (tmp_path / "car.toml").write_text(text)
    two = scenario_to_toml(load_scenario(_write(tmp_path / "a.toml", "car.toml")))
    assert case_hash(one) != case_hash(two)
    (tmp_path / "other_name.toml").write_text(text)
    three = scenario_to_toml(load_scenario(_write(tmp_path / "b.toml", "other_name.toml")))
    assert case_hash(three) == case_hash(two)


def _write(path: Path, vehicle: str) -> Path:
    path.write_text(f'schema_version = 1\n[train]\nvehicle = "{vehicle}"\n')
    return path


BAD_VEHICLES = [
    # (edit of the printed seed_crh380b file, text the one error line must contain)
    (("mass_kg = 38884.0", "mass_kg = -1.0"), "carbody.mass_kg = -1.0: allowed: greater than 0"),
    (("mass_kg = 38884.0", "mass_kg = inf"), "carbody.mass_kg = inf: allowed: a finite number"),
    (("mass_kg = 38884.0", 'mass_kg = "heavy"'), "carbody.mass_kg = 'heavy': allowed: a valid"),
    (("[carbody]", "[carbody]\nmass_kgs = 1.0"), "unknown key 'carbody.mass_kgs'"),
    (('kind = "full"', 'kind = "tram"'), "kind = 'tram'; allowed: full, sprung_mass"),
    (("schema_version = 1\n", ""), "missing key 'schema_version'"),
    (('type = "linear"', 'type = "magic"'), "secondary.lateral_damper"),
    (("damping_N_s_per_m = [2.45e6, 50e3]", "damping_N_s_per_m = [2.45e6]"), "one slope more"),
    (("cog_height_m = 0.46 ", "cog_height_m = 0.5 "), "equal to geometry.wheel_radius_m"),
    (("[geometry]\n", ""), None),  # a table's keys land in [secondary.bump_stop]: unknown key
]


@pytest.mark.parametrize(("edit", "needle"), BAD_VEHICLES, ids=[e[1] or "x" for e in BAD_VEHICLES])
def test_a_bad_vehicle_file_gives_exit_2_and_one_line(tmp_path, edit, needle):
    text = vehicle_show_text("seed_crh380b")
    assert edit[0] in text
    (tmp_path / "car.toml").write_text(text.replace(edit[0], edit[1], 1))
    scenario = _write(tmp_path / "s.toml", "car.toml")
    result = CliRunner().invoke(main, ["scenario", "check", str(scenario)])
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert result.exit_code == 2 and len(lines) == 1, result.output
    assert lines[0].startswith("railbridge: error: ")
    assert needle is None or needle in lines[0], lines[0]
    assert "car.toml" in lines[0] or "s.toml" in lines[0]


def test_vehicle_modes_of_a_file_equal_those_of_the_name(tmp_path):
    (tmp_path / "car.toml").write_text(vehicle_show_text("seed_crh380b"))
    runner = CliRunner()
    by_name = runner.invoke(main, ["vehicle", "modes", "seed_crh380b"])
    by_file = runner.invoke(main, ["vehicle", "modes", str(tmp_path / "car.toml")])
    assert by_name.exit_code == 0 and by_file.exit_code == 0, by_file.output
    assert by_name.stdout == by_file.stdout


def test_a_vehicle_of_the_wrong_kind_for_the_model_is_refused(tmp_path):
    shutil.copytree(EXAMPLES / "vehicles", tmp_path / "vehicles")
    path = tmp_path / "s.toml"
    path.write_text(
        'schema_version = 1\n[train]\nmodel = "full"\nvehicle = "vehicles/single_axle.toml"\n'
    )
    result = CliRunner().invoke(main, ["scenario", "check", str(path)])
    assert result.exit_code == 2
    assert "has kind = 'moving_force', which train.model = 'full' cannot run" in result.stderr


def _schema_keys(model, prefix=""):
    import typing

    for key, field in model.model_fields.items():
        flat = []
        for arg in typing.get_args(field.annotation) or (field.annotation,):
            flat += list(typing.get_args(arg)) or [arg]
        nested = [a for a in flat if isinstance(a, type) and hasattr(a, "model_fields")]
        if nested:
            for sub in nested:
                yield from _schema_keys(sub, f"{prefix}{key}.")
        else:
            yield prefix + key


def test_docs_vehicle_md_documents_every_key_of_the_vehicle_file_schema():
    from railbridge.params.vehicle_schema import FullVehicleSpec, MovingForceSpec, SprungMassSpec

    doc = (ROOT / "docs" / "vehicle.md").read_text()
    section = doc[doc.index("## Vehicle files") : doc.index("## Library")]
    missing = set()
    for model in (FullVehicleSpec, SprungMassSpec, MovingForceSpec):
        for key in _schema_keys(model):
            if f"`{key}`" not in section:
                missing.add(key)
    assert not missing, sorted(missing)


@pytest.mark.parametrize("path", sorted((EXAMPLES / "vehicles").glob("*.toml")), ids=str)
def test_every_example_vehicle_file_is_valid(path):
    from railbridge.params.vehicle_schema import load_vehicle_file

    assert vehicle_from_spec(load_vehicle_file(path)) is not None


@pytest.mark.slow
def test_run_scenario_takes_vehicle_objects_built_in_a_script():
    """Issue 13 item 5: the API takes a Vehicle, SprungMass or MovingForceTrain object."""
    from dataclasses import replace

    from railbridge.vehicle import MovingForceTrain, vehicle_by_name
    from railbridge.vehicle.simple import SprungMass

    base = load_scenario(EXAMPLES / "beam_with_a_vehicle_file.toml")
    by_file = run_scenario(base)
    sm = SprungMass("yang_yau_as_a_file", 5750.0, 1595e3, 0.0, 0.0)
    by_object = run_scenario(base, vehicle=sm)
    np.testing.assert_array_equal(
        by_object.bridge_midspan_vertical_displacement, by_file.bridge_midspan_vertical_displacement
    )
    mf = MovingForceTrain("one_axle", (0.0,), (170e3,))
    forces = scenario_from_dict(
        {**base.model_dump(mode="json", exclude_none=True), "train": {"model": "moving_force"}}
    )
    one = run_scenario(forces, vehicle=mf)
    assert one.wheel.size == 2 and "one_axle" in one.attrs["scenario"]
    car = replace(vehicle_by_name("seed_crh380b"), name="stiffer")
    short = scenario_from_dict(_short("seed_crh380b"))
    stiffer = run_scenario(short, vehicle=car)
    assert 'name = "stiffer"' in stiffer.attrs["scenario"]
