r"""Tangential wheel–rail contact: Kalker's linear theory with Shen–Hedrick–Elkins saturation.

Linear creep forces on the wheel (Kalker 1967/1990; sign convention: a force opposes the
creepage, creepages defined as (wheel − rail) velocity at the contact / rolling speed):

.. math:: F_x = -G a b\, C_{11}\, \xi_x, \qquad
          F_y = -G a b\, C_{22}\, \xi_y - G (ab)^{3/2} C_{23}\, \varphi

with G the combined shear modulus, a, b the contact semi-axes (a along rolling) and ξ_x, ξ_y,
φ the longitudinal, lateral and spin creepages. The spin moment M_z is small at the tread and
is not modelled here (as in Zhai's TTB model); the lateral force keeps its spin term.

Saturation (Shen, Hedrick & Elkins 1983): with F = √(F_x² + F_y²) and x = F/(μN),

.. math:: F' = \mu N\,(x - x^2/3 + x^3/27)\ (x \le 3),\qquad F' = \mu N\ (x > 3),

and both components are scaled by F'/F.

Kalker coefficients: the table of verification.md §3 (Kalker 1990, Table E.3) for ν = 0,
0.25, 0.5; linear in the axis ratio, quadratic in ν through 1/C (which is close to linear in ν).
"""

from __future__ import annotations

import functools

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "kalker_coefficients",
    "linear_creep_forces",
    "saturate_she",
    "she_factor",
    "she_ratio",
]

# Axis ratios of the table: g = a/b for a ≤ b, then b/a for a > b (given as "b/a" rows).
_AB = np.array([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0])
_BA = np.array([0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1])
# Rows as listed in verification.md §3: C11(ν=0,.25,.5), C22(...), C23(...).
_TABLE = np.array(
    [
        [2.51, 3.31, 4.85, 2.51, 2.52, 2.53, 0.334, 0.473, 0.731],
        [2.59, 3.37, 4.81, 2.59, 2.63, 2.66, 0.483, 0.603, 0.809],
        [2.68, 3.44, 4.80, 2.68, 2.75, 2.81, 0.607, 0.715, 0.889],
        [2.78, 3.53, 4.82, 2.78, 2.88, 2.98, 0.720, 0.823, 0.977],
        [2.88, 3.62, 4.83, 2.88, 3.01, 3.14, 0.827, 0.929, 1.07],
        [2.98, 3.72, 4.91, 2.98, 3.14, 3.31, 0.930, 1.03, 1.18],
        [3.09, 3.81, 4.97, 3.09, 3.28, 3.48, 1.03, 1.14, 1.29],
        [3.19, 3.91, 5.05, 3.19, 3.41, 3.65, 1.13, 1.25, 1.40],
        [3.29, 4.01, 5.12, 3.29, 3.54, 3.82, 1.23, 1.36, 1.51],
        [3.40, 4.12, 5.20, 3.40, 3.67, 3.98, 1.33, 1.47, 1.63],
        [3.51, 4.22, 5.30, 3.51, 3.81, 4.16, 1.44, 1.59, 1.77],
        [3.65, 4.36, 5.42, 3.65, 3.99, 4.39, 1.58, 1.75, 1.94],
        [3.82, 4.54, 5.58, 3.82, 4.21, 4.67, 1.76, 1.95, 2.18],
        [4.06, 4.78, 5.80, 4.06, 4.50, 5.04, 2.01, 2.23, 2.50],
        [4.37, 5.10, 6.11, 4.37, 4.90, 5.56, 2.35, 2.62, 2.96],
        [4.84, 5.57, 6.57, 4.84, 5.48, 6.31, 2.88, 3.24, 3.70],
        [5.57, 6.34, 7.34, 5.57, 6.40, 7.51, 3.79, 4.32, 5.01],
        [6.96, 7.78, 8.82, 6.96, 8.14, 9.79, 5.72, 6.63, 7.89],
        [10.7, 11.7, 12.9, 10.7, 12.8, 16.0, 12.2, 14.6, 18.0],
    ]
)
# A monotone abscissa for the 19 rows: s = a/b on [0.1, 1], then 2 − b/a on (1, 1.9].
_S = np.concatenate([_AB, 2.0 - _BA])
_NU = np.array([0.0, 0.25, 0.5])


def _row_coordinate(a_over_b: NDArray) -> NDArray:
    g = np.asarray(a_over_b, dtype=float)
    return np.where(g <= 1.0, g, 2.0 - 1.0 / g)


def kalker_coefficients(a_over_b: ArrayLike, poisson_ratio: float) -> tuple[NDArray, ...]:
    """Kalker's C11, C22, C23 for axis ratio a/b and Poisson's ratio ν.

    Linear interpolation between the tabulated axis ratios (0.1 ≤ a/b ≤ 10), quadratic
    (Lagrange) interpolation of 1/C through ν = 0, 0.25, 0.5.

    Raises
    ------
    ValueError
        Outside 0.1 ≤ a/b ≤ 10 or 0 ≤ ν ≤ 0.5.
    """
    g = np.asarray(a_over_b, dtype=float)
    if np.any((g < 0.1 - 1e-12) | (g > 10.0 + 1e-9)):
        raise ValueError("a/b outside the table range 0.1..10")
    if not 0.0 <= poisson_ratio <= 0.5:
        raise ValueError("poisson_ratio outside 0..0.5")
    s = _row_coordinate(g)
    # Lagrange weights of ν on the three tabulated values
    nu = poisson_ratio
    w = np.array(
        [
            (nu - _NU[1]) * (nu - _NU[2]) / ((_NU[0] - _NU[1]) * (_NU[0] - _NU[2])),
            (nu - _NU[0]) * (nu - _NU[2]) / ((_NU[1] - _NU[0]) * (_NU[1] - _NU[2])),
            (nu - _NU[0]) * (nu - _NU[1]) / ((_NU[2] - _NU[0]) * (_NU[2] - _NU[1])),
        ]
    )
    out = []
    for j in range(3):
        inv = 1.0 / _TABLE[:, 3 * j : 3 * j + 3]  # (19, 3)
        inv_nu = inv @ w  # 1/C at this ν for every tabulated axis ratio
        out.append(1.0 / np.interp(s, _S, inv_nu))
    return tuple(out)


def linear_creep_forces(
    creepage_x: ArrayLike,
    creepage_y: ArrayLike,
    spin_per_m: ArrayLike,
    shear_modulus_Pa: float,
    semi_axis_a_m: ArrayLike,
    semi_axis_b_m: ArrayLike,
    c11: ArrayLike,
    c22: ArrayLike,
    c23: ArrayLike,
) -> tuple[NDArray, NDArray]:
    """Kalker's linear creep forces (F_x, F_y) on the wheel (module docstring)."""
    ab = np.asarray(semi_axis_a_m) * np.asarray(semi_axis_b_m)
    g = shear_modulus_Pa
    fx = -g * ab * np.asarray(c11) * np.asarray(creepage_x)
    fy = -g * ab * np.asarray(c22) * np.asarray(creepage_y) - g * ab**1.5 * np.asarray(
        c23
    ) * np.asarray(spin_per_m)
    return fx, fy


def _she(x: float) -> float:
    """F'/(μN) = x − x²/3 + x³/27 for x ≤ 3, else 1 (one home of the formula)."""
    return x - x**2 / 3.0 + x**3 / 27.0 if x <= 3.0 else 1.0


#: :func:`she_factor` of one value, compiled, for the compiled contact kernels.
she_ratio = numba.njit(cache=True)(_she)


@functools.cache
def _she_ufunc() -> np.ufunc:
    # built on first use: a vectorize with signatures compiles (or loads) when it is made,
    # which at import would cost every command ≈ 0.5 s
    return numba.vectorize(["float64(float64)"], cache=True)(_she)


def she_factor(x: ArrayLike) -> NDArray:
    """Shen–Hedrick–Elkins saturated ratio F'/(μN) as a function of x = F/(μN) ≥ 0."""
    return np.asarray(_she_ufunc()(np.asarray(x, dtype=float)))


def saturate_she(
    force_x_N: ArrayLike, force_y_N: ArrayLike, normal_force_N: ArrayLike, friction: float
) -> tuple[NDArray, NDArray]:
    """Scale linear creep forces by the Shen–Hedrick–Elkins law (zero when N ≤ 0)."""
    fx = np.asarray(force_x_N, dtype=float)
    fy = np.asarray(force_y_N, dtype=float)
    limit = friction * np.maximum(np.asarray(normal_force_N, dtype=float), 0.0)
    f = np.hypot(fx, fy)
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(limit > 0.0, f / limit, 0.0)
        scale = np.where(f > 0.0, limit * she_factor(x) / f, 0.0)
    scale = np.where(limit > 0.0, scale, 0.0)
    return fx * scale, fy * scale
