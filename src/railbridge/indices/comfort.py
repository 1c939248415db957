r"""Ride comfort: Sperling's index and carbody acceleration summaries (verification.md §6).

Sperling's ride index of one harmonic of amplitude A (cm/s²) at frequency f (Hz):

.. math:: W = 0.896\,\left(\frac{A^3 F(f)}{f}\right)^{1/10},

with the weighting F (vertical: 0.325 f² for f < 5.9 Hz, 400/f² for 5.9–20 Hz, 1 above;
lateral: 0.8 f² below 5.4 Hz, 650/f² for 5.4–26 Hz, 1 above). A signal's index combines its
spectral lines, W = (Σ W_i¹⁰)^{1/10} (GB/T 5599). The amplitudes come from the FFT of the
de-meaned record; lines between ``min_frequency_Hz`` (0.5 Hz) and ``max_frequency_Hz``
(40 Hz by default) count.
"""

from __future__ import annotations

from enum import StrEnum

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["STANDARD_GRAVITY", "Axis", "sperling_index", "sperling_weight"]

STANDARD_GRAVITY = 9.80665  # m/s², for accelerations reported in g


class Axis(StrEnum):
    """Direction of a carbody acceleration."""

    VERTICAL = "vertical"
    LATERAL = "lateral"


def sperling_weight(frequency_Hz: ArrayLike, axis: Axis) -> NDArray:
    """Sperling's frequency weighting F(f)."""
    f = np.asarray(frequency_Hz, dtype=float)
    if Axis(axis) is Axis.VERTICAL:
        return np.where(f < 5.9, 0.325 * f**2, np.where(f <= 20.0, 400.0 / f**2, 1.0))
    return np.where(f < 5.4, 0.8 * f**2, np.where(f <= 26.0, 650.0 / f**2, 1.0))


def sperling_index(
    acceleration_m_per_s2: ArrayLike,
    sample_interval_s: float,
    axis: Axis,
    *,
    min_frequency_Hz: float = 0.5,
    max_frequency_Hz: float = 40.0,
) -> float:
    """Sperling's index W of an acceleration record (module docstring)."""
    a = np.asarray(acceleration_m_per_s2, dtype=float)
    if a.ndim != 1 or a.size < 8:
        raise ValueError("need a 1-D record of at least 8 samples")
    n = a.size
    amp = 2.0 * np.abs(np.fft.rfft(a - a.mean())) / n * 100.0  # cm/s²
    f = np.fft.rfftfreq(n, sample_interval_s)
    keep = (f >= min_frequency_Hz) & (f <= max_frequency_Hz) & (amp > 0.0)
    w = 0.896 * (amp[keep] ** 3 * sperling_weight(f[keep], axis) / f[keep]) ** 0.1
    return float(np.sum(w**10) ** 0.1)
