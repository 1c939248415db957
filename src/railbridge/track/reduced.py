r"""The reduced track under wheels outside the FE rails, and the blend onto the FE rails.

Outside the FE window (:mod:`railbridge.structure.build`) each wheel runs on its own
single-degree-of-freedom rail support, vertically and laterally:

.. math:: m_e \ddot z + c_e \dot z + k_e z = -F

with k_e the static point stiffness of the FE rail on its rigid-base fasteners (computed by a
static FE solve, so both track models give the wheel the same static deflection), and m_e,
c_e those of the beam on elastic foundation, m_e = 2m'/β, c_e = 2c'/β (k' = k_f/s,
β = (k'/4EI)^{1/4}): the point receptance of an infinite rail at low frequency.

Blend: over ``blend_length_m`` at each end of the wheel range the wheel force F is shared,
α F on the FE rail and (1 − α) F on its SDOF, α = sin²(π s / 2L) rising from 0 to 1; the
wheel sees the rail displacement (1 − α) z + α w_FE − 2α(1 − α) F / k_e. The last term is a
series compliance that keeps the static compliance seen by the wheel exactly 1/k_e across
the blend, so no static hard spot appears where the wheel moves from one model to the other.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["RailSupport", "blend_weight", "boef_support"]


@dataclass(frozen=True)
class RailSupport:
    """SDOF rail support of one direction (SI units in the names)."""

    stiffness_N_per_m: float
    mass_kg: float
    damping_N_s_per_m: float


def boef_support(
    static_stiffness_N_per_m: float,
    rail_bending_stiffness_N_m2: float,
    rail_mass_per_length_kg_per_m: float,
    support_stiffness_per_length_N_per_m2: float,
    support_damping_per_length_N_s_per_m2: float,
) -> RailSupport:
    """Point support of a rail on an elastic foundation (module docstring)."""
    beta = (support_stiffness_per_length_N_per_m2 / (4.0 * rail_bending_stiffness_N_m2)) ** 0.25
    return RailSupport(
        stiffness_N_per_m=static_stiffness_N_per_m,
        mass_kg=2.0 * rail_mass_per_length_kg_per_m / beta,
        damping_N_s_per_m=2.0 * support_damping_per_length_N_s_per_m2 / beta,
    )


def blend_weight(x_m: ArrayLike, start_m: float, end_m: float, blend_length_m: float) -> NDArray:
    """α(x): 0 outside [start, end], sin² ramps of ``blend_length_m`` inside both ends, else 1."""
    x = np.asarray(x_m, dtype=float)
    if blend_length_m <= 0.0:
        return ((x >= start_m) & (x <= end_m)).astype(float)
    s = np.clip(np.minimum(x - start_m, end_m - x) / blend_length_m, 0.0, 1.0)
    return np.sin(0.5 * np.pi * s) ** 2
