"""Beam on two bearings (seed §3): quasi-static amplitude and free-vibration frequency."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg

from railbridge.bearing.studies.compare import CompareSetup, run_compare
from railbridge.fem.planar_beam import uniform_planar_beam


@pytest.fixture(scope="module")
def result():
    return CompareSetup(), run_compare(CompareSetup())


def test_peak_displacement_is_the_complex_stiffness_quasi_static_amplitude(result):
    setup, ds = result
    f0, length, ei = setup.force_amplitude_N, setup.length_m, setup.bending_stiffness_N_m2
    beam = length**3 / (48 * ei)
    k_d = setup.bearing_stiffness_N_per_m * (1 - ds.damage_rate.values)
    eta = setup.loss_factor  # loop law at the excitation frequency: K_d (1 + iη)
    expected = {
        "linear": f0 * np.abs(beam + 1 / (2 * k_d)),
        "loop": f0 * np.abs(beam + 1 / (2 * k_d * (1 + 1j * eta))),
    }
    for law, amp in expected.items():
        # the start-up free vibration adds ≲0.6 % to the quasi-static peak
        np.testing.assert_allclose(ds.peak_displacement_B.sel(law=law), amp, rtol=1e-2)
    # the proposed law gives the smaller peaks (seed §3, Fig 10)
    assert np.all(ds.peak_displacement_B.sel(law="loop") < ds.peak_displacement_B.sel(law="linear"))


def test_linear_spectrum_peaks_at_the_first_mode_of_the_beam_on_springs(result):
    setup, ds = result
    k, m, _ = uniform_planar_beam(
        setup.bending_stiffness_N_m2,
        setup.mass_per_length_kg_per_m,
        setup.length_m,
        setup.n_elements,
    )
    k = k.copy()
    k[0, 0] += setup.bearing_stiffness_N_per_m
    k[-2, -2] += setup.bearing_stiffness_N_per_m
    f1 = np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True)[0]) / (2 * np.pi)
    spec = ds.acceleration_B_spectrum.sel(law="linear", damage_rate=0.0)
    freq = ds.frequency.values
    band = (freq > 1.0) & (freq < 20.0)
    f_peak = freq[band][np.argmax(spec.values[band])]
    # the FFT resolves frequency to 1/T = 0.2/(4π) ≈ 0.016 Hz
    assert f_peak == pytest.approx(f1, abs=2.0 / ds.time.values[-1])
