"""Signal filters applied before indicators are read (stated in the result attributes)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["lowpass"]


def lowpass(
    signal: ArrayLike, sample_interval_s: float, cutoff_Hz: float, order: int = 4
) -> NDArray:
    """Zero-phase Butterworth low-pass along the last axis (``scipy.signal.sosfiltfilt``).

    Used, for example, for deck accelerations (EN 1990 A2.4.4.2.1 considers frequencies up to
    max(30 Hz, 1.5 f₁, f₃)). A cutoff at or above the Nyquist frequency returns the signal.
    """
    # imported here: scipy.signal costs ≈ 0.9 s, which every command that only reads the
    # indicator registry (scenario check, --help) would otherwise pay
    from scipy.signal import butter, sosfiltfilt

    x = np.asarray(signal, dtype=float)
    nyquist = 0.5 / sample_interval_s
    if cutoff_Hz <= 0.0:
        raise ValueError("cutoff_Hz must be > 0")
    if cutoff_Hz >= nyquist:
        return x.copy()
    sos = butter(order, cutoff_Hz / nyquist, output="sos")
    return sosfiltfilt(sos, x, axis=-1)
