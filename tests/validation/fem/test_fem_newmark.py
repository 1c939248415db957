"""Newmark average acceleration: period elongation (verification.md §4) and 2nd-order accuracy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railbridge.bearing.studies.impact import free_vibration_peaks
from railbridge.fem.newmark import newmark_linear


def _step_response_period(omega_dt: float, n_periods: int = 30) -> float:
    omega = 2 * math.pi
    dt = omega_dt / omega
    n = math.ceil(n_periods / dt)
    load = np.ones((n + 1, 1))  # a step force on k = ω², m = 1: u = (1 − cos ωt)/ω²
    hist = newmark_linear(np.eye(1), np.zeros((1, 1)), np.eye(1) * omega**2, load, dt)
    t_pk, _ = free_vibration_peaks(
        hist.time_s, hist.displacement[:, 0, 0], hist.velocity[:, 0, 0], 0.0
    )
    return float((t_pk[-1] - t_pk[0]) / (t_pk.size - 1))


@pytest.mark.parametrize(
    ("omega_dt", "elongation"), [(0.1, 8.328e-4), (0.3, 7.456e-3), (0.5, 2.050e-2)]
)
def test_period_elongation_matches_reference(omega_dt, elongation):
    period = _step_response_period(omega_dt)
    # reference values are given to 4 digits; peak timing by linear interpolation adds O(Δt²)
    assert period - 1.0 == pytest.approx(elongation, rel=5e-3)


def test_second_order_convergence():
    omega = 2 * math.pi
    errors = []
    for dt in (0.02, 0.01, 0.005):
        n = round(2.0 / dt)
        hist = newmark_linear(
            np.eye(1), np.zeros((1, 1)), np.eye(1) * omega**2, np.ones((n + 1, 1)), dt
        )
        exact = (1 - np.cos(omega * hist.time_s)) / omega**2
        errors.append(np.max(np.abs(hist.displacement[:, 0, 0] - exact)))
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    # the scheme is second order: observed order 2 within the asymptotic-range drift
    np.testing.assert_allclose(order, 2.0, atol=0.05)
