"""Table 4, the case summary and the figures, from synthetic combined study datasets."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from railbridge.indices import STANDARD_GRAVITY
from railbridge.study.figures import plot_mpd, plot_spd
from railbridge.study.report import (
    case_summary,
    is_mpd,
    is_spd,
    sensitivity,
    sensitivity_markdown,
    table4,
    table4_markdown,
)

_VARS = (
    "max_derailment_factor",
    "max_carbody_vertical_acceleration",
    "max_wheel_unloading_rate",
    "max_wheelset_lateral_force",
    "max_midspan_vertical_displacement",
    "max_midspan_vertical_acceleration",
    "max_midspan_lateral_displacement",
    "max_midspan_lateral_acceleration",
)


def _combined(coords: dict[str, list]) -> xr.Dataset:
    n = len(next(iter(coords.values())))
    rng = np.random.default_rng(1)
    ds = xr.Dataset(
        coords={
            "case": ("case", np.arange(1, n + 1)),
            "case_label": ("case", [f"c{i}" for i in range(n)]),
            "case_hash": ("case", [f"h{i}" for i in range(n)]),
            "case_status": ("case", ["ok"] * n),
            "case_error": ("case", [""] * n),
            **{k: ("case", np.asarray(v)) for k, v in coords.items()},
        }
    )
    for name in _VARS:
        ds[name] = ("case", rng.uniform(0.1, 1.0, n), {"units": "1", "long_name": name})
    return ds


def _spd():
    cases, rates = np.meshgrid([1, 3, 7], [0.0, 0.2, 0.4], indexing="ij")
    return _combined({"damage_case": cases.ravel().tolist(), "damage_rate": rates.ravel().tolist()})


def test_table4_layout_and_units():
    ds = _spd()
    table = table4(ds)
    assert list(table.columns) == [
        "indicator",
        "unit",
        "damage_case",
        "rate_0",
        "rate_0.2",
        "rate_0.4",
    ]
    assert len(table) == 4 * 3
    k = int(np.flatnonzero((ds.damage_case.values == 3) & (ds.damage_rate.values == 0.2))[0])
    acc = table[(table.indicator == "carbody vertical acceleration") & (table.damage_case == 3)]
    assert acc["unit"].item() == "g"
    assert acc["rate_0.2"].item() == pytest.approx(
        ds.max_carbody_vertical_acceleration.values[k] / STANDARD_GRAVITY, rel=1e-15
    )
    force = table[(table.indicator == "wheelset lateral force") & (table.damage_case == 3)]
    assert force["rate_0.2"].item() == pytest.approx(ds.max_wheelset_lateral_force.values[k] * 1e-3)
    md = table4_markdown(table)
    assert md.splitlines()[0] == "| indicator | damage case | 0% | 20% | 40% |"
    assert len(md.splitlines()) == 2 + 12


def test_failed_case_shows_as_failed_in_markdown():
    ds = _spd()
    ds["max_derailment_factor"][0] = np.nan
    assert "failed" in table4_markdown(table4(ds)).splitlines()[2]


def test_study_kind_detection():
    assert is_spd(_spd()) and not is_mpd(_spd())
    mpd = _combined({"rate_case2": [0.0, 0.0, 0.4, 0.4], "rate_case3": [0.0, 0.4, 0.0, 0.4]})
    assert is_mpd(mpd) == ["rate_case2", "rate_case3"] and not is_spd(mpd)
    with pytest.raises(ValueError, match="single-point"):
        table4(mpd)


def test_case_summary_has_parameters_and_every_scalar():
    summary = case_summary(_spd())
    assert {"damage_case", "damage_rate", "case_hash", "case_status", *_VARS} <= set(
        summary.columns
    )
    assert len(summary) == 9


def test_figures_are_written(tmp_path):
    spd = plot_spd(_spd(), tmp_path)
    mpd_ds = _combined({"rate_case2": [0.0, 0.0, 0.4, 0.4], "rate_case7": [0.0, 0.4, 0.0, 0.4]})
    mpd = plot_mpd(mpd_ds, tmp_path, ["rate_case2", "rate_case7"])
    for path in (spd, mpd):
        assert path.exists() and path.stat().st_size > 10_000
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert mpd.name == "mpd_case2_case7_bridge.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig14_spd_bridge.png", mpd.name]


def test_sensitivity_is_the_relative_change_against_the_intact_case():
    ds = _spd()
    # one intact run shared by every case (as the hash-keyed cache makes it), value 0.5
    intact = ds.damage_rate.values == 0.0
    ds["max_midspan_vertical_displacement"].values[intact] = 0.5
    k = int(np.flatnonzero((ds.damage_case.values == 7) & (ds.damage_rate.values == 0.4))[0])
    ds["max_midspan_vertical_displacement"].values[k] = 0.4
    table = sensitivity(ds)
    assert table["max_midspan_vertical_displacement"][k] == pytest.approx(-0.2, rel=1e-12)
    assert (table["max_midspan_vertical_displacement"][intact] == 0.0).all()
    md = sensitivity_markdown(ds, table).splitlines()
    assert md[0].startswith("| damage_case | damage_rate | vert. disp. |")
    assert md[2].startswith("| intact |  | 0.5 |")
    assert len(md) == 3 + 3  # header, rule, intact, one row per case at the top rate
    assert "| 7 | 0.4 | -20.0 % |" in md[-1]


def test_sensitivity_of_a_grid_needs_its_all_zero_case():
    mpd = _combined({"rate_case2": [0.0, 0.0, 0.4, 0.4], "rate_case3": [0.0, 0.4, 0.0, 0.4]})
    assert len(sensitivity_markdown(mpd, sensitivity(mpd)).splitlines()) == 3 + 3
    no_intact = _combined({"rate_case2": [0.4, 0.4], "rate_case3": [0.2, 0.4]})
    with pytest.raises(ValueError, match="no finished intact case"):
        sensitivity(no_intact)


def test_sensitivity_compares_with_the_intact_case_of_the_same_speed():
    ds = _combined(
        {"train_speed_km_per_h": [300, 300, 350, 350], "rate_case2": [0.0, 0.8, 0.0, 0.8]}
    )
    ds["max_midspan_lateral_displacement"].values[:] = [1.0, 1.1, 2.0, 1.5]
    change = sensitivity(ds)["max_midspan_lateral_displacement"].to_numpy()
    np.testing.assert_allclose(change, [0.0, 0.1, 0.0, -0.25], rtol=1e-12)
    md = sensitivity_markdown(ds, sensitivity(ds)).splitlines()
    assert [line.split(" | ")[0:2] for line in md[2:]] == [
        ["| 300", "intact"],
        ["| 300", "0.8"],
        ["| 350", "intact"],
        ["| 350", "0.8"],
    ]
