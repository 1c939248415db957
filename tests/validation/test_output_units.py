"""Every file a command writes names the units and meaning of everything in it (issue 29,
item 3): each variable and coordinate of every NetCDF file carries ``units`` and
``long_name`` (CF conventions), and every field of identification.json is described in its
``variables`` entry. The commands run on cheap cases, through the command line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import xarray as xr
from click.testing import CliRunner

from railbridge.cli import main

DATA = Path(__file__).resolve().parents[1] / "data" / "identify"
CHEAP = (
    'schema_version = 1\n[train]\nmodel = "moving_force"\nn_cars = 1\n[track]\nmodel = "none"\n'
    '[irregularity]\nspectrum = "none"\n[run]\ntime_step_s = 2e-3\noutput_interval_s = 2e-3\n'
    "run_out_time_s = 0.0\n"
)


def _cli(*args: str) -> None:
    result = CliRunner().invoke(main, list(args))
    assert result.exit_code == 0, result.output


def _missing(ds: xr.Dataset) -> list[str]:
    return [
        f"{name}: {attr}"
        for name in ds.variables
        for attr in ("units", "long_name")
        if attr not in ds[name].attrs
    ]


def _json_fields(doc, prefix: str = "") -> set[str]:
    """Every field path of a JSON document: ``a.b`` for field b of table a, or of the
    records of list a (the form of ``variables``)."""
    out = set()
    for key, value in doc.items():
        path = f"{prefix}{key}"
        out.add(path)
        if key == "variables" and not prefix:
            continue
        records = value if isinstance(value, list) else [value]
        for rec in records:
            if isinstance(rec, dict) and path not in ("case_probability",):
                out |= _json_fields(rec, f"{path}.")
    return out


@pytest.fixture(scope="module")
def written(tmp_path_factory) -> Path:
    """A folder of everything the commands below wrote."""
    tmp = tmp_path_factory.mktemp("outputs")
    scenario = tmp / "s.toml"
    scenario.write_text(CHEAP)
    meeting = tmp / "meeting.toml"
    meeting.write_text(
        CHEAP + '[second_track]\noffset_m = -2.5\n[[trains]]\ntrack = 2\ndirection = "-x"\n'
    )
    _cli("run", str(scenario), "-o", str(tmp / "run.nc"), "--quiet")
    _cli("run", str(meeting), "-o", str(tmp / "meeting.nc"), "--quiet")
    _cli("modes", str(scenario), "-o", str(tmp / "modes.nc"))
    _cli("vehicle", "modes", "seed_crh380b", "-o", str(tmp / "vehicle_modes.nc"))
    damaged = tmp / "damaged.toml"
    damaged.write_text(CHEAP + "[[damage]]\ncase = 3\nrate = 0.4\n")
    _cli(
        "assess", str(damaged), "--trains", "hslm_a1", "--min-speed-km-per-h", "300",
        "--line-speed-km-per-h", "260", "--compare-intact", "-o", str(tmp / "assess"), "-q",
    )  # fmt: skip
    sweep = tmp / "sweep.toml"
    sweep.write_text(
        f'schema_version = 1\nbase = "{scenario}"\n[parameters]\n'
        '"damage.case3.rate" = [0.0, 0.8]\n"run.seed" = [1, 2]\n'
    )
    _cli("study", "sweep", str(sweep), "-o", str(tmp / "study"), "--no-dask", "-q")
    _cli("identify", str(DATA / "case3_rate80.nc"), "--modal-only", "-o", str(tmp / "identify"))
    return tmp


def test_every_netcdf_file_has_units_and_long_names(written):
    files = sorted(written.rglob("*.nc"))
    names = {p.name for p in files}
    # the commands' own files are all there: run, modes, assessment, study and statistics
    assert {"run.nc", "meeting.nc", "modes.nc", "vehicle_modes.nc", "assessment.nc"} <= names
    assert {"study.nc", "statistics.nc"} <= names
    problems = {}
    for path in files:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            if missing := _missing(ds):
                problems[str(path.relative_to(written))] = missing
    assert not problems, problems


def test_every_identification_field_is_described(written):
    doc = json.loads((written / "identify" / "identification.json").read_text("utf-8"))
    described = set(doc["variables"])
    assert _json_fields(doc) <= described, _json_fields(doc) - described
    for path, attrs in doc["variables"].items():
        assert attrs["units"] and attrs["long_name"], path
