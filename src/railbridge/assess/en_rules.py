"""Eurocode rules of a railway bridge dynamic assessment (EN 1991-2:2003, EN 1990 Annex A2).

Small pure functions, SI units throughout (the code's mm and km/h are converted here). Each
docstring gives the equation and its clause. Out-of-range input raises ValueError.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from enum import StrEnum
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railbridge.indicators import (
    DECK_ACCELERATION_LIMIT_BALLASTED,
    DECK_ACCELERATION_LIMIT_DIRECT,
)
from railbridge.params.units import m_per_s

__all__ = [
    "DECK_ACCELERATION_MIN_HZ",
    "LM71_AXLE_LOAD_N",
    "LM71_AXLE_SPACING_M",
    "LM71_CONCENTRATED_ZONE_M",
    "LM71_DISTRIBUTED_N_PER_M",
    "LM71_N_AXLES",
    "TOTAL_TWIST_LIMIT_M_PER_3M",
    "TWIST_BASE_M",
    "TWIST_GAUGE_M",
    "BridgeMaterial",
    "LM71Layout",
    "MaintenanceRule",
    "TrackMaintenance",
    "UdlSegment",
    "additional_damping_ratio",
    "deck_acceleration_band_Hz",
    "deck_acceleration_limit_m_per_s2",
    "deflection_limit_m",
    "dynamic_enhancement",
    "en_damping_ratio",
    "lm71_midspan_layout",
    "maintenance_rule",
    "phi2",
    "phi3",
    "phi_irregularity",
    "resonance_speeds_m_per_s",
    "twist_limit_m_per_3m",
]


class BridgeMaterial(StrEnum):
    """Bridge type of EN 1991-2 Table 6.6."""

    STEEL = "steel"
    COMPOSITE = "composite"
    PRESTRESSED_CONCRETE = "prestressed_concrete"
    REINFORCED_CONCRETE = "reinforced_concrete"
    FILLER_BEAM = "filler_beam"


class TrackMaintenance(StrEnum):
    """Track maintenance standard of EN 1991-2 §6.4.5.2 and Annex C."""

    CAREFUL = "careful"
    STANDARD = "standard"


#: Table 6.6: ζ = base + slope (20 − L) % for L < 20 m, base % for L ≥ 20 m: (base, slope).
_TABLE_6_6 = {
    BridgeMaterial.STEEL: (0.5, 0.125),
    BridgeMaterial.COMPOSITE: (0.5, 0.125),
    BridgeMaterial.PRESTRESSED_CONCRETE: (1.0, 0.07),
    BridgeMaterial.REINFORCED_CONCRETE: (1.5, 0.07),
    BridgeMaterial.FILLER_BEAM: (1.5, 0.07),
}
#: Share of φ'' in the dynamic factor: 1 + φ' + φ''/2 (C.1, eq. 6.15) or 1 + φ' + φ'' (C.2).
_IRREGULARITY_SHARE = {TrackMaintenance.CAREFUL: 0.5, TrackMaintenance.STANDARD: 1.0}
#: Table A2.7: (highest line speed of the row in m/s, twist limit in m per 3 m).
_TABLE_A2_7 = ((m_per_s(120.0), 4.5e-3), (m_per_s(200.0), 3.0e-3), (math.inf, 1.5e-3))

TWIST_GAUGE_M = 1.435  # track gauge s over which the twist t is measured (Fig. A2.1)
TWIST_BASE_M = 3.0  # length over which the twist is measured
TOTAL_TWIST_LIMIT_M_PER_3M = 7.5e-3  # deck + track twist, EN 1990 A2.4.4.2.2(3)
#: Lowest upper frequency of the deck-acceleration band, EN 1990 A2.4.4.2.1(4).
DECK_ACCELERATION_MIN_HZ = 30.0

# LM71, EN 1991-2 §6.3.2 Fig. 6.1 (characteristic values, before α and Φ)
LM71_AXLE_LOAD_N = 250e3
LM71_AXLE_SPACING_M = 1.6
LM71_N_AXLES = 4
LM71_DISTRIBUTED_N_PER_M = 80e3
LM71_CONCENTRATED_ZONE_M = 6.4  # 0.8 + 3 × 1.6 + 0.8 m


def _positive(name: str, value: float, *, or_zero: bool = False) -> float:
    x = float(value)
    if not (math.isfinite(x) and (x > 0.0 or (or_zero and x == 0.0))):
        raise ValueError(
            f"{name} = {value!r}: must be a finite number {'>=' if or_zero else '>'} 0"
        )
    return x


def _choice(enum: type[StrEnum], name: str, value: str) -> StrEnum:
    try:
        return enum(value)
    except ValueError:
        allowed = ", ".join(repr(m.value) for m in enum)
        raise ValueError(f"{name} = {value!r}: must be one of {allowed}") from None


def en_damping_ratio(material: BridgeMaterial | str, span_length_m: float) -> float:
    """Lower limit of the damping ratio ζ, EN 1991-2 §6.4.6.3.1(1) Table 6.6.

    ζ [%] = ζ₀ + k (20 − L) for L < 20 m and ζ₀ for L ≥ 20 m, with (ζ₀, k) = (0.5, 0.125)
    for steel and composite, (1.0, 0.07) for prestressed concrete and (1.5, 0.07) for
    filler-beam and reinforced concrete bridges. Returned as a ratio (0.005, not 0.5 %).
    """
    base, slope = _TABLE_6_6[_choice(BridgeMaterial, "material", material)]
    length = _positive("span_length_m", span_length_m)
    return (base + slope * max(20.0 - length, 0.0)) / 100.0


def additional_damping_ratio(span_length_m: float) -> float:
    """Additional damping Δζ for vehicle–bridge interaction, EN 1991-2 §6.4.6.3.1(3) (6.13).

    Δζ [%] = (0.0187 L − 0.00064 L²) / (1 − 0.0441 L − 0.0044 L² + 0.000255 L³) for L < 30 m,
    0 for L ≥ 30 m; returned as a ratio, to add to ζ of Table 6.6 (ζ_total = ζ + Δζ, 6.12).
    It stands for the vehicle–bridge interaction and may be used with moving-force models
    only (a model with sprung vehicle masses already has the interaction). The numerator
    turns negative for 29.2 < L < 30 m (Δζ ≈ −0.002 %): clipped to 0 there.
    """
    length = _positive("span_length_m", span_length_m)
    if length >= 30.0:
        return 0.0
    num = 0.0187 * length - 0.00064 * length**2
    den = 1.0 - 0.0441 * length - 0.0044 * length**2 + 0.000255 * length**3
    return max(num / den, 0.0) / 100.0


def _dynamic_factor(length_m: float, a: float, b: float, upper: float) -> float:
    root = math.sqrt(_positive("determinant_length_m", length_m))
    if root <= 0.2:
        raise ValueError(
            f"determinant_length_m = {length_m!r}: must exceed 0.04 m (√LΦ = 0.2 is singular)"
        )
    return min(max(a / (root - 0.2) + b, 1.0), upper)


def phi2(determinant_length_m: float) -> float:
    """Dynamic factor Φ₂ for carefully maintained track, EN 1991-2 §6.4.5.2(2) eq. (6.4).

    Φ₂ = 1.44 / (√LΦ − 0.2) + 0.82, with 1.00 ≤ Φ₂ ≤ 1.67 (LΦ in m, Table 6.2).
    """
    return _dynamic_factor(determinant_length_m, 1.44, 0.82, 1.67)


def phi3(determinant_length_m: float) -> float:
    """Dynamic factor Φ₃ for standard maintenance, EN 1991-2 §6.4.5.2(3) eq. (6.5).

    Φ₃ = 2.16 / (√LΦ − 0.2) + 0.73, with 1.00 ≤ Φ₃ ≤ 2.00 (LΦ in m, Table 6.2).
    """
    return _dynamic_factor(determinant_length_m, 2.16, 0.73, 2.00)


class MaintenanceRule(NamedTuple):
    """What a track-maintenance standard sets in a dynamic assessment."""

    dynamic_factor: Callable[[float], float]  # Φ of LΦ (§6.4.5.2)
    dynamic_factor_name: str
    irregularity_label: str  # the share of φ'' added to 1 + φ'dyn


def maintenance_rule(maintenance: TrackMaintenance | str) -> MaintenanceRule:
    """Φ₂ and φ''/2 for carefully maintained track, Φ₃ and φ'' for standard maintenance
    (EN 1991-2 §6.4.5.2(2)–(3), Annex C; the whole φ'' with eq. (6.15) is this tool's
    conservative reading for standard maintenance, docs/assess.md)."""
    key = _choice(TrackMaintenance, "maintenance", maintenance)
    return _MAINTENANCE_RULES[key]


def phi_irregularity(
    determinant_length_m: float,
    first_frequency_Hz: float,
    speed_m_per_s: float,
    *,
    maintenance: TrackMaintenance | str = TrackMaintenance.CAREFUL,
) -> float:
    """Track-irregularity share of the dynamic factor, EN 1991-2 Annex C, used in §6.4.6.5(3).

    φ'' = α/100 [56 e^{−(LΦ/10)²} + 50 (LΦ n₀/80 − 1) e^{−(LΦ/20)²}], φ'' ≥ 0 (C.5), with
    α = v/22 for v ≤ 22 m/s and 1 above (C.6); n₀ is the first bending frequency of the
    loaded bridge. The dynamic factor adds φ''/2 for carefully maintained track (C.1, and
    eq. (6.15): 1 + φ'dyn + φ''/2) and φ'' for standard maintenance (C.2). **The value
    returned is that share: φ''/2 for "careful", φ'' for "standard".** Equation numbers are
    as recalled from the 2003 text (C.1/C.2 the combinations, C.3/C.4 φ' and K); the
    formula itself agrees with the brief it was written from.
    """
    share = _IRREGULARITY_SHARE[_choice(TrackMaintenance, "maintenance", maintenance)]
    length = _positive("determinant_length_m", determinant_length_m)
    n0 = _positive("first_frequency_Hz", first_frequency_Hz)
    alpha = min(_positive("speed_m_per_s", speed_m_per_s, or_zero=True) / 22.0, 1.0)
    bracket = 0.56 * math.exp(-((length / 10.0) ** 2)) + 0.50 * (
        length * n0 / 80.0 - 1.0
    ) * math.exp(-((length / 20.0) ** 2))
    return share * max(alpha * bracket, 0.0)


_MAINTENANCE_RULES = {
    TrackMaintenance.CAREFUL: MaintenanceRule(phi2, "Φ2", "φ''/2"),
    TrackMaintenance.STANDARD: MaintenanceRule(phi3, "Φ3", "φ''"),
}


def dynamic_enhancement(max_dynamic: ArrayLike, max_static: ArrayLike) -> NDArray | float:
    """Dynamic enhancement φ'dyn = |y_dyn|max / |y_stat|max − 1, EN 1991-2 §6.4.6.5(3) (6.14).

    Broadcasts like NumPy; NaN where max_static is 0. Not clipped: a negative value means
    the dynamic response stayed below the static one.
    """
    dyn, stat = np.broadcast_arrays(
        np.abs(np.asarray(max_dynamic, dtype=float)), np.abs(np.asarray(max_static, dtype=float))
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(stat > 0.0, dyn / stat - 1.0, np.nan)
    return out[()] if out.ndim == 0 else out


def deck_acceleration_limit_m_per_s2(ballasted: bool) -> float:
    """Peak deck acceleration limit, EN 1990 A2.4.4.2.1(4)P.

    3.5 m/s² for ballasted track, 5.0 m/s² for direct fastening (ballastless) track; the
    values are those of :mod:`railbridge.indicators`, their one home.
    """
    if not isinstance(ballasted, bool | np.bool_):
        raise TypeError(f"ballasted = {ballasted!r}: must be True or False")
    return DECK_ACCELERATION_LIMIT_BALLASTED if ballasted else DECK_ACCELERATION_LIMIT_DIRECT


def deck_acceleration_band_Hz(f1_Hz: float, f3_Hz: float) -> float:
    """Upper frequency of the deck-acceleration band, EN 1990 A2.4.4.2.1(4)P.

    max(30 Hz, 1.5 f₁, f₃), f₁ the first and f₃ the third vertical bending frequency.
    """
    f1 = _positive("f1_Hz", f1_Hz)
    f3 = _positive("f3_Hz", f3_Hz)
    if f3 < f1:
        raise ValueError(f"f3_Hz = {f3_Hz!r}: must not be below f1_Hz = {f1_Hz!r}")
    return max(DECK_ACCELERATION_MIN_HZ, 1.5 * f1, f3)


def twist_limit_m_per_3m(line_speed_m_per_s: float) -> float:
    """Deck twist limit t over 3 m, EN 1990 A2.4.4.2.2 Table A2.7 (gauge s = 1.435 m).

    V ≤ 120 km/h: 4.5 mm/3 m; 120 < V ≤ 200 km/h: 3.0 mm/3 m; V > 200 km/h: 1.5 mm/3 m.
    Returned in m (1.5e-3 for 1.5 mm).
    """
    v = _positive("line_speed_m_per_s", line_speed_m_per_s)
    return next(limit for upper, limit in _TABLE_A2_7 if v <= upper)


def deflection_limit_m(span_length_m: float) -> float:
    """Largest total vertical deflection, L/600, EN 1990 A2.4.4.2.3(1).

    To be compared with the deflection under LM71 (× Φ, with the classification factor α).
    """
    return _positive("span_length_m", span_length_m) / 600.0


def resonance_speeds_m_per_s(
    first_frequency_Hz: float, coach_length_m: float, *, max_order: int = 3
) -> NDArray:
    """Resonance speeds v_i = n₀ D / i, i = 1 … max_order, EN 1991-2 §6.4.4 eq. (6.9).

    n₀ the first natural frequency, D the regular axle-group spacing (coach length);
    EN considers i = 1, 2, 3 or 4. Returned in order of i (fastest first).
    """
    n0 = _positive("first_frequency_Hz", first_frequency_Hz)
    spacing = _positive("coach_length_m", coach_length_m)
    if isinstance(max_order, bool) or not isinstance(max_order, int | np.integer) or max_order < 1:
        raise ValueError(f"max_order = {max_order!r}: must be an integer >= 1")
    return n0 * spacing / np.arange(1, max_order + 1)


class UdlSegment(NamedTuple):
    """A uniformly distributed load of load_N_per_m from start_m to end_m."""

    start_m: float
    end_m: float
    load_N_per_m: float


class LM71Layout(NamedTuple):
    """Point loads (positions and forces) and distributed segments of one LM71 placement."""

    axle_positions_m: NDArray
    axle_loads_N: NDArray
    udl_segments: tuple[UdlSegment, ...]


def lm71_midspan_layout(
    span_start_m: float, span_end_m: float, *, alpha: float = 1.0
) -> LM71Layout:
    """LM71 placed for the largest mid-span deflection of a simply supported span (§6.3.2).

    The four 250 kN axles at mid-span ± 0.8 and ± 2.4 m, and 80 kN/m on the span outside the
    central 6.4 m zone, every load times the classification factor α (§6.3.2(3): 0.75, 0.83,
    0.91, 1.00, 1.10, 1.21, 1.33 or 1.46). The mid-span deflection influence line of a
    simply supported span is positive, symmetric and concave on the span, so the axle group
    does most centred and the distributed load belongs everywhere else on the span; it is
    zero beyond the supports, so the distributed load beyond the span's ends is left off
    (it adds nothing to that deflection). The span must be at least 6.4 m long.
    """
    start, end = float(span_start_m), float(span_end_m)
    if not (math.isfinite(start) and math.isfinite(end)) or end - start < LM71_CONCENTRATED_ZONE_M:
        raise ValueError(
            f"span {span_start_m!r} … {span_end_m!r} m: must be finite and at least "
            f"{LM71_CONCENTRATED_ZONE_M} m long"
        )
    factor = _positive("alpha", alpha)
    mid = 0.5 * (start + end)
    offsets = LM71_AXLE_SPACING_M * (np.arange(LM71_N_AXLES) - 0.5 * (LM71_N_AXLES - 1))
    loads = np.full(LM71_N_AXLES, factor * LM71_AXLE_LOAD_N)
    half_zone = 0.5 * LM71_CONCENTRATED_ZONE_M
    q = factor * LM71_DISTRIBUTED_N_PER_M
    segments = tuple(
        UdlSegment(a, b, q) for a, b in ((start, mid - half_zone), (mid + half_zone, end)) if b > a
    )
    return LM71Layout(mid + offsets, loads, segments)
