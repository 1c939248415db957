"""The inverse step closed on its own forward model: a free decay synthesised from the
damped modes of a damaged structure (off the table's rate grid), with noise, through ERA
and the posterior (railbridge.identify.inverse) gives back the case and the rate."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.identify.forward import damped_modes, scenario_with_damage, spring_coefficients
from railbridge.identify.inverse import Posterior, posterior, verdict
from railbridge.identify.oma import free_decay_modes
from railbridge.identify.table import Channel, _channel_rows, channel_shapes

CHANNELS = (
    Channel("bridge_midspan_vertical_acceleration", 1),
    Channel("bridge_midspan_lateral_acceleration", 1),
)


def _measure(basis, case: int, rate: float, seed: int, channels=CHANNELS, also=()):
    """Mid-span accelerations of a free decay of random modal amplitudes, 2 % noise
    (``also``: more (case, rate) damages at once)."""
    rng = np.random.default_rng(seed)
    k, c = spring_coefficients(scenario_with_damage(basis.scenario, ((case, rate), *also)))
    modes = damped_modes(basis, k, c, f_max_Hz=30.0)
    rows, spring = _channel_rows(basis, channels)
    u = rows @ modes.shapes
    kind = np.array([ch.kind for ch in channels])[:, None]
    signal = np.where(kind == "acceleration", u * modes.poles[None, :] ** 2, u)
    for i in np.flatnonzero(spring >= 0):  # a bearing force: (k + cλ) d
        signal[i] = u[i] * (k[spring[i]] + c[spring[i]] * modes.poles)
    n = modes.poles.size
    amp = rng.normal(size=n) * np.exp(1j * rng.uniform(0, 2 * np.pi, n)) * 1e-3
    t = np.arange(0.0, 3.0, 1e-3)
    y = np.real((signal * amp) @ np.exp(np.outer(modes.poles, t)))
    y += 0.02 * np.std(y, axis=1, keepdims=True) * rng.normal(size=y.shape)
    found = free_decay_modes(t, y, f_min_Hz=1.0, f_max_Hz=25.0, max_modes=8)
    return found, 1.0 / np.std(y, axis=1)


@pytest.mark.parametrize(
    ("case", "rate", "group"),
    [(2, 0.81, {2, 4}), (3, 0.43, {3, 5, 7, 8}), (5, 0.81, {3, 5}), (7, 0.81, {7, 8})],
)
def test_the_case_group_and_rate_come_back(basis, table, case, rate, group):
    """The groups are what the mid-span channels can tell apart: the two y-restraining
    bearings (#2/#4) and the two ends of one side (#3/#5 loaded side, #7/#8 far side) are
    mirror images about mid-span; the side is told apart only at strong damage."""
    found, w = _measure(basis, case, rate, seed=case)
    v = verdict(posterior(table, found, channel_shapes(table, CHANNELS), weights=w))
    assert not v.intact
    assert case in v.cases and set(v.cases) <= group
    lo, hi = v.rate_interval
    assert lo <= rate <= hi


def test_x_damage_needs_a_channel_that_sees_the_longitudinal_mode(basis, table):
    """x damage (#1) moves only the longitudinal mode (3.92 → 3.79 Hz at 80 %), which the
    mid-span accelerometers hardly see; the fixed bearing's x force sees it."""
    channels = (*CHANNELS, Channel("bearing_force", "span1.fixed.x"))
    found, w = _measure(basis, 1, 0.81, seed=1, channels=channels)
    v = verdict(posterior(table, found, channel_shapes(table, channels), weights=w))
    assert not v.intact and 1 in v.cases and set(v.cases) <= {1, 6}
    lo, hi = v.rate_interval
    assert lo <= 0.81 <= hi


@pytest.mark.parametrize("seed", [11, 12])
def test_an_intact_bridge_is_reported_intact(basis, table, seed):
    found, w = _measure(basis, 1, 0.0, seed)
    v = verdict(posterior(table, found, channel_shapes(table, CHANNELS), weights=w))
    assert v.intact and v.p_intact > 0.5


def test_the_intact_hypothesis_is_counted_once(table):
    """Rate 0 of every case is one bridge: with no evidence the posterior is the prior."""
    post = posterior(table, [])
    assert isinstance(post, Posterior)
    np.testing.assert_allclose(post.intact, 0.5, rtol=1e-12)  # PRIOR_INTACT
    np.testing.assert_allclose(post.probability[:, 0], 0.0, atol=0.0)
    np.testing.assert_allclose(post.probability.sum() + post.intact, 1.0, rtol=1e-12)


FX3 = (*CHANNELS, Channel("bearing_force", "span1.fixed.x"))


@pytest.mark.parametrize(("first", "second"), [((2, 0.63), (3, 0.77)), ((2, 0.78), (7, 0.74))])
def test_two_damaged_bearings_are_found_as_a_pair(basis, table, pairs, first, second):
    """The paper's MPD pairs, off the pair grid: two damages win over one, the pair is the
    true one and each rate's interval (grid step 0.1) comes within a step of the truth."""
    from railbridge.identify.pairs import pair_shapes, pair_verdict

    found, w = _measure(basis, *first, seed=3, channels=FX3, also=(second,))
    post = posterior(table, found, channel_shapes(table, FX3), weights=w)
    pv = pair_verdict(post, pairs, found, pair_shapes(pairs, FX3), weights=w)
    assert pv.p_two > 0.9 and pv.pair == (first[0], second[0])
    for (lo, hi), (_, rate) in zip(pv.rate_interval, (first, second), strict=True):
        assert lo - 0.05 <= rate <= hi + 0.05  # half the 0.1 grid step


def test_one_damaged_bearing_is_not_taken_for_two(basis, table, pairs):
    from railbridge.identify.pairs import pair_shapes, pair_verdict

    found, w = _measure(basis, 3, 0.81, seed=3, channels=FX3)
    post = posterior(table, found, channel_shapes(table, FX3), weights=w)
    pv = pair_verdict(post, pairs, found, pair_shapes(pairs, FX3), weights=w)
    assert pv.p_two < 0.5
