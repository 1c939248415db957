"""``railbridge study``: bad input exits 2 with one line and writes nothing; dry runs."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from railbridge.cli import main


def _run(args):
    return CliRunner().invoke(main, args, catch_exceptions=False)


def _one_error_line(result):
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, lines
    return lines[0]


def test_unknown_path_in_sweep_file_exits_2_naming_file_and_allowed_keys(tmp_path):
    sweep = tmp_path / "sweep.toml"
    sweep.write_text(
        "schema_version = 1\nmode = 'grid'\n[parameters]\n'train.sped_km_per_h' = [300]\n"
    )
    out = tmp_path / "out"
    result = _run(["study", str(sweep), "-o", str(out)])
    assert result.exit_code == 2
    line = _one_error_line(result)
    assert line.startswith(f"railbridge: error: {sweep}: unknown key 'train.sped_km_per_h'")
    assert "speed_km_per_h" in line
    assert not out.exists()


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["study", "spd", "--set", "train.n_carz=1"], "unknown key 'train.n_carz'"),
        (["study", "spd", "--set", "train.n_cars"], "allowed: KEY=VALUE"),
        (["study", "spd", "--cases", "0,3"], "allowed: integers 1..8"),
        (["study", "spd", "--rates", "0,1.2"], "allowed: 0 <= rate < 1"),
        (["study", "mpd", "--cases", "2"], "two or more"),
        (["study", "spd", "--base", "nope.toml"], "nope.toml: scenario file not found"),
        (["study", "missing.toml"], "missing.toml: sweep file not found"),
        (["study", "spd", "--set", "train.n_cars=0"], "train.n_cars = 0: allowed"),
        (["study", "spd", "--no-dask", "--scheduler", "tcp://x:1"], "exclude each other"),
    ],
)
def test_bad_options_exit_2_with_one_line(tmp_path, monkeypatch, args, needle):
    monkeypatch.chdir(tmp_path)
    result = _run(args)
    assert result.exit_code == 2
    assert needle in _one_error_line(result)
    assert list(tmp_path.iterdir()) == []


def test_dry_run_lists_cases_and_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = _run(["study", "spd", "--dry-run", "--set", "train.n_cars=1"])
    assert result.exit_code == 0
    lines = result.stdout.splitlines()
    assert len(lines) == 40 and all("todo" in line for line in lines)
    assert "40 cases, 33 unique runs" in result.stderr
    mpd = _run(["study", "mpd", "--cases", "2,7", "--rates", "0,0.5", "--dry-run"])
    assert mpd.exit_code == 0 and len(mpd.stdout.splitlines()) == 4
    assert list(tmp_path.iterdir()) == []


def test_sweep_subcommand_and_bare_file_are_the_same(tmp_path):
    sweep = tmp_path / "s.toml"
    sweep.write_text("schema_version = 1\n[[axis]]\n'train.speed_km_per_h' = [300, 320]\n")
    a = _run(["study", str(sweep), "--dry-run"])
    b = _run(["study", "sweep", str(sweep), "--dry-run"])
    assert a.exit_code == b.exit_code == 0 and a.stdout == b.stdout
    assert "train_speed_km_per_h=300" in a.stdout


def test_dry_run_marks_cases_found_in_a_shared_case_folder(tmp_path, monkeypatch, stamp):

    from railbridge.study import plan_study, spd_spec
    from railbridge.study.execute import case_path

    monkeypatch.chdir(tmp_path)
    shared = tmp_path / "shared"
    shared.mkdir()
    intact = plan_study(spd_spec(cases=(2,), rates=(0.0,))).unique_hashes[0]
    stamp(case_path(shared, intact), intact)
    result = _run(
        ["study", "mpd", "--cases", "2,3", "--rates", "0,0.5", "--dry-run", "--cases-dir", "shared"]
    )
    assert result.exit_code == 0
    assert "case files in shared" in result.stderr
    status = [line.split()[2] for line in result.stdout.splitlines()]
    assert status == ["done", "todo", "todo", "todo"]  # (0, 0) is the intact case
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared"]
