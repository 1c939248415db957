r"""One object per bearing damping law, and the one table that maps a :class:`BearingLaw` to it.

Every place that needs the damping coefficient C of a (damaged) bearing — the bridge's bearing
elements and the three bearing studies — looks its law up with :func:`bearing_law` and calls
its :meth:`~DampingLaw.damping`, so the choice "which formula belongs to which law" is made
here only. The formulas themselves are the pure kernels of :mod:`railbridge.bearing.laws`.

Each law takes the same :class:`LawParameters` record and reads only what it needs:

* loop law: C = η K_d / ω (loss factor η, reference frequency ω), or, for a measured loop of
  the intact bearing, C = (1 − μ) A / (π ω_m d_m²);
* slope-angle law: C = (1 + K_d tan α) / (tan² α − 1) (slope angle α);
* linear law: C = 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from railbridge.bearing.laws import loop_damping, loss_factor_damping, slope_angle_damping
from railbridge.params.scenario import BearingLaw, MeasuredLoop

__all__ = [
    "BEARING_LAWS",
    "DampingLaw",
    "LawParameters",
    "LinearLaw",
    "LoopLaw",
    "SlopeAngleLaw",
    "bearing_law",
]


@dataclass(frozen=True)
class LawParameters:
    """Everything a damping law may read; each law ignores the fields it does not use.

    Parameters
    ----------
    loss_factor
        Loss factor η of the loop law.
    frequency_rad_per_s
        Reference circular frequency ω of the loop law (an array broadcasts against the
        stiffness, e.g. one natural frequency per damage rate).
    slope_angle_deg
        Slope angle α of the slope-angle law, in degrees (required by that law only).
    measured_loop
        A measured loop (A, ω_m, d_m) of the intact bearing; when given, the loop law takes
        its damping from it instead of from η and ω.
    damage_rate
        Damage rate μ, used only to scale the damping of a measured loop.
    """

    loss_factor: ArrayLike
    frequency_rad_per_s: ArrayLike
    slope_angle_deg: float | None = None
    measured_loop: MeasuredLoop | None = None
    damage_rate: ArrayLike = 0.0


class DampingLaw(Protocol):
    """A bearing damping law: damaged stiffness K_d in, damping coefficient C out."""

    def damping(self, stiffness_N_per_m: ArrayLike, parameters: LawParameters) -> NDArray:
        """Damping coefficient C (N s/m) for damaged stiffness K_d, vectorised over K_d."""
        ...


@dataclass(frozen=True)
class LoopLaw:
    """Energy equivalence with an elliptical hysteresis loop (seed eq 2), the default law."""

    def damping(self, stiffness_N_per_m: ArrayLike, parameters: LawParameters) -> NDArray:
        r"""C = η K_d / ω; with a measured loop, :math:`C = (1 - \mu) A / (\pi \omega_m d_m^2)`.

        A measured loop fixes the intact bearing's damping C₀; damage scales it by (1 − μ),
        which keeps the loop's loss factor, as the loss-factor form does.
        """
        loop = parameters.measured_loop
        if loop is None:
            return loss_factor_damping(
                parameters.loss_factor, stiffness_N_per_m, parameters.frequency_rad_per_s
            )
        intact = loop_damping(loop.area_J, loop.frequency_rad_per_s, loop.amplitude_m)
        return (1.0 - np.asarray(parameters.damage_rate, dtype=float)) * intact


@dataclass(frozen=True)
class SlopeAngleLaw:
    """The seed's slope-angle closed form, taken literally (seed eqs 9–13)."""

    def damping(self, stiffness_N_per_m: ArrayLike, parameters: LawParameters) -> NDArray:
        """C = (1 + K_d tan α) / (tan² α − 1).

        Raises
        ------
        ValueError
            If no slope angle is given.
        """
        if parameters.slope_angle_deg is None:
            raise ValueError("the slope-angle law needs slope_angle_deg")
        return slope_angle_damping(stiffness_N_per_m, math.radians(parameters.slope_angle_deg))


@dataclass(frozen=True)
class LinearLaw:
    """No damping: the "traditional linear model" the seed compares against (seed eq 14)."""

    def damping(self, stiffness_N_per_m: ArrayLike, parameters: LawParameters) -> NDArray:
        """C = 0, shaped like the stiffness."""
        return np.zeros_like(np.asarray(stiffness_N_per_m, dtype=float))


#: The one place where a :class:`BearingLaw` choice becomes a damping formula.
BEARING_LAWS: dict[BearingLaw, DampingLaw] = {
    BearingLaw.LOOP: LoopLaw(),
    BearingLaw.SLOPE_ANGLE: SlopeAngleLaw(),
    BearingLaw.LINEAR: LinearLaw(),
}


def bearing_law(law: BearingLaw | str) -> DampingLaw:
    """The damping law object of ``law`` (a :class:`BearingLaw` or its value).

    Raises
    ------
    ValueError
        If ``law`` names no bearing law.
    """
    return BEARING_LAWS[BearingLaw(law)]
