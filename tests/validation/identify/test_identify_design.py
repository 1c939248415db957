"""The identifiability map (railbridge.identify.design) on the default bridge: the pairs of
seed Table 3 that are mirror images about mid-span are what mid-span channels cannot
separate, the fixed bearing's longitudinal force is what makes x damage visible, and more
noise never separates more."""

from __future__ import annotations

import numpy as np

from railbridge.identify.design import sensor_map
from railbridge.identify.quasistatic import passage_of
from railbridge.identify.table import Channel

MID = (
    Channel("bridge_midspan_vertical_acceleration", 1),
    Channel("bridge_midspan_lateral_acceleration", 1),
)
FX = Channel("bearing_force", "span1.fixed.x")


def _map(table, channels, noise=0.05):
    """The modal map alone."""
    return sensor_map(table, channels, noise_ratio=noise)


def test_mid_span_channels_cannot_see_x_damage_and_confuse_mirror_pairs(table):
    m = _map(table, MID)
    assert not m.detected[0].any() and not m.detected[5].any()  # #1, #6: x damage
    assert m.detected[1, 1:].all()  # y damage from 40 %: the sway mode 4.98 → 3.26 Hz
    # … but #2 (fixed) and #4 (x-sliding) are the y bearings at the two ends: mirror
    # images, which only the sway mode's weak vertical component would split, and a
    # component below VISIBLE of the channel is the noise's in ERA
    assert 4 in m.confused[1][3] and 2 in m.confused[3][3]
    assert 5 in m.confused[2][3] and 3 in m.confused[4][3]  # #3 ≈ #5 at 80 %


def test_the_fixed_bearings_x_force_makes_x_damage_detectable(table):
    m = _map(table, (*MID, FX))
    assert m.detected[0, 1:].all()  # #1 at 40-80 %: the longitudinal mode 3.92 → 3.79 Hz
    assert 6 in m.confused[0][1]  # … #1 and #6 (both x) move it alike at 40 %
    assert m.identifiable(1, 0.8)  # and differ in the fixed bearing's own force at 80 %


def test_a_deformation_sensor_at_a_loaded_side_bearing_tells_the_ends_apart(table):
    """#3 and #5 (entry and exit end of the loaded side) are mirror images for mid-span
    sensors; their vertical bearing forces are statically determinate and do not change
    either, but the damaged bearing's own deformation does."""
    from railbridge.identify.design import separating_channels

    found = {ch.label for ch in separating_channels(table, (*MID, FX), (3, 5), 0.8)}
    assert "bearing_deformation[span1.fixed.z]" in found
    assert not any(label.startswith("bearing_force") for label in found)


def test_more_noise_never_separates_more(table):
    quiet, loud = _map(table, MID, 0.01), _map(table, MID, 0.3)
    assert np.all(quiet.detected | ~loud.detected)
    for ci in range(len(table.cases)):
        for k in range(len(quiet.rates)):
            assert set(quiet.confused[ci][k]) <= set(loud.confused[ci][k])


def _qs_map(table, channels, noise=0.05):
    """The map with the quasi-static part of a one-car passage at 350 km/h."""
    passage = passage_of(table.basis.scenario, 0.0, None, 1)
    return sensor_map(table, channels, noise_ratio=noise, passage=passage)


def test_the_weight_on_the_loaded_side_bearings_tells_the_ends_apart(table):
    """With their deformations under the train's weight, z damage at either loaded-side
    bearing is identified from 40 % on (the modes alone confuse #3 and #5 at every rate),
    and the far-side pair #7/#8 still needs its own sensors."""
    loaded = tuple(Channel("bearing_deformation", f"span1.{b}.z") for b in ("fixed", "x_sliding"))
    m = _qs_map(table, (*MID, FX, *loaded))
    for case in (3, 5):
        for rate in (0.4, 0.6, 0.8):
            assert m.identifiable(case, rate)
    assert 8 in m.confused[6][3]  # #7 ≈ #8 at 80 %
    far = tuple(Channel("bearing_deformation", f"span1.{b}.z") for b in ("y_sliding", "xy_sliding"))
    m4 = _qs_map(table, (*MID, FX, *loaded, *far))
    assert m4.identifiable(7, 0.4) and m4.identifiable(8, 0.4)


def test_the_weight_on_the_fixed_bearings_x_force_names_the_exit_end(table):
    """The same three channels, the x force's amplitude under the train's weight added: the
    modes alone confuse #5 (x-sliding, z) with #3 at 80 %; the weight on the fixed bearing
    tells them apart (its x force stays as it is with #5, falls with #3)."""
    modal = _map(table, (*MID, FX))
    both = _qs_map(table, (*MID, FX))
    assert 3 in modal.confused[4][3]
    assert both.identifiable(5, 0.8)
    assert both.detected[modal.detected].all()  # evidence added hides nothing
