"""``assess.compare_coupled``: the fast path's moving forces beside coupled runs.

The coupled runs are ``railbridge run``'s own moving-force runs of the simply supported
beam (cheap: no track, one girder), combined along ``case`` as a study combines them; the
fast path with the structure's Rayleigh damping must agree with them as in
test_fast_path.py (mid-span deflection 1e-3, EN-band deck acceleration 3 %).
"""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from railbridge.assess.assessment import Assessment
from railbridge.assess.coupled import compare_coupled, comparison_rows
from railbridge.assess.engine import prepare
from railbridge.params import scenario_from_dict
from railbridge.solver.run import run_scenario

_SPEEDS_KM_PER_H = (250.0, 310.0)


def _beam(speed_km_per_h: float = 300.0):
    return scenario_from_dict(
        {
            "bridge": {"supports": "simple", "track_offset_m": 0.0, "damping_ratio": 0.01},
            "track": {"model": "none"},
            "irregularity": {"spectrum": "none"},
            "train": {
                "model": "moving_force",
                "vehicle": "hslm_a1",
                "speed_km_per_h": speed_km_per_h,
            },
            "run": {"time_step_s": 5e-4, "output_interval_s": 5e-4},
        }
    )


@pytest.fixture(scope="module")
def coupled_runs():
    """The assessment stand-in (scenario and engine: all compare_coupled reads) and the
    coupled runs' scalar summaries along ``case``, with the study's speed coordinate."""
    base = _beam()
    result = Assessment(base, "", xr.Dataset(), xr.Dataset(), None, [], prepare(base))
    runs = []
    for v in _SPEEDS_KM_PER_H:
        ds = run_scenario(_beam(v))
        runs.append(ds[[name for name, var in ds.data_vars.items() if var.ndim == 0]])
    coupled = xr.concat(runs, dim="case").assign_coords(
        case=np.arange(1, len(runs) + 1), train_speed_km_per_h=("case", list(_SPEEDS_KM_PER_H))
    )
    return result, coupled


@pytest.mark.slow
def test_the_moving_forces_agree_with_the_coupled_runs(coupled_runs):
    result, coupled = coupled_runs
    cmp = compare_coupled(result, coupled, _SPEEDS_KM_PER_H)
    np.testing.assert_array_equal(cmp.speed_km_per_h, _SPEEDS_KM_PER_H)
    np.testing.assert_allclose(cmp.speed, np.array(_SPEEDS_KM_PER_H) / 3.6, rtol=1e-15)
    assert cmp.speed.attrs["units"] == "m/s" and all("units" in cmp[v].attrs for v in cmp)
    # the coupled runs' own numbers, unchanged
    np.testing.assert_array_equal(
        cmp.coupled_midspan_deflection, coupled.max_midspan_vertical_displacement
    )
    np.testing.assert_array_equal(cmp.max_derailment_factor, coupled.max_derailment_factor)
    # the fast path's verified bounds (test_fast_path.py): 1e-3 and 3 %
    np.testing.assert_allclose(
        cmp.moving_force_midspan_deflection, cmp.coupled_midspan_deflection, rtol=1e-3
    )
    np.testing.assert_allclose(
        cmp.moving_force_midspan_acceleration, cmp.coupled_midspan_acceleration, rtol=3e-2
    )
    rows = comparison_rows(cmp)
    assert [r["speed (km/h)"] for r in rows] == ["250", "310"]
    mm = 1e3 * float(coupled.max_midspan_vertical_displacement[1])
    assert rows[1]["deflection coupled (mm)"] == f"{mm:.3f}"


@pytest.mark.slow
@pytest.mark.parametrize(
    ("speeds", "needle"),
    [((250.0,), "2 runs along 'case' for 1 speeds"), ((310.0, 250.0), "are not the speeds")],
)
def test_runs_that_are_not_one_per_speed_are_refused(coupled_runs, speeds, needle):
    result, coupled = coupled_runs
    with pytest.raises(ValueError, match=needle):
        compare_coupled(result, coupled, speeds)
