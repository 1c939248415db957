"""The default run is credible (issue 14 item 1): every safety and comfort indicator inside
the limit of its case, with the slab track's own irregularity spectrum."""

from __future__ import annotations

import tomllib

import pytest
from click.testing import CliRunner

from railbridge.cli import main
from railbridge.params import default_scenario, load_scenario
from railbridge.solver.run import run_scenario


def test_the_default_irregularity_is_the_slab_tracks_and_ballasted_gets_the_german():
    sc = default_scenario()
    assert sc.track.model.value == "slab"
    assert (sc.irregularity.spectrum.value, sc.irregularity.min_wavelength_m,
            sc.irregularity.max_wavelength_m) == ("chinese_ballastless", 2.0, 200.0)  # fmt: skip
    printed = CliRunner().invoke(main, ["scenario", "default", "--track", "ballasted"])
    assert printed.exit_code == 0
    data = tomllib.loads(printed.stdout)
    assert data["track"]["model"] == "ballasted"
    assert data["irregularity"] == {
        "spectrum": "german_low", "min_wavelength_m": 2.0, "max_wavelength_m": 120.0
    }  # fmt: skip


@pytest.mark.slow
def test_the_default_run_passes_every_safety_and_comfort_limit(tmp_path):
    """The full default case (8 cars, ≈ 35 s): ΔP/P < 0.6, Q/P < 0.8, comfort, deck."""
    ds = run_scenario(load_scenario(None))
    assert ds.attrs["verdict"] == "pass"
    assert float(ds.max_wheel_unloading_rate) < 0.6
    assert float(ds.max_derailment_factor) < 0.8
    for name in ("max_carbody_vertical_acceleration", "max_carbody_lateral_acceleration",
                 "max_midspan_vertical_acceleration", "max_wheelset_lateral_force"):  # fmt: skip
        assert ds.attrs[f"verdict_{name}"] == "pass", name
