"""Command line: exit statuses, one-line errors, and the bearing commands' outputs."""

from __future__ import annotations

import subprocess
import sys

import pytest
from click.testing import CliRunner

from railbridge.cli import main


def _run(args):
    return CliRunner().invoke(main, args, catch_exceptions=False)


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("[train]\nsped_km_per_h = 300\n", "unknown key 'train.sped_km_per_h'"),
        ("[bearings]\nvertical_stiffness_N_per_m = -1.0\n", "bearings.vertical_stiffness_N_per_m"),
        ("[[damage]]\ncase = 3\nrate = 1.0\n", "damage[1].rate"),
    ],
)
def test_bad_scenario_exits_2_with_one_line(tmp_path, text, needle):
    path = tmp_path / "bad.toml"
    path.write_text("schema_version = 1\n" + text)
    out = tmp_path / "r.nc"
    result = _run(["run", str(path), "-o", str(out)])
    assert result.exit_code == 2
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1
    assert needle in lines[0] and str(path) in lines[0]
    assert not out.exists()


def test_console_script_exit_status(tmp_path):
    """The installed entry point really returns status 2 (not just the click runner)."""
    path = tmp_path / "bad.toml"
    path.write_text("schema_version = 1\n[train]\nsped_km_per_h = 300\n")
    proc = subprocess.run(
        [sys.executable, "-m", "railbridge.cli", "run", str(path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert proc.returncode == 2
    assert "unknown key" in proc.stderr


def test_scenario_default_prints_valid_toml(tmp_path):
    result = _run(["scenario", "default"])
    assert result.exit_code == 0
    path = tmp_path / "default.toml"
    path.write_text(result.stdout)
    check = _run(["scenario", "check", str(path)])
    assert check.exit_code == 0
    assert "speed_km_per_h = 350.0" in check.stdout


def test_scenario_default_double_track_is_a_meeting_on_two_tracks(tmp_path):
    """``--double-track``: the default plus track 2 at -2.5 m and a train on it meeting train
    1 at mid-span; it passes every check, alone and with ``--track ballasted``."""
    from railbridge.params import load_scenario
    from railbridge.solver.setup import resolve

    for extra in ([], ["--track", "ballasted"]):
        result = _run(["scenario", "default", "--double-track", *extra])
        assert result.exit_code == 0
        path = tmp_path / "double.toml"
        path.write_text(result.stdout)
        assert _run(["scenario", "check", str(path)]).exit_code == 0
        sc = load_scenario(path)
        assert sc.track_offsets_m == (2.5, -2.5)
        (other,) = sc.trains
        assert (other.track, other.direction.value, other.meet_at_m) == (2, "-x", 16.3)
        first, second = resolve(sc).passages
        t_meet = (16.3 - first.start_m) / first.speed_m_per_s
        assert float(second.leading_axle_m(t_meet)) == pytest.approx(16.3, abs=1e-9)


TINY_TOML = """
schema_version = 1
[train]
n_cars = 1
[track]
model = "none"
[bearings]
law = "linear"
vertical_stiffness_N_per_m = 1e13
lateral_stiffness_N_per_m = 1e13
longitudinal_stiffness_N_per_m = 1e13
[irregularity]
spectrum = "none"
[run]
lead_in_length_m = 2.0
run_out_time_s = 0.0
"""


@pytest.mark.slow
def test_run_and_plot_a_tiny_scenario(tmp_path):
    path = tmp_path / "tiny.toml"
    path.write_text(TINY_TOML)
    out = tmp_path / "r.nc"
    result = _run(["run", str(path), "-o", str(out), "--quiet"])
    assert result.exit_code == 0, result.output
    assert "derailment factor" in result.stdout and out.stat().st_size > 0
    figs = tmp_path / "figs"
    plotted = _run(["plot", str(out), "-o", str(figs)])
    assert plotted.exit_code == 0, plotted.output
    assert {p.name for p in figs.iterdir()} >= {"midspan_time.png", "wheel_rail_forces.png"}


def test_run_refuses_a_too_large_time_step(tmp_path):
    path = tmp_path / "dt.toml"
    path.write_text(TINY_TOML + "time_step_s = 0.005\noutput_interval_s = 0.005\n")
    out = tmp_path / "r.nc"
    result = _run(["run", str(path), "-o", str(out)])
    assert result.exit_code == 2
    assert "time_step_s" in result.stderr and not out.exists()


def test_negative_speed_is_refused(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text("schema_version = 1\n[train]\nspeed_km_per_h = -10.0\n")
    result = _run(["run", str(path)])
    assert result.exit_code == 2 and "train.speed_km_per_h" in result.stderr


def test_bad_option_value_exits_2(tmp_path):
    result = _run(["bearing", "impact", "--damage-rates", "0,1.2", "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert "--damage-rates" in result.stderr and "0 <= rate < 1" in result.stderr
    assert not list(tmp_path.iterdir())


def test_bearing_loop_writes_figures_and_csv(tmp_path):
    result = _run(["bearing", "loop", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for name in (
        "bearing_loops.png",
        "bearing_force_vs_displacement.png",
        "bearing_loops_summary.csv",
        "bearing_loops.csv",
    ):
        assert (tmp_path / name).stat().st_size > 0
    assert "loop_area_J" in result.stdout


def test_bearing_impact_writes_figures_and_csv(tmp_path):
    result = _run(["bearing", "impact", "--damage-rates", "0,0.8", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for name in ("bearing_impact.png", "bearing_impact_summary.csv", "bearing_impact_history.csv"):
        assert (tmp_path / name).stat().st_size > 0
    assert "simulated_log_decrement" in result.stdout


def test_bearing_compare_writes_figures_and_csv(tmp_path):
    result = _run(
        ["bearing", "compare", "--n-periods", "0.5", "--damage-rates", "0,0.4", "-o", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    for name in (
        "bearing_compare_time.png",
        "bearing_compare_spectra.png",
        "bearing_compare_peaks.png",
        "bearing_compare_peaks.csv",
        "bearing_compare_time.csv",
        "bearing_compare_spectra.csv",
    ):
        assert (tmp_path / name).stat().st_size > 0
    assert "displacement_B_ratio" in result.stdout


def test_vehicle_modes_lists_carbody_modes(tmp_path):
    out = tmp_path / "modes.nc"
    result = _run(["vehicle", "modes", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "carbody bounce" in result.stdout and "carbody pitch" in result.stdout
    assert out.stat().st_size > 0
    bad = _run(["vehicle", "modes", "--vehicle", "nope"])
    assert bad.exit_code == 2 and "allowed" in bad.stderr


def test_modes_command_lists_and_writes(tmp_path):
    out = tmp_path / "modes.nc"
    result = _run(["modes", "-n", "6", "-o", str(out)])
    assert result.exit_code == 0, result.output
    assert "girder vertical bending" in result.stdout
    assert out.stat().st_size > 0


def test_the_lazy_commands_help_is_their_own():
    """``railbridge --help`` lists every command without importing it (issue 25 item 13,
    issue 26: every command lives in its package's cli.py); the one-line help it shows is
    each command's own."""
    import click

    from railbridge.cli import COMMANDS

    ctx = click.Context(main)
    assert set(main.list_commands(ctx)) == set(COMMANDS)
    for name, (module, _, shown) in COMMANDS.items():
        assert module.endswith(".cli") and module != "railbridge.cli", name
        assert main.get_command(ctx, name).get_short_help_str(200) == shown, name


def test_the_bearing_options_are_their_setup_fields():
    """One factory makes the three studies' commands: an option per setup field, then the
    study's own options, then the output folder."""
    import dataclasses

    import click

    from railbridge.bearing.studies.compare import CompareSetup
    from railbridge.bearing.studies.impact import ImpactSetup
    from railbridge.bearing.studies.loop import LoopSetup

    group = main.get_command(click.Context(main), "bearing")
    for name, setup, extra in (
        ("loop", LoopSetup, []),
        ("impact", ImpactSetup, []),
        ("compare", CompareSetup, ["plot_damage_rate"]),
    ):
        cmd = group.get_command(click.Context(group), name)
        fields = [f.name for f in dataclasses.fields(setup)]
        assert [p.name for p in cmd.params] == [*fields, *extra, "out_dir"], name


def test_help_starts_without_the_heavy_libraries():
    """The top-level help imports no package of railbridge (every command is imported when
    it runs) and neither SciPy's signal module, xarray nor numba."""
    import subprocess
    import sys

    code = (
        "import sys; from railbridge.cli import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "heavy = [m for m in ('scipy.signal', 'xarray', 'numba') if m in sys.modules]\n"
        "heavy += [m for m, mod in list(sys.modules.items())"
        " if m.startswith('railbridge.') and hasattr(mod, '__path__')]\n"
        "print('HEAVY', heavy)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "HEAVY []" in out.stdout, out.stdout[-300:]
