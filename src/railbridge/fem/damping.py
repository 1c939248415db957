r"""Rayleigh (proportional) damping, C = α M + β K.

The modal damping ratio of a mode of circular frequency ω is

.. math:: ζ(ω) = \frac{α}{2ω} + \frac{βω}{2},

so two target ratios ζ₁, ζ₂ at ω₁ < ω₂ fix

.. math:: α = \frac{2ω_1ω_2(ζ_1ω_2 - ζ_2ω_1)}{ω_2^2 - ω_1^2},\qquad
          β = \frac{2(ζ_2ω_2 - ζ_1ω_1)}{ω_2^2 - ω_1^2}

(Chopra, *Dynamics of Structures*, 4th ed. 2012, ch. 11). With ζ₁ = ζ₂ = ζ this is
α = 2ζω₁ω₂/(ω₁ + ω₂), β = 2ζ/(ω₁ + ω₂): modes between ω₁ and ω₂ get slightly less than ζ,
modes outside more. The bridge default (parameters.md §4) is 2 % on the first vertical mode
and the second vertical bending order (``structure.model`` picks them; with several spans the
first order is a band of one mode a span).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from numpy.typing import ArrayLike, NDArray

from railbridge.fem.modal import Modes

__all__ = [
    "first_modes_of_kind",
    "rayleigh_coefficients",
    "rayleigh_damping_ratio",
    "rayleigh_for_modes",
    "rayleigh_matrix",
]


def rayleigh_coefficients(
    omega_1_rad_per_s: float,
    omega_2_rad_per_s: float,
    damping_ratio_1: float,
    damping_ratio_2: float | None = None,
) -> tuple[float, float]:
    """α (1/s) and β (s) giving ζ₁ at ω₁ and ζ₂ at ω₂ (ζ₂ = ζ₁ unless given)."""
    w1, w2 = float(omega_1_rad_per_s), float(omega_2_rad_per_s)
    z1 = float(damping_ratio_1)
    z2 = z1 if damping_ratio_2 is None else float(damping_ratio_2)
    if not 0.0 < w1 < w2:
        raise ValueError(f"rayleigh_coefficients: need 0 < ω₁ < ω₂, got {w1:g}, {w2:g} rad/s")
    if not (0.0 <= z1 < 1.0 and 0.0 <= z2 < 1.0):
        raise ValueError("rayleigh_coefficients: damping ratios must be in [0, 1)")
    den = w2**2 - w1**2
    alpha = 2.0 * w1 * w2 * (z1 * w2 - z2 * w1) / den
    beta = 2.0 * (z2 * w2 - z1 * w1) / den
    if alpha < 0.0 or beta < 0.0:
        # A negative coefficient makes C indefinite: some modes would gain energy.
        raise ValueError(
            f"rayleigh_coefficients: targets give α = {alpha:.3g}, β = {beta:.3g}; "
            "a negative coefficient would make C indefinite"
        )
    return alpha, beta


def rayleigh_damping_ratio(
    omega_rad_per_s: ArrayLike, alpha_per_s: float, beta_s: float
) -> NDArray[np.float64]:
    """ζ(ω) = α/(2ω) + βω/2 of a proportional damping matrix."""
    w = np.asarray(omega_rad_per_s, dtype=np.float64)
    return alpha_per_s / (2.0 * w) + beta_s * w / 2.0


def rayleigh_matrix(
    mass: sp.sparray | sp.spmatrix,
    stiffness: sp.sparray | sp.spmatrix,
    alpha_per_s: float,
    beta_s: float,
) -> sp.csr_array:
    """C = α M + β K (CSR)."""
    return sp.csr_array(alpha_per_s * sp.csr_array(mass) + beta_s * sp.csr_array(stiffness))


def first_modes_of_kind(
    fractions: ArrayLike,
    count: int = 2,
    *,
    min_fraction: float = 0.5,
    eigenvalues_rad2_per_s2: ArrayLike | None = None,
    rigid_tol_rad2_per_s2: float = (2.0 * np.pi * 0.01) ** 2,
) -> NDArray[np.int64]:
    """Indices of the first ``count`` modes whose fraction (e.g. from
    :func:`railbridge.fem.modal.direction_fractions`) is at least ``min_fraction``.

    Modes are assumed in ascending order. When eigenvalues are given, rigid-body modes
    (λ below ``rigid_tol_rad2_per_s2``, default (2π·0.01 Hz)², far above round-off and far
    below any structural mode) are skipped.

    Raises
    ------
    ValueError
        If fewer than ``count`` modes qualify (compute more modes, or relax the fraction).
    """
    f = np.asarray(fractions, dtype=np.float64)
    ok = f >= min_fraction
    if eigenvalues_rad2_per_s2 is not None:
        ok &= np.asarray(eigenvalues_rad2_per_s2, dtype=np.float64) > rigid_tol_rad2_per_s2
    idx = np.flatnonzero(ok)
    if idx.size < count:
        raise ValueError(
            f"first_modes_of_kind: only {idx.size} of {f.size} modes have fraction ≥ "
            f"{min_fraction:g}, {count} wanted; compute more modes"
        )
    return idx[:count]


def rayleigh_for_modes(
    modes: Modes, fractions: ArrayLike, damping_ratio: float, *, min_fraction: float = 0.5
) -> tuple[float, float, NDArray[np.int64]]:
    """α, β giving ``damping_ratio`` on the first two (elastic) modes of a kind.

    Returns
    -------
    alpha_per_s, beta_s, mode_indices
    """
    lam = modes.eigenvalues_rad2_per_s2
    idx = first_modes_of_kind(fractions, 2, min_fraction=min_fraction, eigenvalues_rad2_per_s2=lam)
    w = modes.angular_frequencies_rad_per_s[idx]
    alpha, beta = rayleigh_coefficients(w[0], w[1], damping_ratio)
    return alpha, beta, idx
