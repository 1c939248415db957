r"""Normal wheel–rail contact: Zhai's nonlinear Hertz law and the Hertz contact ellipse.

Normal force (Zhai, *Vehicle–Track Coupled Dynamics*, 2020, §2.4):

.. math:: P = \left(\frac{\delta}{G}\right)^{3/2}\ (\delta > 0), \qquad P = 0\ (\delta \le 0),

with δ the elastic compression at the contact and G the contact constant (m/N^(2/3)),
G = 4.57e-8 R^(−0.149) for a conical tread and 3.86e-8 R^(−0.115) for a worn tread, R the
wheel radius in m (parameters.md §1).

Contact ellipse (Hertz; Johnson, *Contact Mechanics*, 1985, §4.2): for relative curvatures
A (rolling direction) and B (lateral), cos θ = |B − A|/(A + B); the semi-axes are

.. math:: a = m \left[\frac{3 N (1-\nu^2)}{2 E (A+B)}\right]^{1/3},\quad
          b = n \left[\frac{3 N (1-\nu^2)}{2 E (A+B)}\right]^{1/3}

for wheel and rail of the same material, with m, n from the complete elliptic integrals K(e),
E(e) of the ellipse's eccentricity e: B/A = [E(e)/(1 − e²) − K(e)] / [K(e) − E(e)] (a along
the direction of the smaller curvature), m = [2E(e)/(π(1 − e²))]^{1/3}, n = m √(1 − e²).
"""

from __future__ import annotations

import functools
from enum import StrEnum

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq
from scipy.special import ellipe, ellipk

__all__ = [
    "TreadKind",
    "contact_ellipse",
    "hertz_approach",
    "hertz_coefficients",
    "hertz_constant",
    "hertz_force",
    "hertz_point",
    "hertz_stiffness",
]


class TreadKind(StrEnum):
    """Wheel tread for Zhai's contact constant."""

    CONICAL = "conical"
    WORN = "worn"


def hertz_constant(wheel_radius_m: ArrayLike, tread: TreadKind = TreadKind.CONICAL) -> NDArray:
    """Zhai's contact constant G in m/N^(2/3) (parameters.md §1)."""
    r = np.asarray(wheel_radius_m, dtype=float)
    if np.any(r <= 0.0):
        raise ValueError("wheel radius must be > 0")
    if TreadKind(tread) is TreadKind.CONICAL:
        return 4.57e-8 * r**-0.149
    return 3.86e-8 * r**-0.115


def _hertz(compression_m: float, contact_constant: float) -> float:
    """P = (δ/G)^{3/2} for δ > 0, else 0 (one wheel; the one home of the formula)."""
    return (compression_m / contact_constant) ** 1.5 if compression_m > 0.0 else 0.0


#: :func:`hertz_force` of one wheel, compiled, for the compiled contact kernels.
hertz_point = numba.njit(cache=True)(_hertz)


@functools.cache
def _hertz_ufunc() -> np.ufunc:
    # built on first use, not at import (see railbridge.contact.creep._she_ufunc)
    return numba.vectorize(["float64(float64, float64)"], cache=True)(_hertz)


def hertz_force(compression_m: ArrayLike, contact_constant: ArrayLike) -> NDArray:
    """Normal force P = (δ/G)^{3/2} for δ > 0, zero when the wheel lifts off."""
    return np.asarray(
        _hertz_ufunc()(np.asarray(compression_m, dtype=float), np.asarray(contact_constant, float))
    )


def hertz_approach(force_N: ArrayLike, contact_constant: ArrayLike) -> NDArray:
    """Compression δ = G P^{2/3} under a normal force P ≥ 0 (inverse of :func:`hertz_force`)."""
    p = np.asarray(force_N, dtype=float)
    if np.any(p < 0.0):
        raise ValueError("normal force must be >= 0")
    return np.asarray(contact_constant) * p ** (2.0 / 3.0)


def hertz_stiffness(force_N: ArrayLike, contact_constant: ArrayLike) -> NDArray:
    """Tangent stiffness dP/dδ = 1.5 P^{1/3} / G at normal force P."""
    return 1.5 * np.asarray(force_N, dtype=float) ** (1.0 / 3.0) / np.asarray(contact_constant)


def _eccentricity_squared(cos_theta: float) -> float:
    """e² of the contact ellipse for cos θ = (B − A)/(A + B), B ≥ A."""

    def residual(e2: float) -> float:
        k, e = ellipk(e2), ellipe(e2)
        b_over_a = (e / (1.0 - e2) - k) / (k - e)
        return (b_over_a - 1.0) / (b_over_a + 1.0) - cos_theta

    lo, hi = 1e-8, 1.0 - 1e-15  # below 1e-8, K − E loses all digits: the ellipse is a circle
    if residual(lo) >= 0.0:
        return 0.0
    return brentq(residual, lo, hi, xtol=1e-15, rtol=1e-14)


def hertz_coefficients(theta_rad: ArrayLike) -> tuple[NDArray, NDArray]:
    """Hertz coefficients m, n of the contact ellipse for the angle θ (0 < θ ≤ π/2)."""
    theta = np.atleast_1d(np.asarray(theta_rad, dtype=float))
    if np.any((theta <= 0.0) | (theta > np.pi / 2 + 1e-12)):
        raise ValueError("theta must lie in (0, pi/2]")
    e2 = np.array([_eccentricity_squared(float(np.cos(t))) for t in theta.ravel()])
    m = (2.0 * ellipe(e2) / (np.pi * (1.0 - e2))) ** (1.0 / 3.0)
    n = m * np.sqrt(1.0 - e2)
    return m.reshape(theta.shape), n.reshape(theta.shape)


def contact_ellipse(
    normal_force_N: float,
    curvature_rolling_per_m: float,
    curvature_lateral_per_m: float,
    youngs_modulus_Pa: float = 2.059e11,
    poisson_ratio: float = 0.3,
) -> tuple[float, float]:
    """Semi-axes (a along rolling, b lateral) of the Hertz ellipse, wheel and rail of one steel.

    ``curvature_*`` are the relative curvatures A and B (half the sums of the principal
    curvatures of the two bodies, 1/m).
    """
    a_c, b_c = curvature_rolling_per_m, curvature_lateral_per_m
    if a_c <= 0.0 or b_c <= 0.0 or normal_force_N < 0.0:
        raise ValueError("curvatures must be > 0 and the normal force >= 0")
    cos_theta = abs(b_c - a_c) / (a_c + b_c)
    theta = float(np.arccos(min(cos_theta, 1.0)))
    m, n = hertz_coefficients(max(theta, 1e-9))
    scale = (
        3.0 * normal_force_N * (1.0 - poisson_ratio**2) / (2.0 * youngs_modulus_Pa * (a_c + b_c))
    ) ** (1.0 / 3.0)
    major, minor = float(m[0]) * scale, float(n[0]) * scale
    # the major axis lies along the direction of the smaller relative curvature
    return (major, minor) if a_c <= b_c else (minor, major)
