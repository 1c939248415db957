"""``railbridge identify``: the measurement file's checks (one line, exit 2, nothing
written) and a run on a committed measurement (a coupled run of case #3 at 80 %, track seed
and sensor noise unknown to the identification: docs/identify/make_measurements.py)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from railbridge.cli import main
from railbridge.errors import InputError
from railbridge.identify.measurement import read_measurement

DATA = Path(__file__).resolve().parents[2] / "data" / "identify"
CASE3 = DATA / "case3_rate80.nc"


def _write(path: Path, *, exit_s: float | None = 0.5, duration_s: float = 3.0, var=None):
    t = np.arange(0.0, duration_s, 1e-3)
    name = var or "bridge_midspan_vertical_acceleration"
    dim = "bearing" if name == "bearing_force" else "span"
    coord = ["span1.fixed.z"] if dim == "bearing" else [1]
    y = np.exp(-t) * np.sin(2 * np.pi * 5.2 * t)
    ds = xr.Dataset({name: ((dim, "time"), y[None, :])}, coords={"time": t, dim: coord})
    if exit_s is not None:
        ds.attrs["train_exit_time_s"] = exit_s
    ds.to_netcdf(path, engine="h5netcdf")
    return path


def test_a_measurement_reads_its_channels_and_passage():
    m = read_measurement(CASE3)
    assert [c.label for c in m.channels] == [
        "bridge_midspan_vertical_acceleration[1]",
        "bridge_midspan_lateral_acceleration[1]",
        "bearing_force[span1.fixed.x]",
    ]
    assert m.speed_km_per_h == 350.0 and np.all(m.noise_sd > 0)
    t, y = m.free_decay()
    assert t[0] >= m.exit_time_s and y.shape == (3, t.size)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"exit_s": None}, "train_exit_time_s"),
        ({"exit_s": 2.5}, "after the train left"),
        ({"var": "wheel_rail_vertical_force"}, "no channel"),
    ],
)
def test_bad_measurements_are_refused_in_one_line(tmp_path, kwargs, message):
    path = _write(tmp_path / "m.nc", **kwargs)
    with pytest.raises(InputError, match=message):
        read_measurement(path)
    r = CliRunner().invoke(main, ["identify", str(path), "-o", str(tmp_path / "out")])
    assert r.exit_code == 2 and message in r.output
    assert len(r.output.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_missing_file_is_one_line_and_exit_2(tmp_path):
    r = CliRunner().invoke(main, ["identify", str(tmp_path / "no.nc")])
    assert r.exit_code == 2 and "measurement file not found" in r.output


def test_identify_finds_the_damaged_bearing_group_and_rate(tmp_path):
    """--modal-only: z damage on the loaded side, #3 (entry end) and #5 (exit end) are
    mirror images the three channels' modes cannot tell apart (docs/identify.md); the truth
    must be in the set, and the output says which channel would split it."""
    r = CliRunner().invoke(main, ["identify", str(CASE3), "--modal-only", "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    out = json.loads((tmp_path / "identification.json").read_text())
    assert not out["intact"] and out["quasi_static"] is None
    assert 3 in out["cases"] and set(out["cases"]) <= {3, 5}
    lo, hi = out["rate_interval"]
    assert lo <= 0.8 <= hi
    assert (tmp_path / "posterior.png").stat().st_size > 10_000
    assert not (tmp_path / "quasi_static.png").exists()
    assert "not identifiable from these channels" in r.output
    # what a missing channel costs: the damaged bearing's own deformation splits #3/#5
    assert "bearing_deformation[span1.fixed.z]" in r.output


def test_the_weight_on_the_fixed_bearing_tells_the_entry_end_from_the_exit_end(tmp_path):
    """The same record with its quasi-static feature: the fixed bearing's x force under the
    train (the girder end's rotation restrained below the axis) falls to 0.85 of the intact
    bridge's with #3 at 80 % and not with #5, so the verdict is #3 alone."""
    r = CliRunner().invoke(main, ["identify", str(CASE3), "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    out = json.loads((tmp_path / "identification.json").read_text())
    assert out["cases"] == [3]
    lo, hi = out["rate_interval"]
    assert lo <= 0.8 <= hi
    assert out["quasi_static"]["channels"] == ["bearing_force[span1.fixed.x]"]
    assert out["quasi_static"]["amplitude"][0] == pytest.approx(0.85, abs=0.02)
    assert (tmp_path / "quasi_static.png").stat().st_size > 10_000
    assert "Quasi-static features" in r.output


def test_design_prints_the_map_of_a_sensor_set():
    r = CliRunner().invoke(
        main, ["identify", "--design", "--channels", "bridge_midspan_vertical_acceleration[1]"]
    )
    assert r.exit_code == 0, r.output
    assert "| #8 |" in r.output and "Families the channels see" in r.output


def test_design_refuses_an_unknown_bearing():
    r = CliRunner().invoke(main, ["identify", "--design", "--channels", "bearing_force[nope]"])
    assert r.exit_code == 2 and "bearing 'nope' unknown" in r.output


def test_a_channel_of_nan_is_not_measured_and_the_train_is_read(tmp_path):
    """Variables of one file share the bearing dim: a force at one bearing and deformations
    at others fill each other's gaps with NaN, which are not channels."""
    t = np.arange(0.0, 3.0, 1e-3)
    y = np.exp(-t) * np.sin(2 * np.pi * 5.2 * t)
    force = np.vstack([y, np.full_like(t, np.nan)])
    deform = np.vstack([np.full_like(t, np.nan), 1e-6 * y])
    ds = xr.Dataset(
        {
            "bearing_force": (("bearing", "time"), force),
            "bearing_deformation": (("bearing", "time"), deform),
        },
        coords={"time": t, "bearing": ["span1.fixed.x", "span1.fixed.z"]},
        attrs={"train_exit_time_s": 0.5, "train_n_cars": 2},
    )
    ds.to_netcdf(tmp_path / "m.nc", engine="h5netcdf")
    m = read_measurement(tmp_path / "m.nc")
    assert [c.label for c in m.channels] == [
        "bearing_force[span1.fixed.x]",
        "bearing_deformation[span1.fixed.z]",
    ]
    assert m.n_cars == 2
    ds.attrs["train_n_cars"] = 0
    ds.to_netcdf(tmp_path / "bad.nc", engine="h5netcdf")
    with pytest.raises(InputError, match="train_n_cars = 0; allowed: an integer from 1 to 64"):
        read_measurement(tmp_path / "bad.nc")


@pytest.mark.parametrize(
    ("attrs", "needle"),
    [
        ({"train_exit_time_s": -1.0}, "train_exit_time_s = -1 s is before the record begins"),
        ({"train_exit_time_s": 9.0}, "train_exit_time_s = 9 s is after the record ends (2.999"),
        ({"train_exit_time_s": np.nan}, "train_exit_time_s = nan; allowed: a finite number"),
        ({"train_speed_km_per_h": -1.0}, "train_speed_km_per_h = -1.0; allowed: a finite"),
        ({"train_speed_km_per_h": np.nan}, "train_speed_km_per_h = nan; allowed: a finite"),
        ({"train_speed_km_per_h": "fast"}, "train_speed_km_per_h = 'fast'; allowed: a finite"),
        ({"train_speed_km_per_h": 5000.0}, "= 5000.0; allowed: a finite number from 0.001 to 600"),
        ({"train_n_cars": 1_000_000}, "train_n_cars = 1000000; allowed: an integer from 1 to 64"),
        ({"train_n_cars": 2.5}, "train_n_cars = 2.5; allowed: an integer from 1 to 64"),
    ],
)
def test_a_measurements_train_attributes_are_refused_in_one_line(tmp_path, attrs, needle):
    """Issue 25 items 1, 4 and 10: bad timing, speed and train length of the measured train."""
    t = np.arange(0.0, 3.0, 1e-3)
    y = np.exp(-t) * np.sin(2 * np.pi * 5.2 * t)
    ds = xr.Dataset(
        {"bridge_midspan_vertical_acceleration": (("span", "time"), y[None])},
        coords={"time": t, "span": [1]},
        attrs={"train_exit_time_s": 0.5, **attrs},
    )
    ds.to_netcdf(tmp_path / "m.nc", engine="h5netcdf")
    with pytest.raises(InputError, match=re.escape(needle)):
        read_measurement(tmp_path / "m.nc")


def test_a_constant_channel_is_refused(tmp_path):
    t = np.arange(0.0, 3.0, 1e-3)
    ds = xr.Dataset(
        {"bridge_midspan_vertical_acceleration": (("span", "time"), np.zeros((1, t.size)))},
        coords={"time": t, "span": [1]},
        attrs={"train_exit_time_s": 0.5},
    )
    ds.to_netcdf(tmp_path / "m.nc", engine="h5netcdf")
    with pytest.raises(InputError, match=r"\[1\] is constant \(0\) over the record"):
        read_measurement(tmp_path / "m.nc")


def test_displacements_beside_accelerometers_stay_out_of_the_modal_analysis():
    from railbridge.identify.api import modal_channels

    m = read_measurement(DATA / "blind" / "m00.nc")
    kinds = {c.kind for c in m.channels}
    assert kinds == {"acceleration", "force", "displacement"}
    modal = modal_channels(m)
    assert {c.kind for c in modal.channels} == {"acceleration", "force"}
    only = m.select(tuple(c.label for c in m.channels if c.kind == "displacement"))
    assert modal_channels(only).channels  # alone, they are what there is


def test_the_pair_table_is_built_once_per_table(monkeypatch):
    """A modal table holds arrays and sparse matrices (unhashable): the pair table is kept
    by the table's identity, so --pairs builds it once."""
    from railbridge.identify import api

    built = []
    monkeypatch.setattr(api, "pair_table", lambda t: built.append(t) or object())
    monkeypatch.setattr(api, "_PAIRS", {})
    a, b = object(), object()
    first = api._pairs_of(a)
    assert api._pairs_of(a) is first and len(built) == 1
    api._pairs_of(b)
    assert len(built) == 2


@pytest.mark.slow
def test_a_measurement_without_evidence_is_not_called_intact(tmp_path):
    """Issue 25 item 1: case #3 at 80 % with its vertical accelerometer scaled by 1e30 (a unit
    or scale error) gave "Verdict: intact". Here (NumPy 2.4, SciPy 1.17) its free decay's
    modes match no mode family of the bridge, so the verdict is "no evidence" — exit 0, and
    the JSON says so too; where another LAPACK finds the modes, #3 is named. Never intact."""
    ds = xr.open_dataset(DATA / "case3_rate80.nc", engine="h5netcdf").load()
    ds["bridge_midspan_vertical_acceleration"] = ds.bridge_midspan_vertical_acceleration * 1e30
    ds.to_netcdf(tmp_path / "scaled.nc", engine="h5netcdf")
    r = CliRunner().invoke(main, ["identify", str(tmp_path / "scaled.nc"), "-o", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "Verdict: intact" not in r.stdout
    report = json.loads((tmp_path / "identification.json").read_text("utf-8"))
    assert report["intact"] is False
    if report["verdict"] == "no evidence":
        assert "**Verdict: no evidence**" in r.stdout
        assert report["p_intact"] is None and "matches a mode family" in report["no_evidence"]
    else:
        assert report["verdict"] == "damaged" and 3 in report["cases"]
