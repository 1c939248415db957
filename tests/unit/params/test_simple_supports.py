"""``[bridge] supports = "simple"``: the idealised simply supported beam in one key (issue 14
item 6)."""

from __future__ import annotations

import tomllib

import numpy as np
import pytest

from railbridge.errors import InputError
from railbridge.params import scenario_from_dict, scenario_to_toml
from railbridge.solver.run import run_scenario

FIVE_KEYS = {
    "bridge": {"centroid_to_bearing_m": 0.0, "piers": "rigid", "span_length_m": 25.0},
    "bearings": {
        "law": "linear",
        "longitudinal_stiffness_N_per_m": 1e13,
        "lateral_stiffness_N_per_m": 1e13,
        "vertical_stiffness_N_per_m": 1e13,
    },
}
RUN = {
    "train": {"model": "moving_force", "vehicle": "hslm_a1"},
    "track": {"model": "none"},
    "irregularity": {"spectrum": "none"},
    "run": {"time_step_s": 1e-3, "output_interval_s": 1e-3},
}


def test_simple_supports_are_the_five_keys_and_run_the_same():
    simple = scenario_from_dict({**RUN, "bridge": {"supports": "simple", "girder_length_m": 25.0}})
    explicit = scenario_from_dict(
        {
            **RUN,
            "bridge": {**FIVE_KEYS["bridge"], "girder_length_m": 25.0},
            "bearings": FIVE_KEYS["bearings"],
        }
    )
    assert simple.bridge.model_copy(update={"supports": "bearings"}) == explicit.bridge
    assert simple.bearings == explicit.bearings
    a, b = run_scenario(simple), run_scenario(explicit)
    np.testing.assert_array_equal(
        a.bridge_midspan_vertical_displacement.values, b.bridge_midspan_vertical_displacement
    )


def test_a_stored_simple_scenario_reloads_and_a_contradiction_is_refused():
    sc = scenario_from_dict({"bridge": {"supports": "simple"}})
    assert scenario_from_dict(tomllib.loads(scenario_to_toml(sc))) == sc
    with pytest.raises(InputError, match=r"contradicts bridge\.supports = 'simple'"):
        scenario_from_dict({"bridge": {"supports": "simple", "piers": "beam"}})
    with pytest.raises(InputError, match=r"bearings\.law = 'loop' contradicts"):
        scenario_from_dict({"bridge": {"supports": "simple"}, "bearings": {"law": "loop"}})
