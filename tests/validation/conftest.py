"""Scenarios shared by validation tests of several parts."""

from __future__ import annotations

import pytest

from railbridge.params import scenario_from_dict

#: A simply supported Euler–Bernoulli girder: no track, rigid piers, bearings of 1e14 N/m at
#: the girder's axis, no damping (the closed forms of beam theory apply).
SIMPLE_BEAM = {
    "track": {"model": "none"},
    "bridge": {
        "piers": "rigid",
        "girder_length_m": 31.5,
        "span_length_m": 31.5,
        "centroid_to_bearing_m": 0.0,
        "damping_ratio": 0.0,
    },
    "bearings": {
        "longitudinal_stiffness_N_per_m": 1e14,
        "lateral_stiffness_N_per_m": 1e14,
        "vertical_stiffness_N_per_m": 1e14,
        "law": "linear",
    },
}


@pytest.fixture(scope="session")
def simple_beam_scenario():
    return scenario_from_dict(SIMPLE_BEAM)
