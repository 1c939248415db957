"""Eurocode rules of the dynamic assessment against hand-computed values (EN 1991-2, EN 1990)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railbridge.assess import en_rules as en

# The module computes the same closed forms as the hand values below: only rounding differs.
EXACT = {"rel": 1e-12, "abs": 1e-15}


@pytest.mark.parametrize(
    ("material", "length", "percent"),
    [
        ("steel", 10.0, 0.5 + 0.125 * 10.0),
        ("steel", 20.0, 0.5),
        ("steel", 31.5, 0.5),
        ("composite", 10.0, 0.5 + 0.125 * 10.0),
        ("composite", 20.0, 0.5),
        ("composite", 31.5, 0.5),
        ("prestressed_concrete", 10.0, 1.0 + 0.07 * 10.0),
        ("prestressed_concrete", 20.0, 1.0),
        ("prestressed_concrete", 31.5, 1.0),
        ("reinforced_concrete", 10.0, 1.5 + 0.07 * 10.0),
        ("reinforced_concrete", 20.0, 1.5),
        ("reinforced_concrete", 31.5, 1.5),
        ("filler_beam", 10.0, 1.5 + 0.07 * 10.0),
        ("filler_beam", 20.0, 1.5),
        ("filler_beam", 31.5, 1.5),
    ],
)
def test_table_6_6_damping_as_a_ratio(material, length, percent):
    # one multiply-add and a division by 100: equal up to rounding
    assert en.en_damping_ratio(material, length) == pytest.approx(percent / 100.0, **EXACT)


def test_damping_takes_the_enum_and_refuses_unknown_material_and_bad_span():
    # the enum and its string are one key of the table: identical results
    assert en.en_damping_ratio(en.BridgeMaterial.STEEL, 10.0) == pytest.approx(
        en.en_damping_ratio("steel", 10.0), rel=0.0, abs=0.0
    )
    with pytest.raises(ValueError, match=r"^material = 'timber': must be one of 'steel'"):
        en.en_damping_ratio("timber", 10.0)
    for bad in (0.0, -5.0, math.nan, math.inf):
        with pytest.raises(ValueError, match=r"^span_length_m = "):
            en.en_damping_ratio("steel", bad)


def test_additional_damping_at_10_m_and_zero_from_30_m():
    # numerator 0.187 − 0.064 = 0.123, denominator 1 − 0.441 − 0.44 + 0.255 = 0.374 (in %)
    assert en.additional_damping_ratio(10.0) == pytest.approx(0.123 / 0.374 / 100.0, **EXACT)
    # beyond the formula's range, and just below it where the numerator is negative: exactly 0
    for length in (29.5, 30.0, 31.5):
        assert en.additional_damping_ratio(length) == pytest.approx(0.0, rel=0.0, abs=0.0)
    with pytest.raises(ValueError, match=r"^span_length_m = "):
        en.additional_damping_ratio(-1.0)


def test_phi2_phi3_at_31_5_m():
    # √31.5 − 0.2 = 5.4124860…; same closed form: equal up to rounding
    root = math.sqrt(31.5) - 0.2
    assert en.phi2(31.5) == pytest.approx(1.44 / root + 0.82, **EXACT)
    assert en.phi3(31.5) == pytest.approx(2.16 / root + 0.73, **EXACT)
    # the same values rounded by hand to 6 decimals: tolerance of that rounding
    assert en.phi2(31.5) == pytest.approx(1.086051, rel=0.0, abs=1e-6)
    assert en.phi3(31.5) == pytest.approx(1.129077, rel=0.0, abs=1e-6)


def test_phi2_phi3_caps():
    # LΦ = 4 m is not capped: 1.44 / 1.8 + 0.82 = 1.62 < 1.67 (the cap acts below ≈ 3.59 m)
    assert en.phi2(4.0) == pytest.approx(1.44 / 1.8 + 0.82, **EXACT)
    assert en.phi3(4.0) == pytest.approx(2.16 / 1.8 + 0.73, **EXACT)
    # the caps are returned as the literal bounds: exact
    assert en.phi2(3.0) == pytest.approx(1.67, rel=0.0, abs=0.0)
    assert en.phi3(3.0) == pytest.approx(2.00, rel=0.0, abs=0.0)
    assert en.phi2(100.0) == pytest.approx(1.00, rel=0.0, abs=0.0)
    assert en.phi3(100.0) == pytest.approx(1.00, rel=0.0, abs=0.0)


@pytest.mark.parametrize("bad", [0.0, 0.04, -3.0, math.nan])
def test_phi2_phi3_refuse_lengths_without_a_value(bad):
    for factor in (en.phi2, en.phi3):
        with pytest.raises(ValueError, match=r"^determinant_length_m = "):
            factor(bad)


def test_phi_irregularity_at_31_5_m_5_23_Hz_97_m_per_s():
    # α = 1 (v > 22 m/s); 0.56 e^−9.9225 = 2.74727e-5; 0.50 × (31.5 × 5.23 / 80 − 1)
    # × e^−2.480625 = 0.50 × 1.0593125 × 0.0836909 = 0.0443274; φ'' = 0.0443549 (rounded to
    # 6 significant figures by hand: tolerance of that rounding)
    hand = 0.0443549
    standard = en.phi_irregularity(31.5, 5.23, 97.0, maintenance="standard")
    careful = en.phi_irregularity(31.5, 5.23, 97.0, maintenance="careful")
    assert standard == pytest.approx(hand, rel=2e-6, abs=0.0)
    assert careful == pytest.approx(hand / 2.0, rel=2e-6, abs=0.0)
    # careful is the default and the enum member equals its string: identical
    assert en.phi_irregularity(31.5, 5.23, 97.0) == pytest.approx(careful, rel=0.0, abs=0.0)


def test_phi_irregularity_speed_factor_and_clip():
    # α = 11 / 22 = 0.5 scales the bracket linearly: equal up to rounding
    full = en.phi_irregularity(31.5, 5.23, 97.0, maintenance="standard")
    half = en.phi_irregularity(31.5, 5.23, 11.0, maintenance="standard")
    assert half == pytest.approx(0.5 * full, **EXACT)
    # LΦ = 10 m, n0 = 1 Hz: 0.56 e^−1 − 0.50 × 0.875 × e^−0.25 < 0, clipped to exactly 0
    assert en.phi_irregularity(10.0, 1.0, 50.0) == pytest.approx(0.0, rel=0.0, abs=0.0)
    with pytest.raises(ValueError, match=r"^maintenance = 'poor': must be one of"):
        en.phi_irregularity(31.5, 5.23, 97.0, maintenance="poor")
    with pytest.raises(ValueError, match=r"^speed_m_per_s = -1.0: must be a finite number >= 0"):
        en.phi_irregularity(31.5, 5.23, -1.0)
    with pytest.raises(ValueError, match=r"^first_frequency_Hz = "):
        en.phi_irregularity(31.5, 0.0, 97.0)


def test_dynamic_enhancement_broadcasts_and_is_nan_for_zero_static():
    got = en.dynamic_enhancement([1.2, -0.9, 1.0], [1.0, 1.0, 0.0])
    # 1.2 / 1 − 1 and 0.9 / 1 − 1: one division and a subtraction, rounding only
    np.testing.assert_allclose(got[:2], [0.2, -0.1], rtol=1e-12, atol=1e-15)
    assert np.isnan(got[2])
    grid = en.dynamic_enhancement(np.array([[2.0], [3.0]]), np.array([1.0, 2.0, 4.0]))
    # broadcast (2, 1) against (3,): the same arithmetic element by element
    np.testing.assert_allclose(grid, [[1.0, 0.0, -0.5], [2.0, 0.5, -0.25]], rtol=1e-12, atol=1e-15)
    scalar = en.dynamic_enhancement(1.5, -1.2)
    assert isinstance(scalar, float)
    # |1.5| / |−1.2| − 1 = 0.25, rounding only
    assert scalar == pytest.approx(0.25, **EXACT)


def test_deck_acceleration_limit_and_band():
    # literal limits of EN 1990 A2.4.4.2.1(4)P: exact
    assert en.deck_acceleration_limit_m_per_s2(True) == pytest.approx(3.5, rel=0.0, abs=0.0)
    assert en.deck_acceleration_limit_m_per_s2(False) == pytest.approx(5.0, rel=0.0, abs=0.0)
    with pytest.raises(TypeError, match=r"^ballasted = 'yes': must be True or False"):
        en.deck_acceleration_limit_m_per_s2("yes")
    # a max of three values, one of them 1.5 f1: exact or rounding only
    assert en.deck_acceleration_band_Hz(5.0, 20.0) == pytest.approx(30.0, **EXACT)
    assert en.deck_acceleration_band_Hz(25.0, 30.0) == pytest.approx(37.5, **EXACT)
    assert en.deck_acceleration_band_Hz(5.0, 45.0) == pytest.approx(45.0, **EXACT)
    with pytest.raises(ValueError, match=r"^f3_Hz = 4.0: must not be below f1_Hz = 5.0"):
        en.deck_acceleration_band_Hz(5.0, 4.0)
    with pytest.raises(ValueError, match=r"^f1_Hz = "):
        en.deck_acceleration_band_Hz(0.0, 4.0)


@pytest.mark.parametrize(
    ("speed_km_per_h", "limit_m"),
    [
        (119.0, 4.5e-3),
        (120.0, 4.5e-3),
        (121.0, 3.0e-3),
        (199.0, 3.0e-3),
        (200.0, 3.0e-3),
        (201.0, 1.5e-3),
        (350.0, 1.5e-3),
    ],
)
def test_twist_limits_of_table_a2_7(speed_km_per_h, limit_m):
    # a table look-up of literal values: exact
    got = en.twist_limit_m_per_3m(speed_km_per_h / 3.6)
    assert got == pytest.approx(limit_m, rel=0.0, abs=0.0)


def test_twist_constants_and_bad_speed():
    # literal constants: exact
    assert en.TWIST_GAUGE_M == pytest.approx(1.435, rel=0.0, abs=0.0)
    assert en.TWIST_BASE_M == pytest.approx(3.0, rel=0.0, abs=0.0)
    assert en.TOTAL_TWIST_LIMIT_M_PER_3M == pytest.approx(7.5e-3, rel=0.0, abs=0.0)
    with pytest.raises(ValueError, match=r"^line_speed_m_per_s = "):
        en.twist_limit_m_per_3m(0.0)


def test_deflection_limit():
    # 31.5 / 600 = 0.0525 m, one division: rounding only
    assert en.deflection_limit_m(31.5) == pytest.approx(0.0525, **EXACT)
    with pytest.raises(ValueError, match=r"^span_length_m = "):
        en.deflection_limit_m(0.0)


def test_resonance_speeds_of_hslm_a1():
    # 5.23 Hz × 18 m / i for i = 1, 2, 3: one product and a division each, rounding only
    got = en.resonance_speeds_m_per_s(5.23, 18.0)
    np.testing.assert_allclose(got, [94.14, 47.07, 31.38], rtol=1e-12, atol=0.0)
    assert en.resonance_speeds_m_per_s(5.23, 18.0, max_order=4).shape == (4,)
    for order in (0, 2.5, True):
        with pytest.raises(ValueError, match=r"^max_order = "):
            en.resonance_speeds_m_per_s(5.23, 18.0, max_order=order)
    with pytest.raises(ValueError, match=r"^coach_length_m = "):
        en.resonance_speeds_m_per_s(5.23, -18.0)


def test_lm71_layout_on_a_31_5_m_span():
    positions, loads, segments = en.lm71_midspan_layout(0.0, 31.5)
    # sums and differences of decimals of a few digits: rounding only
    np.testing.assert_allclose(
        positions, [15.75 - 2.4, 15.75 - 0.8, 15.75 + 0.8, 15.75 + 2.4], rtol=1e-12, atol=0.0
    )
    np.testing.assert_allclose(loads, [250e3] * 4, rtol=1e-12, atol=0.0)
    # each segment's (start, end) pair, compared as one array of shape (2, 2): rounding only
    np.testing.assert_allclose(
        [(s.start_m, s.end_m) for s in segments],
        [(0.0, 15.75 - 3.2), (15.75 + 3.2, 31.5)],
        rtol=1e-12,
        atol=1e-12,
    )
    total = loads.sum() + sum(s.load_N_per_m * (s.end_m - s.start_m) for s in segments)
    # 4 × 250 kN + 80 kN/m × (31.5 − 6.4) m = 3008 kN, rounding only
    assert total == pytest.approx(4 * 250e3 + 80e3 * (31.5 - 6.4), rel=1e-12, abs=0.0)


def test_lm71_layout_scales_with_alpha_and_refuses_short_spans():
    positions, loads, segments = en.lm71_midspan_layout(10.0, 41.5, alpha=1.21)
    # every load times α, positions shifted with the span: rounding only
    np.testing.assert_allclose(loads, [1.21 * 250e3] * 4, rtol=1e-12, atol=0.0)
    assert [s.load_N_per_m for s in segments] == pytest.approx([1.21 * 80e3] * 2, rel=1e-12)
    assert positions.mean() == pytest.approx(25.75, rel=1e-12, abs=0.0)
    # exactly the zone's length: the axles and no distributed load
    assert en.lm71_midspan_layout(0.0, 6.4).udl_segments == ()
    with pytest.raises(ValueError, match=r"at least 6.4 m long"):
        en.lm71_midspan_layout(0.0, 6.0)
    with pytest.raises(ValueError, match=r"^alpha = "):
        en.lm71_midspan_layout(0.0, 31.5, alpha=0.0)


def test_maintenance_rule_pairs_the_dynamic_factor_with_the_share_of_phi_irregularity():
    careful = en.maintenance_rule("careful")
    standard = en.maintenance_rule(en.TrackMaintenance.STANDARD)
    # the rule's Φ is the module's own function: exact
    assert careful.dynamic_factor(31.5) == en.phi2(31.5)
    assert standard.dynamic_factor(31.5) == en.phi3(31.5)
    assert (careful.irregularity_label, standard.irregularity_label) == ("φ''/2", "φ''")
    with pytest.raises(ValueError, match="maintenance"):
        en.maintenance_rule("sloppy")
