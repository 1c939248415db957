"""Every number of the default scenario, given nan, inf, -inf, a negative value and zero.

Issue 12: nothing that passes ``scenario check`` may make ``run`` exit with a traceback.
Each (key, value) goes through ``railbridge scenario check``; a refusal must be one
``railbridge: error:`` line naming the key (exit 2). Every accepted one is then run — on a
short case (one car at 600 km/h on a 12 m girder, no lead-in or run-out, coarse rail
elements: ≈ 2-4 s a run) with the key's own track model — and must finish with finite
indicators or fail with a one-line error: exit 2 for input, 1 for a numerical failure.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import tomli_w
from click.testing import CliRunner

from railbridge.cli import main
from railbridge.params.loading import _default_dict

SHORT = {
    "train": {"n_cars": 1, "speed_km_per_h": 600.0},
    "run": {"lead_in_length_m": 0.0, "run_out_time_s": 0.0},
    "track": {
        "rail_element_length_m": 0.325,
        "fe_approach_length_m": 5.0,
        "fe_blend_length_m": 2.0,
    },
    "bridge": {"girder_length_m": 12.0, "span_length_m": 11.0},
    "irregularity": {"spectrum": "none", "min_wavelength_m": 2.0, "max_wavelength_m": 20.0},
}  # fmt: skip


def _numbers(table: dict, prefix: str = ""):
    for key, value in table.items():
        if isinstance(value, dict):
            yield from _numbers(value, f"{prefix}{key}.")
        elif isinstance(value, int | float) and not isinstance(value, bool):
            yield f"{prefix}{key}", value


def _values(default: float) -> list:
    negative = -abs(default) if default else -1.0
    zero = 0 if isinstance(default, int) else 0.0
    return [math.nan, math.inf, -math.inf, negative, zero]


KEYS = [(k, v) for k, v in _numbers(_default_dict()) if k != "schema_version"]
CASES = [(k, val) for k, v in KEYS for val in _values(v)]


def _nested(path: str, value) -> dict:
    out: dict = {}
    node = out
    parts = path.split(".")
    for part in parts[:-1]:
        node = node.setdefault(part, {})
    node[parts[-1]] = value
    return out


def _merge(a: dict, b: dict) -> dict:
    out = dict(a)
    for k, v in b.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _write(path: Path, data: dict) -> None:
    # TOML has nan and inf; tomli_w writes them as such
    path.write_text("schema_version = 1\n" + tomli_w.dumps(data))


def _one_error_line(stderr: str) -> list[str]:
    return [line for line in stderr.splitlines() if line.strip()]


def test_every_number_of_the_default_scenario_is_covered():
    assert len(KEYS) >= 90 and len(CASES) == 5 * len(KEYS)


@pytest.mark.parametrize(("key", "value"), CASES, ids=[f"{k}={v}" for k, v in CASES])
def test_scenario_check_refuses_in_one_line_or_accepts(key, value, tmp_path):
    path = tmp_path / "s.toml"
    _write(path, _nested(key, value))
    result = CliRunner().invoke(main, ["scenario", "check", str(path)], catch_exceptions=False)
    if result.exit_code == 0:
        return  # accepted: run below
    lines = _one_error_line(result.stderr)
    assert result.exit_code == 2 and len(lines) == 1, result.stderr
    assert lines[0].startswith("railbridge: error: ") and str(path) in lines[0]
    # the line names the key, or (for a cross-key check) the table's other key
    leaf = key.rsplit(".", 1)[-1]
    assert leaf in lines[0] or "fe_blend_length_m" in lines[0], lines[0]
    if not math.isfinite(value):
        assert "finite" in lines[0] or "integer" in lines[0], lines[0]


def _accepted() -> list[tuple[str, float]]:
    from railbridge.errors import InputError
    from railbridge.params import scenario_from_dict
    from railbridge.solver.preflight import preflight

    out = []
    for key, value in CASES:
        try:
            preflight(scenario_from_dict(_nested(key, value)))
        except InputError:
            continue
        out.append((key, value))
    return out


ACCEPTED = _accepted()


def test_the_accepted_values_are_the_expected_few():
    """Only zeros of non-negative keys, and the lateral track offset, pass (34 cases)."""
    assert all(v == 0 or k == "bridge.track_offset_m" for k, v in ACCEPTED)
    assert all(math.isfinite(v) for _, v in ACCEPTED)
    assert 25 <= len(ACCEPTED) <= 40, len(ACCEPTED)


@pytest.mark.parametrize(("key", "value"), ACCEPTED, ids=[f"{k}={v}" for k, v in ACCEPTED])
def test_an_accepted_value_runs_or_fails_in_one_line(key, value, tmp_path):
    base = SHORT
    if key.startswith("track.ballast."):
        base = _merge(SHORT, {"track": {"model": "ballasted"}})
    path = tmp_path / "s.toml"
    _write(path, _merge(base, _nested(key, value)))
    out = tmp_path / "r.nc"
    result = CliRunner().invoke(
        main, ["run", str(path), "-o", str(out), "--quiet"], catch_exceptions=False
    )
    if result.exit_code == 0:
        import xarray as xr

        with xr.open_dataset(out, engine="h5netcdf") as ds:
            summaries = [float(ds[n]) for n in ds.data_vars if n.startswith("max_")]
        assert np.all(np.isfinite(summaries)), (key, value, summaries)
        return
    lines = _one_error_line(result.stderr)
    assert result.exit_code in (1, 2) and lines[-1].startswith("railbridge: error: "), lines
    assert not out.exists()
