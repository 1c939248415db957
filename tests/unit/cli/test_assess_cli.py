"""``railbridge assess``: outputs, cache, bad input, --compare-intact and --coupled."""

from __future__ import annotations

import re

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from railbridge.cli import main

#: One train over 300 … 312 km/h: a few speeds, so the command runs in seconds.
_QUICK = ["--trains", "hslm_a1", "--min-speed-km-per-h", "300", "--line-speed-km-per-h", "260"]


def _run(args):
    return CliRunner().invoke(main, ["assess", *args], catch_exceptions=False)


@pytest.fixture(scope="module")
def assessed(tmp_path_factory):
    out = tmp_path_factory.mktemp("assess") / "out"
    result = _run([*_QUICK, "-o", str(out), "-q"])
    assert result.exit_code == 0, result.output
    return out, result


def test_writes_report_figures_and_envelopes(assessed):
    out, result = assessed
    assert "verdict: pass" in result.output
    page = (out / "report.html").read_text("utf-8")
    assert page.count('src="data:image/png;base64,') == 6  # every figure embedded
    assert not re.search(r"(src|href)=\"https?:", page)  # nothing fetched from the network
    assert "EN 1990 A2.4.4.2.1(4)P" in page and "schema_version = 1" in page
    assert sorted(p.name for p in (out / "figures").iterdir()) == [
        "bearing_reactions.png",
        "deck_acceleration.png",
        "dynamic_against_static.png",
        "dynamic_enhancement.png",
        "midspan_deflection.png",
        "twist.png",
    ]
    with xr.open_dataset(out / "assessment.nc", engine="h5netcdf") as ds:
        assert ds.deck_acceleration.dims == ("train", "speed", "span")
        assert list(ds.train.values) == ["hslm_a1"]
        assert ds.speed.min() == pytest.approx(300 / 3.6) and ds.speed.max() == pytest.approx(
            312 / 3.6
        )
        assert "check_clause" in ds and ds.attrs["verdict"] == "pass"
        assert "[bridge]" in ds.attrs["scenario"] and ds.attrs["railbridge_version"]
        assert ds.attrs["damping_ratio"] == pytest.approx(0.01)  # EN Table 6.6, PSC, L ≥ 20 m


def test_a_rerun_reads_the_cache_and_gives_the_same_numbers(assessed, tmp_path):
    out, _ = assessed
    with xr.open_dataset(out / "assessment.nc", engine="h5netcdf") as ds:
        before = ds.deck_acceleration.values.copy()
    again = _run([*_QUICK, "-o", str(out)])
    assert again.exit_code == 0
    assert "1 of 1 trains from the cache" in again.output
    with xr.open_dataset(out / "assessment.nc", engine="h5netcdf") as ds:
        np.testing.assert_array_equal(ds.deck_acceleration.values, before)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--trains", "no_such_train"], "no_such_train"),
        (["--speed-step-km-per-h", "20"], "--speed-step-km-per-h 20: allowed: 0 < step <= 10"),
        (["--refine-step-km-per-h", "5"], "--refine-step-km-per-h 5"),
        (["--min-speed-km-per-h", "500"], "--min-speed-km-per-h 500"),
        (["--line-speed-km-per-h", "-5"], "--line-speed-km-per-h -5: allowed"),
        (["--coupled", "fast"], "--coupled 'fast'"),
        (["--compare-intact"], "no [[damage]] entry"),
        (["missing.toml"], "missing.toml: scenario file not found"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, needle):
    result = _run([*args, "-o", str(tmp_path / "out")])
    assert result.exit_code == 2
    assert needle in result.output
    assert len(result.output.strip().splitlines()) == 1
    assert not (tmp_path / "out" / "report.html").exists()


@pytest.mark.slow
def test_compare_intact_and_coupled(tmp_path):
    scenario = tmp_path / "damaged.toml"
    scenario.write_text(
        "schema_version = 1\n[train]\nmodel = 'moving_force'\nvehicle = 'seed_crh380b'\n"
        "n_cars = 1\n[irregularity]\nspectrum = 'none'\n[[damage]]\ncase = 3\nrate = 0.6\n"
    )
    out = tmp_path / "out"
    result = _run(
        [str(scenario), *_QUICK, "--compare-intact", "--coupled", "300", "-o", str(out), "-q"]
    )
    assert result.exit_code == 0, result.output
    with xr.open_dataset(out / "assessment.nc", engine="h5netcdf") as ds:
        assert "check_intact_value" in ds and "intact_deck_acceleration" in ds
        # a damaged vertical bearing carries less: the least reaction of fixed.z changes
        (row,) = np.flatnonzero(
            ds.check_quantity.values == "least vertical reaction, bearing span1.fixed"
        )
        # its least reaction falls: ≈ −200 kN at 60 % on the default bridge (docs/assess.md)
        assert -400e3 < float(ds.check_value_change[row]) < -50e3
    page = (out / "report.html").read_text("utf-8")
    assert "intact margin" in page and "Coupled runs" in page
    # the coupled run of moving forces and the fast path's moving forces agree (1 %: the
    # fast path's verified bound, test_fast_path.py)
    cells = re.findall(r"<td>([0-9.]+)</td>", page.split("Coupled runs")[1])
    coupled_a, fast_a, coupled_u, fast_u = (float(c) for c in cells[1:5])
    assert fast_u == pytest.approx(coupled_u, rel=1e-2)
    assert fast_a == pytest.approx(coupled_a, rel=3e-2)  # the fast path's EN-band bound


@pytest.mark.slow
def test_trains_take_library_vehicles_and_vehicle_files(tmp_path):
    shown = CliRunner().invoke(main, ["vehicle", "show", "hslm_a2"], catch_exceptions=False)
    train_file = tmp_path / "my_train.toml"
    train_file.write_text(shown.output)
    out = tmp_path / "out"
    trains = f"hslm_a2,{train_file},seed_crh380b"
    result = _run([*_QUICK[2:], "--trains", trains, "-o", str(out), "-q"])
    assert result.exit_code == 0, result.output
    with xr.open_dataset(out / "assessment.nc", engine="h5netcdf") as ds:
        assert list(ds.train.values) == ["hslm_a2", "my_train", "seed_crh380b"]
        static = ds.static_midspan_deflection.values[:, 0]
        # the file is HSLM-A2 itself: the same axles give the same static deflection (the
        # dynamic response differs a little: a file has no coach length D, so the loop
        # law's ω uses the scenario's car length)
        assert static[1] == pytest.approx(static[0], rel=1e-12)
        # 8 CRH380B cars' static axle loads: a lighter train than HSLM-A2
        assert 0 < static[2] < static[0]
