r"""Wheel–rail forces of a wheelset from its motion relative to the rails (DESIGN §3.5).

Geometry — equivalent-conicity model with rail cant: for a wheelset displaced y relative to
the track (rail mean lateral position), the rolling radii are r_{L,R} = r₀ ± λ y and the
contact angles δ_{L,R} = δ₀ ± ε y, with λ the equivalent conicity, δ₀ the nominal contact
angle (the 1:40 rail cant, 0.025 rad, for a 1:40 tread) and ε the contact-angle gradient
(0 for a purely conical tread). A flange contact beyond the flange clearance c is a stiff
lateral spring k_f (|y| − c) on the flanging wheel.

Normal force: Zhai's Hertz law N = (δ_c/G)^{3/2} of the compression δ_c (zero in flight).

Creepages (Garg & Dukkipati 1984; Knothe & Stichel 2017, ch. 7), with v the speed, b the
half distance of the rolling circles, ψ the yaw relative to the track and the dotted
quantities relative velocities of the contact points:

.. math::
   \xi_{x,L} = -\frac{\lambda y}{r_0} - \frac{b\dot\psi + r_0\dot\beta}{v},\quad
   \xi_{x,R} = +\frac{\lambda y}{r_0} + \frac{b\dot\psi - r_0\dot\beta}{v},\quad
   \xi_y = \frac{\dot y_c}{v} - \psi,\quad
   \varphi_{L,R} = \frac{\dot\psi}{v} \mp \frac{\delta_{L,R}}{r_0}

(β̇ the perturbation of the wheelset's spin, ẏ_c the contact point's lateral velocity
relative to the rail). Creep forces by Kalker's linear theory with the contact ellipse of
Hertz, saturated by Shen–Hedrick–Elkins (:mod:`railbridge.contact.creep`).

Forces on the wheel in track axes (small angles): lateral F_y = F_{y,c} ∓ N δ (the normal
force leans inward on the tread), vertical N; the rail receives the opposite.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import NDArray

from railbridge.contact.creep import kalker_coefficients, she_ratio
from railbridge.contact.hertz import contact_ellipse, hertz_point

__all__ = [
    "WheelRailForces",
    "WheelRailLaw",
    "law_constants",
    "reference_constants",
    "wheel_force",
    "wheelset_forces",
]


@dataclass(frozen=True)
class WheelRailLaw:
    """Constants of the wheel–rail law (SI units in the names)."""

    wheel_radius_m: float
    half_gauge_m: float  # b, half distance of the rolling circles
    hertz_constant_m_per_N23: float
    equivalent_conicity: float
    contact_angle_rad: float
    contact_angle_gradient_per_m: float
    flange_clearance_m: float
    flange_stiffness_N_per_m: float
    friction_coefficient: float
    youngs_modulus_Pa: float = 2.059e11
    poisson_ratio: float = 0.28
    rail_head_radius_m: float = 0.3

    def creep_constants(self, normal_force_N: float) -> tuple[float, float, float, float]:
        """(f11, f22, f23, exponent): G ab C_ij at ``normal_force_N``; ab ∝ N^{2/3}.

        Curvatures: A = 1/(2 r₀) along rolling, B = 1/(2 R_head) across (conical tread).
        """
        a_c = 1.0 / (2.0 * self.wheel_radius_m)
        b_c = 1.0 / (2.0 * self.rail_head_radius_m)
        a, b = contact_ellipse(normal_force_N, a_c, b_c, self.youngs_modulus_Pa, self.poisson_ratio)
        c11, c22, c23 = (float(c) for c in kalker_coefficients(a / b, self.poisson_ratio))
        g = self.youngs_modulus_Pa / (2.0 * (1.0 + self.poisson_ratio))
        ab = a * b
        return g * ab * c11, g * ab * c22, g * ab**1.5 * c23, ab


@dataclass(frozen=True)
class WheelRailForces:
    """Per wheel (…, 2) arrays, [left, right]; forces on the *rail* in track axes."""

    normal_N: NDArray  # N ≥ 0, also the vertical force P the wheel puts on the rail
    lateral_on_rail_N: NDArray  # Q, +y to the left
    longitudinal_on_rail_N: NDArray
    flange_N: NDArray


def wheelset_forces(
    law: WheelRailLaw,
    reference: tuple[float, float, float, float],
    compression_m: NDArray,
    y_rel_m: NDArray,
    ydot_contact_rel_m_per_s: NDArray,
    yaw_rad: NDArray,
    yaw_rate_rad_per_s: NDArray,
    spin_rate_rad_per_s: NDArray,
    speed_m_per_s: float,
) -> WheelRailForces:
    """Forces at both wheels of every wheelset (module docstring).

    Parameters
    ----------
    reference
        (f11, f22, f23, N_ref) from :func:`reference_constants`: Kalker's coefficients times
        G ab at the reference load N_ref, reused by scaling with (N/N_ref)^{2/3} (the Hertz
        ellipse's ab grows as N^{2/3} at fixed a/b, so f11, f22 scale as N^{2/3} and f23
        as N).
    compression_m
        (…, 2) Hertz compression at the left and right wheel.
    y_rel_m, yaw_rad, yaw_rate_rad_per_s, spin_rate_rad_per_s
        (…,) wheelset lateral displacement, yaw, yaw rate and spin perturbation relative to
        the track.
    ydot_contact_rel_m_per_s
        (…, 2) lateral velocity of each contact point relative to its rail.
    """
    delta = np.asarray(compression_m, dtype=float)
    shape = delta.shape  # (…, 2); every per-wheelset argument is shaped (…,)

    def flat(x: NDArray, *tail: int) -> NDArray:
        return np.ascontiguousarray(x, dtype=float).reshape(-1, *tail)

    constants = law_constants(law, reference, speed_m_per_s)
    out = _wheel_forces(
        flat(delta, 2),
        flat(y_rel_m),
        flat(ydot_contact_rel_m_per_s, 2),
        flat(yaw_rad),
        flat(yaw_rate_rad_per_s),
        flat(spin_rate_rad_per_s),
        constants,
    )
    n, q, fx, flange = (o.reshape(shape) for o in out)
    return WheelRailForces(
        normal_N=n, lateral_on_rail_N=q, longitudinal_on_rail_N=fx, flange_N=flange
    )


def law_constants(
    law: WheelRailLaw, reference: tuple[float, float, float, float], speed_m_per_s: float
) -> NDArray:
    """The law's constants as one array for the compiled kernels (:func:`wheel_force`):
    G, f11, f22, f23, N_ref, λ, r₀, b, δ₀, ε, μ, c, k_f, v."""
    return np.array(
        [
            law.hertz_constant_m_per_N23,
            *reference,
            law.equivalent_conicity,
            law.wheel_radius_m,
            law.half_gauge_m,
            law.contact_angle_rad,
            law.contact_angle_gradient_per_m,
            law.friction_coefficient,
            law.flange_clearance_m,
            law.flange_stiffness_N_per_m,
            speed_m_per_s,
        ]
    )


@numba.njit(cache=True, nogil=True)
def wheel_force(d, y, ydot, yaw, yaw_rate, spin_rate, side, constants):
    """The module docstring's forces at one wheel (``side`` 0 left, 1 right), compiled: the
    time loop evaluates them three times per step. Returns P, Q on the rail, longitudinal
    force on the rail, flange force (``constants``: :func:`law_constants`)."""
    g, f11r, f22r, f23r = constants[0], constants[1], constants[2], constants[3]
    n_ref, lam, r0, b = constants[4], constants[5], constants[6], constants[7]
    angle, gradient, mu = constants[8], constants[9], constants[10]
    clearance, k_flange, v = constants[11], constants[12], constants[13]
    sign = 1.0 if side == 0 else -1.0  # left, right
    n = hertz_point(d, g)
    scale = (n / n_ref) ** (2.0 / 3.0)  # Kalker's coefficients ∝ (ab) ∝ N^{2/3}
    angle_s = angle + sign * gradient * y
    xi_x = -sign * (lam * y / r0) - (sign * b * yaw_rate + r0 * spin_rate) / v
    xi_y = ydot / v - yaw
    phi = yaw_rate / v - sign * angle_s / r0
    fx = -f11r * scale * xi_x
    fy = -f22r * scale * xi_y - f23r * scale**1.5 * phi  # (ab)^{3/2} ∝ N
    # Shen–Hedrick–Elkins saturation, zero without contact
    limit = mu * n
    f = math.hypot(fx, fy)
    k = 0.0
    if limit > 0.0 and f > 0.0:
        x = f / limit
        k = limit * she_ratio(x) / f
    fx *= k
    fy *= k
    # flange: the left wheel's flange meets the left rail when the wheelset moves left
    over = max(sign * y - clearance, 0.0)
    fl = k_flange * over
    return n, -(fy - sign * n * math.sin(angle_s) - sign * fl), -fx, fl


@numba.njit(cache=True, nogil=True)
def _wheel_forces(delta, y, ydot, yaw, yaw_rate, spin_rate, constants):
    """:func:`wheel_force` wheel by wheel. Returns P, Q on the rail, longitudinal on the
    rail, flange (each (m, 2))."""
    m = delta.shape[0]
    normal = np.zeros((m, 2))
    lateral = np.zeros((m, 2))
    longitudinal = np.zeros((m, 2))
    flange = np.zeros((m, 2))
    for i in range(m):
        for s in range(2):
            n, q, fx, fl = wheel_force(
                delta[i, s], y[i], ydot[i, s], yaw[i], yaw_rate[i], spin_rate[i], s, constants
            )
            normal[i, s] = n
            lateral[i, s] = q
            longitudinal[i, s] = fx
            flange[i, s] = fl
    return normal, lateral, longitudinal, flange


def reference_constants(law: WheelRailLaw, normal_force_N: float) -> tuple[float, ...]:
    """(f11, f22, f23, N_ref) for :func:`wheelset_forces`."""
    f11, f22, f23, _ = law.creep_constants(normal_force_N)
    return (f11, f22, f23, float(normal_force_N))
