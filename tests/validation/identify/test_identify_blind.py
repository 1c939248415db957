"""The blind test of issue 17: 17 coupled runs of the default bridge (intact, and every case
#1-#8 at 40 % and 80 %), one car at 350 km/h, track seeds and sensor noise (1-5 %) that the
identification does not know, reduced to eight channels (two mid-span accelerations, the
fixed bearing's x force, the mid-span displacement and the four z bearing deformations) by
docs/identify/make_measurements.py --blind (tests/data/identify/blind). The truth sits in
truth.json, which only this test reads. docs/identify.md has the confusion table of all
sensor sets (python docs/identify/blind_test.py tests/data/identify/blind)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from railbridge.identify.api import identify
from railbridge.identify.measurement import read_measurement

BLIND = Path(__file__).resolve().parents[2] / "data" / "identify" / "blind"
TRUTH = json.loads((BLIND / "truth.json").read_text(encoding="utf-8"))
VERT = "bridge_midspan_vertical_acceleration[1]"
LAT = "bridge_midspan_lateral_acceleration[1]"
FX = "bearing_force[span1.fixed.x]"
Z = tuple(
    f"bearing_deformation[span1.{b}.z]" for b in ("fixed", "x_sliding", "y_sliding", "xy_sliding")
)


@pytest.mark.parametrize("name", sorted(TRUTH))
def test_three_channels_find_every_case_and_rate_and_no_false_alarm(table, name):
    """Mid-span vertical and lateral acceleration and the fixed bearing's x force: an intact
    bridge is reported intact; a damaged one with the true case in the reported set and the
    true rate in its 90 % interval."""
    true = TRUTH[name]
    m = read_measurement(BLIND / f"{name}.nc")
    assert m.noise_sd.size == 8 and all(s != s for s in m.noise_sd)  # noise not stated
    v = identify(m.select((VERT, LAT, FX)), table.basis.scenario, table=table).verdict
    if true["case"] == 0:
        assert v.intact
        return
    assert not v.intact and true["case"] in v.cases
    lo, hi = v.rate_interval
    assert lo <= true["rate"] <= hi


@pytest.mark.parametrize("labels", [(VERT,), (VERT, LAT)])
def test_fewer_channels_raise_no_false_alarm(table, labels):
    m = read_measurement(BLIND / "m00.nc").select(labels)
    assert identify(m, table.basis.scenario, table=table).verdict.intact


def _assert_named_alone(v, true: dict) -> None:
    """Intact reported intact; a damage as the one true case with the rate in its interval."""
    if true["case"] == 0:
        assert v.intact
        return
    assert v.cases == (true["case"],)
    lo, hi = v.rate_interval
    assert lo <= true["rate"] <= hi


@pytest.mark.parametrize(
    "name", sorted(n for n, t in TRUTH.items() if t["case"] in (0, 3, 5, 7, 8))
)
def test_z_bearing_deformations_name_the_damaged_bearing(table, name):
    """With the four z bearing deformations beside the three channels, the quasi-static
    features tell every vertical bearing from the others: z damage at 40 % and 80 % is
    reported as the one true case with the rate in its interval, and the intact bridge
    as intact (the modes alone give #3 or #5, #7 or #8)."""
    m = read_measurement(BLIND / f"{name}.nc").select((VERT, LAT, FX, *Z))
    _assert_named_alone(identify(m, table.basis.scenario, table=table).verdict, TRUTH[name])


BLIND8 = BLIND.parent / "blind8"
TRUTH8 = json.loads((BLIND8 / "truth.json").read_text(encoding="utf-8"))


@pytest.mark.parametrize("name", sorted(TRUTH8))
def test_the_default_eight_car_train_with_every_channel(table, name):
    """Seven passages of the default 8-car train (seeds 9100xx, noise unknown; intact, #3
    and #7 at 80 %, #5 and #8 at 40 %, #2 at 80 %, #1 at 40 %), all eight channels: the
    damaged bearing is named alone with the rate in its interval, the intact bridge is
    intact."""
    m = read_measurement(BLIND8 / f"{name}.nc")
    assert m.n_cars == 8
    _assert_named_alone(identify(m, table.basis.scenario, table=table).verdict, TRUTH8[name])


def test_one_damage_with_the_weight_is_not_taken_for_two(table, pairs):
    """--pairs with the quasi-static features (their cost on the pair grid, with its grid
    error): #3 at 80 % with every channel stays one damage, #3 alone."""
    m = read_measurement(BLIND / "m06.nc")
    r = identify(m, table.basis.scenario, table=table, pairs=True, pairs_table=pairs)
    assert r.quasi_static is not None and r.quasi_static.used
    assert r.verdict.cases == (3,) and r.pairs is not None and r.pairs.p_two < 0.5
