"""Static equilibrium of one car on rigid level track under gravity (DESIGN §3.7).

**Convention.** The dynamic state q of :mod:`railbridge.vehicle.equations` is measured from
this static equilibrium: q = 0 is the loaded position, and every suspension element carries
its static preload in addition to the forces K q + C q̇ + f_nl. Gravity and those preloads
cancel on the carbody and bogies; on each wheelset they add up to minus the static
wheel–rail force. The equations of motion therefore read

    M q̈ + C q̇ + K q + f_nl(q, q̇, s) = f_wr(t) − f_wr,static

with f_wr the *total* generalised wheel–rail forces supplied by the contact layer. A car at
rest on rigid track, with f_wr equal to the static wheel loads, has q̈ = 0.

The static loads are found by solving the suspension under gravity with the wheelsets held
(wheel–rail contact rigid): K_ff u_f + f_bs(u_f) = f_g,f over the carbody and bogie DOFs,
then the rail reactions on the wheelsets follow from their equilibrium. The displacement u
is measured from the unloaded geometry; it is reported (suspension deflections) but is not
the dynamic state. The solution is statically indeterminate in general (eight wheels), hence
the stiffness solve; with a centred CoG it reduces to equal loads W/8.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railbridge.vehicle.dofs import N_DOF_PER_BODY, N_DOF_PER_CAR, ROLL, WHEELSETS, Y, Z
from railbridge.vehicle.records import Vehicle
from railbridge.vehicle.suspension import (
    bump_stop_force,
    bump_stop_stiffness,
    car_mass_vector,
    linear_matrices,
    suspension_layout,
)

__all__ = ["GRAVITY_M_PER_S2", "StaticEquilibrium", "static_equilibrium"]

GRAVITY_M_PER_S2 = 9.81
"""Gravitational acceleration used throughout (verification.md uses P = M · 9.81)."""

_FIRST_WHEELSET_DOF = WHEELSETS[0] * N_DOF_PER_BODY  # wheelset DOFs are 15..34 of a car


@dataclass(frozen=True)
class StaticEquilibrium:
    """Static state of one car on rigid level track.

    Attributes
    ----------
    wheel_loads_N : ndarray (4, 2)
        Vertical wheel–rail force per (axle, side), side 0 left (+y), 1 right; positive
        pressing the wheel onto the rail.
    wheelset_forces : ndarray (4, 5)
        Generalised static rail-on-wheelset forces per axle in DOF order (y, z, roll, pitch,
        yaw), in N and N m; this is f_wr,static of the equations of motion.
    displacement_from_unloaded_m : ndarray (35,)
        Static displacement of the car DOFs from the unloaded geometry (wheelsets 0).
    primary_vertical_forces_N, primary_vertical_deflections_m : ndarray (4, 2)
        Static compression force and deflection of the primary vertical springs.
    secondary_vertical_forces_N, secondary_vertical_deflections_m : ndarray (2, 2)
        The same for the air springs, per (bogie, side).
    weight_N : float
        Total weight of the car.
    """

    wheel_loads_N: np.ndarray
    wheelset_forces: np.ndarray
    displacement_from_unloaded_m: np.ndarray
    primary_vertical_forces_N: np.ndarray
    primary_vertical_deflections_m: np.ndarray
    secondary_vertical_forces_N: np.ndarray
    secondary_vertical_deflections_m: np.ndarray
    weight_N: float

    @property
    def axle_loads_N(self) -> np.ndarray:
        """Static axle loads (4,), the sum of the two wheel loads."""
        return self.wheel_loads_N.sum(axis=1)


def gravity_forces(vehicle: Vehicle, gravity_m_per_s2: float = GRAVITY_M_PER_S2) -> np.ndarray:
    """Generalised gravity forces (35,) on one car: −m g on each body's z, zero elsewhere.

    Gravity acts at each CoG, which is every body's reference point, so it has no moment.
    """
    forces = np.zeros(N_DOF_PER_CAR)
    forces[Z::N_DOF_PER_BODY] = -car_mass_vector(vehicle)[Z::N_DOF_PER_BODY] * gravity_m_per_s2
    return forces


def static_equilibrium(
    vehicle: Vehicle,
    gravity_m_per_s2: float = GRAVITY_M_PER_S2,
    *,
    max_iterations: int = 50,
) -> StaticEquilibrium:
    """Solve the static equilibrium of one car on rigid level track.

    Newton iteration on K_ff u + f_bs(u) = f_g (the bump stops are the only nonlinear
    elements that can carry static load; Maxwell dampers carry none). With the stops inside
    their gaps, which is the usual case, one linear solve is exact.

    Raises
    ------
    RuntimeError
        If the iteration does not converge (a CoG offset so large that a stop is hit hard).
    """
    layout = suspension_layout(vehicle)
    stiffness, _ = linear_matrices(layout)
    f_g = gravity_forces(vehicle, gravity_m_per_s2)
    free = slice(0, _FIRST_WHEELSET_DOF)
    k_ff = stiffness[free, free]
    rows_bs = layout.bump_stop_rows[:, free]

    u = np.zeros(N_DOF_PER_CAR)
    scale = np.abs(f_g).max()
    for _ in range(max_iterations):
        residual = k_ff @ u[free] - f_g[free]
        tangent = k_ff.copy()
        if layout.bump_stop is not None:
            deflection = rows_bs @ u[free]
            residual += rows_bs.T @ bump_stop_force(layout.bump_stop, deflection)
            tangent += rows_bs.T @ (
                bump_stop_stiffness(layout.bump_stop, deflection)[:, None] * rows_bs
            )
        if np.abs(residual).max() <= 1e-10 * scale:
            break
        u[free] -= np.linalg.solve(tangent, residual)
    else:
        raise RuntimeError(
            f"static equilibrium of vehicle {vehicle.name!r} did not converge in "
            f"{max_iterations} iterations (residual {np.abs(residual).max():.3g} N)"
        )

    # Rail reactions: wheelset equilibrium with the wheelsets held at u = 0.
    internal = stiffness @ u
    if layout.bump_stop is not None:
        internal += layout.bump_stop_rows.T @ bump_stop_force(
            layout.bump_stop, layout.bump_stop_rows @ u
        )
    reactions = (internal - f_g)[_FIRST_WHEELSET_DOF:].reshape(4, N_DOF_PER_BODY)
    wheel_loads = _split_wheel_loads(vehicle, reactions)

    elongation = layout.linear_rows @ u
    compression = -layout.linear_stiffness_N_per_m * elongation
    labels = layout.linear_labels
    primary = _pick(compression, labels, "primary_z").reshape(4, 2)
    secondary = _pick(compression, labels, "secondary_z").reshape(2, 2)
    return StaticEquilibrium(
        wheel_loads_N=wheel_loads,
        wheelset_forces=reactions,
        displacement_from_unloaded_m=u,
        primary_vertical_forces_N=primary,
        primary_vertical_deflections_m=primary / vehicle.primary.vertical_stiffness_N_per_m,
        secondary_vertical_forces_N=secondary,
        secondary_vertical_deflections_m=secondary / vehicle.secondary.vertical_stiffness_N_per_m,
        weight_N=float(vehicle.mass_kg * gravity_m_per_s2),
    )


def _pick(values: np.ndarray, labels: tuple[str, ...], suffix: str) -> np.ndarray:
    return np.array([v for v, label in zip(values, labels, strict=True) if label.endswith(suffix)])


def _split_wheel_loads(vehicle: Vehicle, reactions: np.ndarray) -> np.ndarray:
    """Left/right vertical wheel loads from the generalised wheelset reactions.

    With contact points at (0, ±b, −r₀) from the axle centre, the rail forces give
    F_z = P_L + P_R and M_x = b (P_L − P_R) + r₀ F_y (moment of the vertical loads plus that
    of the total lateral force applied at rail level), so
    P_L,R = ½ [F_z ± (M_x − r₀ F_y) / b].
    """
    b = vehicle.geometry.rolling_circle_half_distance_m
    r0 = vehicle.geometry.wheel_radius_m
    f_z = reactions[:, Z]
    antisymmetric = (reactions[:, ROLL] - r0 * reactions[:, Y]) / b
    return np.stack([0.5 * (f_z + antisymmetric), 0.5 * (f_z - antisymmetric)], axis=1)
