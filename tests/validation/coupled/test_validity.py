"""Where a run leaves the model's validity, it says so (issue 25 item 8)."""

from __future__ import annotations

from click.testing import CliRunner

from railbridge.cli import main
from railbridge.results import OVERLOAD_WARNING

ONE_CAR = """schema_version = 1
[train]
n_cars = 1
[track]
model = "none"
[irregularity]
spectrum = "none"
[run]
lead_in_length_m = 2.0
run_out_time_s = 0.0
"""
# a 20 mm deep, 0.5 m long dip at 350 km/h: an impact far beyond any design load case
DIP = ONE_CAR.replace(
    "[run]",
    '[[irregularity.defect]]\nkind = "dip"\nwavelength_m = 0.5\ndepth_m = 0.02\n'
    "position_m = 10.0\n[run]",
)


def _run(tmp_path, text):
    (tmp_path / "s.toml").write_text(text)
    out = tmp_path / "r.nc"
    r = CliRunner().invoke(main, ["run", str(tmp_path / "s.toml"), "-o", str(out), "--quiet"])
    assert r.exit_code == 0, r.output
    return r


def test_a_violent_impact_is_flagged_in_the_result_and_on_the_terminal(tmp_path):
    import xarray as xr

    r = _run(tmp_path, DIP)
    with xr.open_dataset(tmp_path / "r.nc", engine="h5netcdf") as ds:
        stored = ds.attrs["validity_warnings"].split("\n")
        ratio = float((ds.wheel_rail_vertical_force / ds.static_wheel_load).max())
    assert ratio > OVERLOAD_WARNING  # the case is what it claims: a real overload
    assert any("times its static load" in w for w in stored)
    assert any("in flight for" in w for w in stored)
    warned = [line for line in r.stderr.splitlines() if line.startswith("warning: ")]
    assert [w.removeprefix("warning: ") for w in warned] == stored


def test_a_smooth_passage_has_no_warning(tmp_path):
    r = _run(tmp_path, ONE_CAR)
    assert "warning:" not in r.stderr
