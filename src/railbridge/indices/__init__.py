"""Indicators computed from results: running safety, ride comfort, filters (DESIGN §3.8)."""

from railbridge.indices.comfort import STANDARD_GRAVITY, Axis, sperling_index, sperling_weight
from railbridge.indices.filters import lowpass
from railbridge.indices.safety import (
    derailment_factor,
    wheel_unloading_rate,
    wheelset_lateral_force,
    wheelset_lateral_force_limit_N,
)

__all__ = [
    "STANDARD_GRAVITY",
    "Axis",
    "derailment_factor",
    "lowpass",
    "sperling_index",
    "sperling_weight",
    "wheel_unloading_rate",
    "wheelset_lateral_force",
    "wheelset_lateral_force_limit_N",
]
