"""The bad-input and fault matrix of issue 12, as run by a user from the command line.

Every row of :data:`MATRIX` is one input or fault, the exit status and the error line it must
give. ``docs/reliability.md`` holds the same rows with the line observed;
:func:`test_reliability_doc_matches_the_matrix` fails when the two part, so the document
stays true. Every check here needs no time stepping: the refusals come before any work.
"""

from __future__ import annotations

import functools
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
from click.testing import CliRunner

from railbridge import cost
from railbridge.cli import main

DOC = Path(__file__).resolve().parents[3] / "docs" / "reliability.md"
SCENARIO = "schema_version = 1\n"


@dataclass(frozen=True)
class Row:
    """One input or fault: how to set it up, the command, what must come out."""

    id: str
    item: int | str  # issue 12 item, or "25.N": issue 25 item N
    what: str  # the input, as the doc shows it
    files: dict  # name -> TOML text (or the marks FIFO / SYMLINK:<target> / DIR / BYTES:<text>)
    args: tuple  # command line, {tmp} is the test folder
    status: int
    expect: str  # a fragment the one error line must contain


def _toml(text: str) -> str:
    return SCENARIO + text


MATRIX = [
    Row("out-is-input", 1, "`run s.toml -o s.toml`", {"s.toml": _toml("")},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/s.toml"), 2, "would overwrite the input file"),
    Row("out-is-fifo", 1, "`run -o FIFO`", {"f.nc": "FIFO"},
        ("run", "-o", "{tmp}/f.nc"), 2, "the result path is a FIFO"),
    Row("out-is-symlink", 1, "`run -o LINK` (a symbolic link to the scenario)",
        {"s.toml": _toml(""), "l.nc": "SYMLINK:s.toml"},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/l.nc"), 2, "the result path is a symbolic link"),
    Row("out-is-dir", 1, "`run -o DIR`", {"d": "DIR"},
        ("run", "-o", "{tmp}/d"), 2, "the result path is a directory"),
    Row("modes-out-is-input", 1, "`modes s.toml -o s.toml`", {"s.toml": _toml("")},
        ("modes", "{tmp}/s.toml", "-o", "{tmp}/s.toml"), 2, "would overwrite the input file"),
    Row("inf-modulus", 4, "`bridge.youngs_modulus_Pa = inf`",
        {"s.toml": _toml("[bridge]\nyoungs_modulus_Pa = inf\n")},
        ("scenario", "check", "{tmp}/s.toml"), 2,
        "bridge.youngs_modulus_Pa = inf: allowed: a finite number"),
    Row("nan-offset", 4, "`bridge.track_offset_m = nan`",
        {"s.toml": _toml("[bridge]\ntrack_offset_m = nan\n")},
        ("scenario", "check", "{tmp}/s.toml"), 2,
        "bridge.track_offset_m = nan: allowed: a finite number"),
    Row("inf-time-step", 4, "`run.time_step_s = inf`",
        {"s.toml": _toml("[run]\ntime_step_s = inf\n")},
        ("scenario", "check", "{tmp}/s.toml"), 2, "run.time_step_s = inf: allowed: a finite"),
    Row("hslm-a11", 4, "`vehicle = \"hslm_a11\"` with moving forces",
        {"s.toml": _toml('[train]\nmodel = "moving_force"\nvehicle = "hslm_a11"\n')},
        ("scenario", "check", "{tmp}/s.toml"), 2,
        "vehicle = 'hslm_a11' is not a vehicle of train.model = 'moving_force'"),
    Row("sprung-mass-full-name", 4, "`model = \"sprung_mass\"` with a full vehicle's name",
        {"s.toml": _toml('[train]\nmodel = "sprung_mass"\n')},
        ("scenario", "check", "{tmp}/s.toml"), 2, "allowed: yang_yau_1997"),
    Row("unknown-vehicle", 4, "an unknown vehicle",
        {"s.toml": _toml('[train]\nvehicle = "ice3"\n')},
        ("scenario", "check", "{tmp}/s.toml"), 2, "vehicle = 'ice3' is not a vehicle"),
    Row("dt-above-limit", 4, "Δt above the full model's limit, in `scenario check`",
        {"s.toml": _toml("[run]\ntime_step_s = 1e-3\noutput_interval_s = 1e-3\n")},
        ("scenario", "check", "{tmp}/s.toml"), 2, "is above the accuracy limit 0.000813 s"),
    Row("out-under-file", 5, "`run -o FILE/r.nc` (a parent is a file)", {"f": "BYTES:x"},
        ("run", "-o", "{tmp}/f/r.nc"), 2, "cannot write the result: a parent is a file"),
    Row("tiny-dt", 6, "`time_step_s = 1e-9`",
        {"s.toml": _toml("[run]\ntime_step_s = 1e-9\n")},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/r.nc"), 2, "would store 12.6 TiB; the limit is"),
    Row("crawl-speed", 6, "`speed_km_per_h = 1e-6`",
        {"s.toml": _toml("[train]\nspeed_km_per_h = 1e-6\n")},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/r.nc"), 2, "would store 7.21 PiB"),
    Row("max-memory", 6, "`run --max-memory 100MB` (default case, ≈ 760 MiB)", {},
        ("run", "--max-memory", "100MB", "-o", "{tmp}/r.nc"), 2, "the limit is 95.4 MiB"),
    Row("moving-force-coarse-dt", 7, "moving forces at Δt = 0.5 s",
        {"s.toml": _toml('[train]\nmodel = "moving_force"\n'
                         "[run]\ntime_step_s = 0.5\noutput_interval_s = 0.5\n")},
        ("scenario", "check", "{tmp}/s.toml"), 2, "moves the loads 48.6 m per step"),
    Row("moving-force-unresolved", 7, "moving forces, no track, Δt = 2.5 ms (deck band to f3)",
        {"s.toml": _toml('[train]\nmodel = "moving_force"\n[track]\nmodel = "none"\n'
                         "[run]\ntime_step_s = 2.5e-3\noutput_interval_s = 2.5e-3\n")},
        ("scenario", "check", "{tmp}/s.toml"), 2,
        "resolves the deck acceleration up to 46.2 Hz with fewer than 10 steps"),
    Row("empty-file", 8, "an empty scenario file", {"s.toml": ""},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/r.nc"), 2, "missing key 'schema_version'"),
    Row("no-schema-version", 8, "a scenario without `schema_version`",
        {"s.toml": "[train]\nn_cars = 1\n"},
        ("scenario", "check", "{tmp}/s.toml"), 2, "missing key 'schema_version'"),
    Row("plot-foreign-netcdf", 9, "`plot` of a NetCDF-4 file from another tool",
        {"x.nc": "NETCDF"}, ("plot", "{tmp}/x.nc", "-o", "{tmp}/p"), 2,
        "not a railbridge result file (no railbridge_version attribute"),
    Row("plot-missing-variable", 9, "`plot` of a result without `wheel_rail_lateral_force`",
        {"x.nc": "RESULT-WITHOUT:wheel_rail_lateral_force"},
        ("plot", "{tmp}/x.nc", "-o", "{tmp}/p"), 2,
        "breaks the result schema: variable 'wheel_rail_lateral_force' missing"),
    Row("plot-text-file", 9, "`plot` of a text file", {"x.nc": "BYTES:hello"},
        ("plot", "{tmp}/x.nc", "-o", "{tmp}/p"), 2, "not a railbridge result file"),
    Row("usage-error", 10, "an unknown option (click's own usage error)", {},
        ("run", "--bogus"), 2, "railbridge run: No such option '--bogus'"),
    Row("unknown-command", 10, "an unknown command", {}, ("nosuch",), 2,
        "railbridge: No such command 'nosuch'"),
    Row("huge-grid", 10, "`study spd --rates` with 10⁶ cases, `--dry-run`", {},
        ("study", "spd", "--cases", "1,2,3,4,5,6,7,8", "--rates", "RATES", "--dry-run",
         "-o", "{tmp}/st"), 2, "the study has 1,000,000 cases"),
    Row("unreachable-scheduler", 10, "`study spd --scheduler` that is not there", {},
        ("study", "spd", "--cases", "3", "--rates", "0", "--scheduler", "tcp://127.0.0.1:9",
         "-o", "{tmp}/st"), 2, "--scheduler tcp://127.0.0.1:9: cannot connect"),
    # issue 25: every command compares its outputs with all its inputs
    Row("out-is-vehicle-file", "25.2", "`run s.toml -o v.toml`, v.toml the scenario's vehicle",
        {"s.toml": _toml('[train]\nvehicle = "v.toml"\n'), "v.toml": "VEHICLE:seed_crh380b"},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/v.toml"), 2,
        "would overwrite the input file"),
    Row("out-is-profile", "25.2", "`run s.toml -o p.csv`, p.csv the scenario's profile",
        {"s.toml": _toml('[irregularity]\nspectrum = "file"\nfile = "p.csv"\n'),
         "p.csv": "PROFILE"},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/p.csv"), 2, "would overwrite the input file"),
    Row("assess-report-is-input", "25.2", "`assess d/report.html -o d` (the scenario's name is "
        "the report's)", {"d/report.html": _toml("")},
        ("assess", "{tmp}/d/report.html", "-o", "{tmp}/d", "-q"), 2,
        "the output would overwrite the input file"),
    Row("identify-report-is-input", "25.2", "`identify d/identification.json -o d`",
        {"d/identification.json": "MEAS:{}"},
        ("identify", "{tmp}/d/identification.json", "-o", "{tmp}/d"), 2,
        "the output would overwrite the input file"),
    Row("from-empty-scenario", "25.3", "`run --from r.nc`, r.nc's stored scenario empty",
        {"x.nc": "RESULT-SCENARIO:"}, ("run", "--from", "{tmp}/x.nc", "-o", "{tmp}/r.nc"), 2,
        "its stored scenario is empty"),
    Row("scenario-from-empty", "25.3", "`scenario from r.nc`, its stored scenario empty",
        {"x.nc": "RESULT-SCENARIO:"}, ("scenario", "from", "{tmp}/x.nc"), 2,
        "its stored scenario is empty"),
    Row("identify-exit-before", "25.1", "`identify`, `train_exit_time_s = -1`",
        {"m.nc": 'MEAS:{"train_exit_time_s": -1.0}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_exit_time_s = -1 s is before the record begins"),
    Row("identify-exit-after", "25.10", "`identify`, `train_exit_time_s` after the record",
        {"m.nc": 'MEAS:{"train_exit_time_s": 9.0}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_exit_time_s = 9 s is after the record ends"),
    Row("identify-exit-nan", "25.4", "`identify`, `train_exit_time_s = NaN`",
        {"m.nc": 'MEAS:{"train_exit_time_s": NaN}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_exit_time_s = nan; allowed: a finite number"),
    Row("identify-speed-negative", "25.4", "`identify`, `train_speed_km_per_h = -1`",
        {"m.nc": 'MEAS:{"train_speed_km_per_h": -1.0}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_speed_km_per_h = -1.0; allowed: a finite number from 0.001 to 600 km/h"),
    Row("identify-speed-text", "25.4", "`identify`, `train_speed_km_per_h = \"fast\"`",
        {"m.nc": 'MEAS:{"train_speed_km_per_h": "fast"}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_speed_km_per_h = 'fast'; allowed: a finite number"),
    Row("identify-speed-5000", "25.4", "`identify`, `train_speed_km_per_h = 5000`",
        {"m.nc": 'MEAS:{"train_speed_km_per_h": 5000.0}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_speed_km_per_h = 5000.0; allowed: a finite number from 0.001 to 600 km/h"),
    Row("identify-cars-million", "25.4", "`identify`, `train_n_cars = 1e6`",
        {"m.nc": 'MEAS:{"train_n_cars": 1000000}'}, ("identify", "{tmp}/m.nc"), 2,
        "train_n_cars = 1000000; allowed: an integer from 1 to 64"),
    Row("identify-zero-channel", "25.4", "`identify`, a channel of zeros",
        {"m.nc": "MEAS-ZERO:bridge_midspan_vertical_acceleration"},
        ("identify", "{tmp}/m.nc"), 2,
        "bridge_midspan_vertical_acceleration[1] is constant (0) over the record"),
    Row("assess-unknown-train", "25.6", "`assess --trains hslm_a99`", {},
        ("assess", "--trains", "hslm_a99", "-o", "{tmp}/d", "-q"), 2,
        "--trains hslm_a99: no such train; allowed: seed_crh380b"),
    Row("profile-of-nuls", "25.7", "a profile file of NUL bytes",
        {"s.toml": _toml('[irregularity]\nspectrum = "file"\nfile = "p.csv"\n'),
         "p.csv": "BYTES:" + "\x00" * 65536},
        ("scenario", "check", "{tmp}/s.toml"), 2, "the first line is not a profile header"),
    Row("profile-100-m", "25.8", "a profile of 100 m amplitude",
        {"s.toml": _toml('[irregularity]\nspectrum = "file"\nfile = "p.csv"\n'),
         "p.csv": "PROFILE:100"},
        ("scenario", "check", "{tmp}/s.toml"), 2, "row 1402, vertical_left_m = 100 m; allowed:"),
    Row("scenario-with-bom", "25.9", "a scenario with a UTF-8 byte-order mark and a bad key",
        {"s.toml": "BYTES:\ufeffschema_version = 1\n[train]\nsped = 1\n"},
        ("scenario", "check", "{tmp}/s.toml"), 2, "unknown key 'train.sped'"),
    Row("train-on-missing-track", "28.1", "a `[[trains]]` entry on track 2 of a single-track deck",
        {"s.toml": _toml('[[trains]]\ntrack = 2\ndirection = "-x"\n')},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/o.nc"), 2, "a [second_track] table adds track 2"),
    Row("trains-overlap", "28.2", "two trains on one track, overlapping at the start",
        {"s.toml": _toml('[[trains]]\ntrack = 1\ndirection = "+x"\nstart_m = -30.0\n')},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/o.nc"), 2, "overlap at t = 0"),
    Row("meeting-off-the-bridge", "28.3", "`meet_at_m` beyond the bridge's end",
        {"s.toml": _toml('[second_track]\noffset_m = -2.5\n[[trains]]\ntrack = 2\n'
                         'direction = "-x"\nmeet_at_m = 50.0\n')},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/o.nc"), 2, "meet_at_m = 50 is off the bridge"),
    Row("follower-catches-up", "28.4", "a fast train behind a slow one on one track",
        {"s.toml": _toml('[train]\nn_cars = 1\nspeed_km_per_h = 60.0\n[[trains]]\ntrack = 1\n'
                         'direction = "+x"\nn_cars = 1\nspeed_km_per_h = 350.0\n'
                         'start_m = -300.0\n')},
        ("run", "{tmp}/s.toml", "-o", "{tmp}/o.nc"), 2, "catches up with the one ahead"),
    Row("identify-design-and-measurement", "25.11", "`identify MEAS.nc --design`",
        {"m.nc": "MEAS:{}"}, ("identify", "{tmp}/m.nc", "--design"), 2,
        "give MEASUREMENT or --design, not both"),
]  # fmt: skip

_RATES = ",".join(f"{r / 125000:.7f}" for r in range(125000))  # 8 x 125,000 = 10**6 cases


@functools.cache
def _tiny_result():
    from railbridge.params import scenario_from_dict
    from railbridge.solver.run import run_scenario

    return run_scenario(
        scenario_from_dict(
            {
                "train": {"model": "moving_force", "vehicle": "hslm_a1"},
                "track": {"model": "none"},
                "irregularity": {"spectrum": "none"},
                "run": {"time_step_s": 2e-3, "output_interval_s": 2e-3},
            }
        )
    )


_MEASUREMENT = Path(__file__).resolve().parents[2] / "data" / "identify" / "case3_rate80.nc"


def _measurement(path: Path, attrs: dict, zero: str | None = None) -> None:
    """The committed measurement of case #3 at 80 %, with ``attrs`` set and ``zero`` zeroed."""
    import xarray as xr

    ds = xr.open_dataset(_MEASUREMENT, engine="h5netcdf").load()
    ds.attrs.update(attrs)
    if zero is not None:
        ds[zero] = ds[zero] * 0.0
    ds.to_netcdf(path, engine="h5netcdf")


def _make(tmp: Path, files: dict) -> None:
    for name, text in files.items():
        path = tmp / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if text == "FIFO":
            os.mkfifo(path)
        elif text == "DIR":
            path.mkdir()
        elif text.startswith("SYMLINK:"):
            path.symlink_to(tmp / text.removeprefix("SYMLINK:"))
        elif text.startswith("BYTES:"):
            path.write_bytes(text.removeprefix("BYTES:").encode())
        elif text.startswith("RESULT-WITHOUT:"):
            _tiny_result().drop_vars(text.removeprefix("RESULT-WITHOUT:")).to_netcdf(
                path, engine="h5netcdf"
            )
        elif text.startswith("RESULT-SCENARIO:"):
            ds = _tiny_result().copy()
            ds.attrs["scenario"] = text.removeprefix("RESULT-SCENARIO:")
            ds.to_netcdf(path, engine="h5netcdf")
        elif text.startswith("VEHICLE:"):
            from railbridge.vehicle.catalog import vehicle_show_text

            path.write_text(vehicle_show_text(text.removeprefix("VEHICLE:")))
        elif text.startswith("PROFILE"):  # 700 m of rails, 0.25 m apart (the default's path)
            z = float(text.partition(":")[2] or 0.0)  # one row at this height
            rows = [f"{-300 + 0.25 * i:.2f},{z if i == 1400 else 0.0},0.0" for i in range(2801)]
            path.write_text("x_m,vertical_left_m,vertical_right_m\n" + "\n".join(rows) + "\n")
        elif text.startswith("MEAS:"):
            _measurement(path, json.loads(text.removeprefix("MEAS:")))
        elif text.startswith("MEAS-ZERO:"):
            _measurement(path, {}, zero=text.removeprefix("MEAS-ZERO:"))
        elif text == "NETCDF":
            import xarray as xr

            xr.Dataset({"x": ("t", [1.0, 2.0])}).to_netcdf(path, engine="h5netcdf")
        else:
            path.write_text(text)


def _snapshot(tmp: Path) -> dict:
    """Every path under ``tmp`` with its kind and, for files, content."""
    out = {}
    for path in sorted(tmp.rglob("*")):
        st = path.lstat()
        out[str(path)] = (st.st_mode, path.read_bytes() if path.is_file() and not
                          path.is_symlink() else None)  # fmt: skip
    return out


def run_row(row: Row, tmp: Path) -> tuple[int, str, dict, dict]:
    """Set up ``row`` in ``tmp``, run it; (status, error line, files before, files after)."""
    _make(tmp, row.files)
    before = _snapshot(tmp)
    args = [a.replace("{tmp}", str(tmp)).replace("RATES", _RATES) for a in row.args]
    result = CliRunner().invoke(main, args, catch_exceptions=False)
    lines = [line for line in result.stderr.splitlines() if line.startswith("railbridge:")]
    return result.exit_code, (lines[0] if lines else ""), before, _snapshot(tmp)


@pytest.fixture(autouse=True)
def _sixteen_gib_machine(monkeypatch):
    """The memory limit as on a 16 GiB machine (the matrix's numbers do not hang on the host)."""
    monkeypatch.setattr(cost, "physical_memory_bytes", lambda: 16 * 2**30)


def _doc_rows() -> dict[str, list[str]]:
    rows = {}
    for line in DOC.read_text("utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 6 and re.fullmatch(r"`[a-z0-9-]+`", cells[0]):
            rows[cells[0].strip("`")] = cells
    return rows


def _shown(line: str, tmp: Path) -> str:
    return line.replace(str(tmp), "TMP").replace("|", "\\|")


@pytest.mark.parametrize("row", MATRIX, ids=[r.id for r in MATRIX])
def test_bad_input_gives_one_line_writes_nothing_and_is_in_the_doc(row, tmp_path):
    """Exit status, the one error line, nothing written, and the doc's row says the same."""
    status, line, before, after = run_row(row, tmp_path)
    assert status == row.status, line
    assert line.startswith("railbridge: error: ") and row.expect in line, line
    if row.id == "unreachable-scheduler":
        assert not (tmp_path / "st").exists()  # no empty study folder is left
    assert after == before  # nothing written, nothing replaced, no temporary file left
    cells = _doc_rows().get(row.id)
    assert cells is not None, f"docs/reliability.md has no row `{row.id}`"
    assert cells[1] == str(row.item) and cells[3] == str(row.status), row.id
    assert cells[4] == f"`{row.expect}`", (row.id, cells[4])
    # the doc's observed line is this run's (python docs/reliability/make_table.py remakes it)
    assert cells[5] == f"`{_shown(line, tmp_path)}`", (row.id, _shown(line, tmp_path))


def test_reliability_doc_has_no_row_the_matrix_lacks():
    assert set(_doc_rows()) == {r.id for r in MATRIX}


def test_run_refuses_a_too_large_time_step_before_any_build(tmp_path, monkeypatch):
    """Issue 12 item 4: the Δt limit is checked before the structure is built (it used to
    come after 8 s of set-up). A build would raise here, so exit 2 proves none happened."""

    def no_build(*args, **kwargs):
        raise AssertionError("the structure was built before the time-step check")

    monkeypatch.setattr("railbridge.solver.run.build_structure", no_build)
    path = tmp_path / "s.toml"
    path.write_text(_toml("[run]\ntime_step_s = 1e-3\noutput_interval_s = 1e-3\n"))
    result = CliRunner().invoke(main, ["run", str(path), "-o", str(tmp_path / "r.nc")])
    assert result.exit_code == 2 and "accuracy limit" in result.stderr


@pytest.mark.slow
def test_ctrl_c_exits_130_and_leaves_no_temporary_file(tmp_path):
    """Issue 12 item 10: Ctrl-C (SIGINT) and SIGTERM stop a run with status 130, cleaned up."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        out = tmp_path / f"r{sig}.nc"
        proc = subprocess.Popen(
            [sys.executable, "-m", "railbridge.cli", "run", "-o", str(out), "--quiet"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            cwd=tmp_path,
        )
        # wait until the run has opened its temporary result file, then interrupt it
        deadline = time.monotonic() + 120
        while not list(tmp_path.glob(f".{out.stem}.rbtmp-*")) and time.monotonic() < deadline:
            time.sleep(0.2)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
        assert proc.returncode == 130, err
        assert "railbridge: interrupted" in err
        assert not out.exists() and not list(tmp_path.glob(".*rbtmp*"))


def test_a_signal_while_the_command_line_is_still_importing_exits_130(tmp_path):
    """Issue 25 item 5: SIGINT or SIGTERM in the first moments of ``railbridge run`` (the
    imports) gave a KeyboardInterrupt traceback and death by signal, or status 143. The
    console script's entry installs its handlers before any heavy import."""
    script = "from railbridge.entry import main; main()"
    for sig in (signal.SIGINT, signal.SIGTERM):
        proc = subprocess.Popen(
            [sys.executable, "-c", script, "run", "-o", str(tmp_path / "r.nc"), "--quiet"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            cwd=tmp_path,
        )
        time.sleep(0.3)  # the imports of the command line take seconds: still importing
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 130, err
        assert err.strip().splitlines()[-1] == "railbridge: interrupted", err
        assert "Traceback" not in err and not list(tmp_path.iterdir())


def test_a_dead_writers_temporary_file_is_removed_by_the_next_write(tmp_path):
    """Issue 12 item 2: a killed write leaves ``.<stem>.rbtmp-<host>-<pid>-…``; it goes."""
    from railbridge.outputs import _host, atomic_path

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()  # fmt: skip
    stale = tmp_path / f".r.rbtmp-{_host()}-{dead}-abc.nc"
    stale.write_bytes(b"")
    alive = tmp_path / f".r.rbtmp-{_host()}-{os.getpid()}-def.nc"  # this process: kept
    alive.write_bytes(b"")
    with atomic_path(tmp_path / "r.nc") as tmp:
        tmp.write_bytes(b"data")
    assert not stale.exists() and alive.exists()
    assert (tmp_path / "r.nc").read_bytes() == b"data"


def test_output_in_a_read_only_folder_is_refused_before_the_run(tmp_path):
    """Issue 12 item 5 (root may write anywhere, so this one runs only as another user)."""
    if os.geteuid() == 0:
        pytest.skip("root writes into read-only folders")
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    result = CliRunner().invoke(main, ["run", "-o", str(folder / "r.nc")])
    assert result.exit_code == 2 and "cannot create the output file" in result.stderr


def test_finite_check_covers_nan_that_compares_false():
    """``nan`` passes ``x > 0`` checks by comparing false to everything: refused anyway."""
    from railbridge.errors import InputError
    from railbridge.params import scenario_from_dict

    with pytest.raises(InputError, match="finite"):
        scenario_from_dict({"bridge": {"damping_ratio": math.nan}})
