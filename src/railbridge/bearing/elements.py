"""Bearing element records: what the bridge model turns into spring–damper elements.

:func:`bearing_elements` combines the ``[bearings]`` parameters, the bridge geometry, the
``[[damage]]`` entries and the loop law's reference frequency into one frozen
:class:`BearingElement` per bearing and span, with stiffness and damping per direction
(zero in free directions).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.bearing.law_objects import LawParameters, bearing_law
from railbridge.bearing.laws import damaged_stiffness
from railbridge.bearing.types import (
    RESTRAINED,
    BearingType,
    Direction,
    GirderEnd,
    bearing_positions,
    damage_case,
)
from railbridge.params.scenario import (
    BearingsConfig,
    BridgeConfig,
    DamageEntry,
    ReferenceFrequencyMode,
)

__all__ = [
    "BearingElement",
    "BearingSet",
    "bearing_elements",
    "bearing_set",
    "direction_damping",
    "reference_frequency",
]

_AXES = (Direction.X, Direction.Y, Direction.Z)


@dataclass(frozen=True)
class BearingElement:
    """One bearing of one span, as linear spring–dampers in x, y, z (zero where free)."""

    span: int
    bearing: BearingType
    end: GirderEnd
    lateral_offset_m: float
    restrained: tuple[bool, bool, bool]
    damage_rate: tuple[float, float, float]
    stiffness_N_per_m: tuple[float, float, float]
    damping_N_s_per_m: tuple[float, float, float]
    friction_coefficient: float

    @property
    def label(self) -> str:
        """A label such as ``span1.fixed``."""
        return f"span{self.span}.{self.bearing.value}"


def reference_frequency(
    bearings: BearingsConfig, speed_m_per_s: float, car_length_m: float
) -> float:
    r"""Circular frequency ω of the loop law's reference loop (rad/s).

    ``car_passage`` (default): the dominant loading frequency of a train of cars of length
    L_car at speed v, :math:`\omega = 2\pi v / L_\text{car}` (≈ 24.7 rad/s, 3.9 Hz for the
    default 350 km/h and 24.775 m); ``fixed``: the given value.
    """
    if bearings.reference_frequency_mode is ReferenceFrequencyMode.FIXED:
        assert bearings.reference_frequency_rad_per_s is not None  # checked by the record
        return bearings.reference_frequency_rad_per_s
    return 2.0 * math.pi * speed_m_per_s / car_length_m


def _law_parameters(
    bearings: BearingsConfig,
    direction: Direction,
    damage_rate: float,
    frequency_rad_per_s: float,
) -> LawParameters:
    """The damping-law parameters of one direction, the loop law's variants resolved.

    ``damaged_loss_factor`` wins in a damaged direction; otherwise a measured loop in this
    direction, if any, replaces the loss factor. Laws other than the loop law ignore both.
    """
    if damage_rate > 0.0 and bearings.damaged_loss_factor is not None:
        return LawParameters(
            loss_factor=bearings.damaged_loss_factor,
            frequency_rad_per_s=frequency_rad_per_s,
            slope_angle_deg=bearings.slope_angle_deg,
        )
    loops = bearings.measured_loop
    return LawParameters(
        loss_factor=bearings.loss_factor,
        frequency_rad_per_s=frequency_rad_per_s,
        slope_angle_deg=bearings.slope_angle_deg,
        measured_loop=getattr(loops, direction.name.lower()) if loops is not None else None,
        damage_rate=damage_rate,
    )


def direction_damping(
    bearings: BearingsConfig,
    direction: Direction,
    damage_rate: float,
    frequency_rad_per_s: float,
) -> tuple[float, float]:
    """Stiffness and damping of one restrained direction under the configured law.

    Loop law: C = η K_d / ω with η the loss factor (``damaged_loss_factor`` in a damaged
    direction when given). A measured loop (A, ω_m, d_m) in this direction replaces η by its
    own loss factor η₀ = A / (π K₀ d_m²) and ω by ω_m, i.e. C = (1 − μ) A / (π ω_m d_m²).

    Returns
    -------
    stiffness_N_per_m, damping_N_s_per_m
    """
    k0 = bearings.stiffness_N_per_m[direction]
    k_d = float(damaged_stiffness(k0, damage_rate))
    parameters = _law_parameters(bearings, direction, damage_rate, frequency_rad_per_s)
    return k_d, float(bearing_law(bearings.law).damping(k_d, parameters))


def bearing_elements(
    bearings: BearingsConfig,
    bridge: BridgeConfig,
    damage: Sequence[DamageEntry],
    frequency_rad_per_s: float,
) -> tuple[BearingElement, ...]:
    """All bearings of the bridge, span by span, with damage applied.

    Parameters
    ----------
    bearings, bridge, damage
        The scenario's ``[bearings]``, ``[bridge]`` and ``[[damage]]`` records.
    frequency_rad_per_s
        Reference circular frequency of the loop law (:func:`reference_frequency`).

    Raises
    ------
    ValueError
        If a damage entry names a span beyond ``bridge.n_spans``.
    """
    rates = np.zeros((bridge.n_spans, len(BearingType), 3))
    types = list(BearingType)
    for entry in damage:
        if not 1 <= entry.span <= bridge.n_spans:
            raise ValueError(f"damage span {entry.span}; allowed: 1..{bridge.n_spans}")
        bearing, direction = damage_case(entry.case)
        rates[entry.span - 1, types.index(bearing), direction] = entry.rate
    elements = []
    for span in range(1, bridge.n_spans + 1):
        for pos in bearing_positions(bridge.bearing_half_spacing_m, bridge.track_offset_m):
            restrained = tuple(axis in RESTRAINED[pos.bearing] for axis in _AXES)
            mu = tuple(float(v) for v in rates[span - 1, types.index(pos.bearing)])
            k = [0.0, 0.0, 0.0]
            c = [0.0, 0.0, 0.0]
            for axis in _AXES:
                if restrained[axis]:
                    k[axis], c[axis] = direction_damping(
                        bearings, axis, mu[axis], frequency_rad_per_s
                    )
            elements.append(
                BearingElement(
                    span=span,
                    bearing=pos.bearing,
                    end=pos.end,
                    lateral_offset_m=pos.lateral_offset_m,
                    restrained=restrained,  # type: ignore[arg-type]
                    damage_rate=mu,  # type: ignore[arg-type]
                    stiffness_N_per_m=tuple(k),  # type: ignore[arg-type]
                    damping_N_s_per_m=tuple(c),  # type: ignore[arg-type]
                    friction_coefficient=bearings.friction_coefficient,
                )
            )
    return tuple(elements)


@dataclass(frozen=True)
class BearingSet:
    """Every bearing of the bridge at one loading frequency: the elements, and per spring
    (each restrained direction of each element, in element order) its label, stiffness and
    damping — what the structure assembles and what a modal path updates."""

    elements: tuple[BearingElement, ...]
    reference_frequency_rad_per_s: float

    def _per_spring(self, values) -> NDArray:
        return np.array(
            [v[a] for el, v in zip(self.elements, values, strict=True) for a in range(3)
             if el.restrained[a]]
        )  # fmt: skip

    @property
    def labels(self) -> tuple[str, ...]:
        """``span1.fixed.z`` and the like, one per spring."""
        return tuple(
            f"{el.label}.{'xyz'[a]}" for el in self.elements for a in range(3) if el.restrained[a]
        )

    @property
    def stiffness_N_per_m(self) -> NDArray:
        """Stiffness per spring (damage applied)."""
        return self._per_spring([el.stiffness_N_per_m for el in self.elements])

    @property
    def damping_N_s_per_m(self) -> NDArray:
        """Damping per spring (the law at the reference frequency)."""
        return self._per_spring([el.damping_N_s_per_m for el in self.elements])


def bearing_set(
    bearings: BearingsConfig,
    bridge: BridgeConfig,
    damage: Sequence[DamageEntry],
    speed_m_per_s: float,
    car_length_m: float,
) -> BearingSet:
    """The bearings of a bridge under a train of cars ``car_length_m`` long at a speed
    (:func:`reference_frequency`, :func:`bearing_elements`)."""
    omega = reference_frequency(bearings, speed_m_per_s, car_length_m)
    return BearingSet(bearing_elements(bearings, bridge, damage, omega), omega)
