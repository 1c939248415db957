"""Carbody acceleration at the centre of gravity as well as above the bogies (issue 14 item 4).

The carbody is rigid: its CoG acceleration is the mean of the two bogie positions' (at equal
distance l_c ahead and behind), z_cg = ((z - l θ) + (z + l θ)) / 2, to round-off.
"""

from __future__ import annotations

import numpy as np

from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario


def test_cog_acceleration_is_the_mean_of_the_bogie_positions_and_is_summarised():
    sc = scenario_from_dict(
        {
            "train": {"n_cars": 1},
            "track": {"model": "none"},
            "irregularity": {"spectrum": "none"},
            "run": {"lead_in_length_m": 2.0, "run_out_time_s": 0.0},
        }
    )
    ds = run_scenario(sc)
    for axis in ("vertical", "lateral"):
        front = ds[f"carbody_{axis}_acceleration"].values
        rear = ds[f"carbody_{axis}_acceleration_rear"].values
        cog = ds[f"carbody_{axis}_acceleration_cog"].values
        scale = np.max(np.abs(front))
        # the three records are filtered and decimated alike, so the mean holds to round-off
        np.testing.assert_allclose(cog, 0.5 * (front + rear), rtol=0, atol=1e-12 * scale)
        assert float(ds[f"max_carbody_{axis}_acceleration_cog"]) == float(np.max(np.abs(cog)))
    # pitching makes the ends move more than the centre
    assert float(ds.max_carbody_vertical_acceleration_cog) <= float(
        ds.max_carbody_vertical_acceleration
    )
