"""Fixtures of the study unit tests: a schema-valid result to stand for cached cases."""

from __future__ import annotations

import pytest

from railbridge.params import scenario_from_dict
from railbridge.results import write_result
from railbridge.solver.run import run_scenario


@pytest.fixture(scope="session")
def tiny_result():
    sc = scenario_from_dict(
        {
            "train": {"model": "moving_force", "vehicle": "hslm_a1"},
            "track": {"model": "none"},
            "irregularity": {"spectrum": "none"},
            "run": {"time_step_s": 2e-3, "output_interval_s": 2e-3},
        }
    )
    return run_scenario(sc)


@pytest.fixture
def stamp(tiny_result):
    """``stamp(path, digest)`` writes the tiny result as the cached result of ``digest``."""

    def write(path, digest):
        ds = tiny_result.copy()
        ds.attrs["study_case_hash"] = digest
        path.parent.mkdir(parents=True, exist_ok=True)
        write_result(ds, path)

    return write
