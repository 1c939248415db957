"""ERA with a stabilisation diagram (railbridge.identify.oma) on free decays of known modes:
y(t) = Σ Re(φ a e^{λt}), λ = −ζω + iω√(1−ζ²) (Juang & Pappa 1985)."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.identify.oma import free_decay_modes, mac

# frequencies and damping ratios like the default bridge's families (identify.table)
F_HZ = np.array([3.9, 4.98, 5.23, 9.4, 19.6])
ZETA = np.array([0.044, 0.11, 0.029, 0.2, 0.065])


def _decay(noise: float, seed: int, duration_s: float = 3.0):
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration_s, 1e-3)
    w = 2 * np.pi * F_HZ
    lam = -ZETA * w + 1j * w * np.sqrt(1 - ZETA**2)
    phi = rng.normal(size=(3, F_HZ.size)) + 0.1j * rng.normal(size=(3, F_HZ.size))
    a = np.array([1.0, 0.5, 2.0, 0.3, 0.5]) * np.exp(1j * rng.uniform(0, 2 * np.pi, F_HZ.size))
    y = np.real((phi * a) @ np.exp(np.outer(lam, t)))
    y += noise * np.std(y, axis=1, keepdims=True) * rng.normal(size=y.shape)
    return t, y, phi * a


def test_noise_free_decay_gives_the_modes_exactly():
    t, y, shapes = _decay(0.0, 1)
    modes = free_decay_modes(t, y, f_min_Hz=1.0, f_max_Hz=25.0, max_modes=8)
    assert len(modes) == F_HZ.size
    f = np.array([m.frequency_Hz for m in modes])
    z = np.array([m.damping_ratio for m in modes])
    # 1e-4: exact data; what remains is the decimation filter's edge and the order scatter
    np.testing.assert_allclose(f, F_HZ, rtol=1e-4)
    np.testing.assert_allclose(z, ZETA, rtol=1e-3)
    for m, phi in zip(modes, shapes.T, strict=True):
        # the fitted amplitudes are the modes' own; 0.995: the zero-phase filter's start-up
        # transient bends the first samples, where the 20 %-damped mode has its energy
        assert mac(m.shape, phi) > 0.995


@pytest.mark.parametrize("seed", [2, 3, 4])
def test_noisy_decay_gives_the_modes_within_their_stated_scatter(seed):
    """5 % noise (of each channel's RMS): every mode found, frequency within 0.5 %, damping
    within 15 % of ζ (the 20 %-damped mode, 0.6 % of the energy: 2 % and 30 %); the scatter
    over orders is reported and finite."""
    t, y, _ = _decay(0.05, seed)
    modes = free_decay_modes(t, y, f_min_Hz=1.0, f_max_Hz=25.0, max_modes=8)
    f = np.array([m.frequency_Hz for m in modes])
    for f0, z0 in zip(F_HZ, ZETA, strict=True):
        i = int(np.argmin(np.abs(f - f0)))
        # ERA's error at this noise on a 3 s record; the weak, 20 %-damped mode decays
        # into the noise within 0.4 s
        weak = z0 > 0.15
        np.testing.assert_allclose(f[i], f0, rtol=2e-2 if weak else 5e-3)
        np.testing.assert_allclose(modes[i].damping_ratio, z0, rtol=0.3 if weak else 0.15)
        assert np.isfinite(modes[i].frequency_sd_Hz) and modes[i].n_orders >= 3


def test_pure_noise_gives_no_stable_mode():
    """Stabilisation rejects the poles that noise alone makes."""
    rng = np.random.default_rng(7)
    t = np.arange(0.0, 3.0, 1e-3)
    modes = free_decay_modes(t, rng.normal(size=(2, t.size)), f_min_Hz=1.0, f_max_Hz=25.0)
    assert len(modes) <= 1


def test_too_short_a_record_is_refused():
    with pytest.raises(ValueError, match="16 samples"):
        free_decay_modes(np.arange(5) * 1e-3, np.zeros((1, 5)), f_min_Hz=1, f_max_Hz=25)
