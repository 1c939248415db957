"""Impact on a mass on a damaged bearing (seed §2.3): simulated signal vs closed-form SDOF."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.bearing.studies.impact import (
    ImpactReference,
    ImpactSetup,
    closed_form_sdof,
    run_impact,
)
from railbridge.params.scenario import BearingLaw


@pytest.mark.parametrize("reference", list(ImpactReference))
def test_simulated_frequency_and_decrement_match_closed_form(reference):
    ds = run_impact(ImpactSetup(reference=reference))
    # Newmark period error (2π/400)²/12 ≈ 2e-5 plus O(Δt²) peak interpolation: 1e-4 is ample
    np.testing.assert_allclose(ds.simulated_frequency_Hz, ds.closed_form_frequency_Hz, rtol=1e-4)
    np.testing.assert_allclose(ds.simulated_log_decrement, ds.closed_form_log_decrement, rtol=1e-4)
    np.testing.assert_allclose(
        ds.simulated_attenuation_rate, ds.closed_form_attenuation_rate, rtol=1e-4
    )
    # frequency falls with damage as sqrt(1 − μ) in the undamped part
    f0 = ds.closed_form_frequency_Hz.values
    assert np.all(np.diff(f0) < 0.0)


def test_damage_changes_decay_only_with_a_fixed_reference_frequency():
    natural = run_impact(ImpactSetup(reference=ImpactReference.NATURAL))
    intact = run_impact(ImpactSetup(reference=ImpactReference.INTACT))
    # ζ = η/2 at the own natural frequency, ζ = (η/2)√(1 − μ) at the intact one (exact algebra)
    np.testing.assert_allclose(natural.damping_ratio, 0.125, rtol=1e-12)
    np.testing.assert_allclose(
        intact.damping_ratio, 0.125 * np.sqrt(1 - intact.damage_rate), rtol=1e-12
    )


def test_linear_law_does_not_decay():
    ds = run_impact(ImpactSetup(law=BearingLaw.LINEAR, damage_rates=(0.0, 0.5)))
    # no damping: successive peaks equal to Newmark round-off
    np.testing.assert_allclose(ds.simulated_log_decrement, 0.0, atol=1e-6)


def test_slope_angle_law_overdamps_the_test():
    ds = run_impact(ImpactSetup(law=BearingLaw.SLOPE_ANGLE, damage_rates=(0.0,)))
    assert float(ds.damping_ratio[0]) > 1.0
    assert np.isnan(float(ds.simulated_frequency_Hz[0]))


def test_closed_form_sdof_numbers():
    out = closed_form_sdof(100.0, np.array([4e8]), np.array([2.0 * 100.0 * 2000.0 * 0.1]))
    # ω_n = 2000 rad/s, ζ = 0.1: f_d = 2000√0.99/2π, δ = 0.2π/√0.99 (hand values)
    assert float(out["damped_frequency_Hz"][0]) == pytest.approx(316.71434, rel=1e-6)
    assert float(out["log_decrement"][0]) == pytest.approx(0.6314839, rel=1e-6)
