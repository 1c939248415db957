"""Bearing elements built from a scenario: restraint, damage, damping law."""

from __future__ import annotations

import math

import pytest

from railbridge.bearing.elements import bearing_elements, reference_frequency
from railbridge.bearing.types import BearingType
from railbridge.params import scenario_from_dict


def _elements(data):
    sc = scenario_from_dict(data)
    omega = reference_frequency(sc.bearings, sc.train.speed_m_per_s, sc.train.car_length_m)
    return (
        sc,
        omega,
        {e.bearing: e for e in bearing_elements(sc.bearings, sc.bridge, sc.damage, omega)},
    )


def test_reference_frequency_is_car_passage():
    _sc, omega, _ = _elements({})
    assert omega == pytest.approx(2 * math.pi * (350 / 3.6) / 24.775, rel=1e-12)
    _sc2, omega2, _ = _elements(
        {"bearings": {"reference_frequency_mode": "fixed", "reference_frequency_rad_per_s": 30.0}}
    )
    assert omega2 == 30.0


def test_intact_elements_follow_restraint_and_loss_factor():
    sc, omega, el = _elements({})
    k0 = sc.bearings.stiffness_N_per_m
    assert el[BearingType.FIXED].stiffness_N_per_m == k0
    assert el[BearingType.XY_SLIDING].stiffness_N_per_m == (0.0, 0.0, k0[2])
    assert el[BearingType.X_SLIDING].stiffness_N_per_m == (0.0, k0[1], k0[2])
    assert el[BearingType.Y_SLIDING].stiffness_N_per_m == (k0[0], 0.0, k0[2])
    assert el[BearingType.FIXED].damping_N_s_per_m[2] == pytest.approx(
        0.25 * k0[2] / omega, rel=1e-12
    )


def test_damage_case_3_softens_fixed_z_only():
    sc, omega, el = _elements({"damage": [{"case": 3, "rate": 0.4}]})
    k0z = sc.bearings.vertical_stiffness_N_per_m
    fixed = el[BearingType.FIXED]
    assert fixed.damage_rate == (0.0, 0.0, 0.4)
    assert fixed.stiffness_N_per_m[2] == pytest.approx(0.6 * k0z, rel=1e-12)
    assert fixed.damping_N_s_per_m[2] == pytest.approx(0.6 * 0.25 * k0z / omega, rel=1e-12)
    assert el[BearingType.Y_SLIDING].stiffness_N_per_m[2] == k0z  # others intact


def test_damaged_loss_factor_and_linear_law():
    _sc, omega, el = _elements(
        {"damage": [{"case": 7, "rate": 0.5}], "bearings": {"damaged_loss_factor": 0.4}}
    )
    k = el[BearingType.Y_SLIDING].stiffness_N_per_m[2]
    assert el[BearingType.Y_SLIDING].damping_N_s_per_m[2] == pytest.approx(
        0.4 * k / omega, rel=1e-12
    )
    _, _, lin = _elements({"bearings": {"law": "linear"}})
    assert all(c == 0.0 for e in lin.values() for c in e.damping_N_s_per_m)


def test_measured_loop_sets_damping():
    area, w, amp = 50.0, 25.0, 1e-4
    _, _, el = _elements(
        {
            "bearings": {
                "measured_loop": {
                    "z": {"area_J": area, "amplitude_m": amp, "frequency_rad_per_s": w}
                }
            },
            "damage": [{"case": 8, "rate": 0.2}],
        }
    )
    c0 = area / (math.pi * w * amp**2)  # seed eq 2
    assert el[BearingType.FIXED].damping_N_s_per_m[2] == pytest.approx(c0, rel=1e-12)
    assert el[BearingType.XY_SLIDING].damping_N_s_per_m[2] == pytest.approx(0.8 * c0, rel=1e-12)
