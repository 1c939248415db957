"""Where the train is (issue 14 item 7): the result stores the start and the span passages."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.errors import InputError
from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario


def test_span_entry_and_exit_times_are_stored_and_mark_the_load_on_the_girder():
    sc = scenario_from_dict(
        {
            "train": {"model": "moving_force", "vehicle": "hslm_a1", "speed_km_per_h": 300.0},
            "track": {"model": "none"},
            "bridge": {"n_spans": 2},
            "irregularity": {"spectrum": "none"},
            "run": {"lead_in_length_m": 7.0, "time_step_s": 1e-3, "output_interval_s": 1e-3},
        }
    )
    ds = run_scenario(sc)
    v = sc.train.speed_m_per_s
    start = ds.attrs["leading_axle_start_m"]
    assert start == pytest.approx(-7.0)  # no track: the lead-in is not raised
    girder = sc.bridge.girder_length_m + sc.bridge.girder_gap_m  # span k starts at k × this
    np.testing.assert_allclose(ds.span_entry_time.values, (np.arange(2) * girder - start) / v)
    length = 397.525  # HSLM-A1, first to last axle (docs/vehicle.md)
    exit_expected = (np.arange(2) * girder + sc.bridge.girder_length_m - start + length) / v
    np.testing.assert_allclose(ds.span_exit_time.values, exit_expected, rtol=1e-9)
    # before the leading axle reaches it, the second span moves only through the pier it
    # shares with the first (found 0.6 % of its peak)
    w2 = ds.bridge_midspan_vertical_displacement.sel(span=2)
    before = ds.time < ds.span_entry_time.sel(span=2) - 0.05
    assert float(np.abs(w2.where(before, 0.0)).max()) < 1e-2 * float(np.abs(w2).max())


def test_a_non_zero_bearing_friction_coefficient_is_refused():
    with pytest.raises(
        InputError, match="Coulomb friction of the sliding bearings is not modelled"
    ):
        scenario_from_dict({"bearings": {"friction_coefficient": 0.03}})
