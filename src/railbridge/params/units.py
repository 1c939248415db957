"""Speed units: scenarios and options give speeds in km/h (as users think of them); every
computation is in m/s. These two functions are the only places the factor 3.6 appears."""

from __future__ import annotations

__all__ = ["km_per_h", "m_per_s"]


def m_per_s(speed_km_per_h: float) -> float:
    """A speed in m/s from km/h: v / 3.6."""
    return speed_km_per_h / 3.6


def km_per_h(speed_m_per_s):
    """A speed (a number or an array) in km/h from m/s, v · 3.6: for display and for keys
    that are given in km/h."""
    return speed_m_per_s * 3.6
