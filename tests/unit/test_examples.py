"""Every file under examples/ is accepted by the command a newcomer would give it."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from railbridge.cli import main

TESTS = Path(__file__).resolve().parents[1]
EXAMPLES = TESTS.parent / "examples"
SCENARIOS = ["assess_damaged.toml", "beam_with_a_vehicle_file.toml", "dipped_joint.toml",
             "formation.toml", "double_track_meeting.toml"]  # fmt: skip
VEHICLES = ["my_crh380b.toml", "power_car.toml", "single_axle.toml", "sprung_mass.toml",
            "twelve_axles.toml"]  # fmt: skip


def test_the_lists_name_every_example():
    assert sorted(p.name for p in EXAMPLES.glob("*.toml")) == sorted(SCENARIOS)
    assert sorted(p.name for p in (EXAMPLES / "vehicles").glob("*.toml")) == sorted(VEHICLES)


@pytest.mark.parametrize("name", SCENARIOS)
def test_an_example_scenario_passes_every_check_before_a_run(name):
    r = CliRunner().invoke(main, ["scenario", "check", str(EXAMPLES / name)])
    assert r.exit_code == 0, r.output
    assert r.stderr.strip().endswith("(estimate)") and ": ok: " in r.stderr


@pytest.mark.parametrize("name", VEHICLES)
def test_an_example_vehicle_file_loads(name, tmp_path):
    """A full car gives its modes on rigid track; a sprung mass or axle loads are refused by
    ``vehicle modes`` in one line that names what it takes, and load in a scenario."""
    path = EXAMPLES / "vehicles" / name
    r = CliRunner().invoke(main, ["vehicle", "modes", str(path)])
    if r.exit_code == 0:
        assert " Hz" in r.stdout
        return
    assert r.exit_code == 2 and r.stderr.startswith("railbridge: error: "), r.output
    scenario = tmp_path / "s.toml"
    scenario.write_text(
        f'schema_version = 1\n[train]\nmodel = "{_kind(path)}"\nvehicle = "{path}"\n'
    )
    checked = CliRunner().invoke(main, ["scenario", "check", str(scenario)])
    assert checked.exit_code == 0, checked.output


def _kind(path: Path) -> str:
    import tomllib

    return tomllib.loads(path.read_text("utf-8")).get("kind", "full")
