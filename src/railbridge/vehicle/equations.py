"""Equations of motion of a train of 35-DOF vehicles, vectorised over cars.

    M q̈ + C q̇ + K q + f_nl(q, q̇, s) = f_wr(t) − f_wr,static           (1)
    ṡ = B_m q̇ − F_d⁻¹(k_s s)                                               (2)

(Zhai 2020, "Vehicle–Track Coupled Dynamics", Springer, for the vehicle; Bruni et al. 2011
for the series-stiffness damper.) Here

- q (35 n_cars) is measured from static equilibrium on rigid level track (see
  :mod:`railbridge.vehicle.static`), layout in :mod:`railbridge.vehicle.dofs`;
- M is diagonal: each body's mass and principal inertias about its CoG (small angles);
- K, C are the 35×35 per-car matrices of the linear elements (:mod:`.suspension`), the same
  for every car, applied to all cars at once as ``Q @ K`` on the (n_cars, 35) view;
- f_nl holds the bump stops (piecewise stiffness beyond the gap) and the Maxwell elements
  (yaw dampers; optionally the bilinear lateral dampers), whose series-spring deflections s
  are first-order internal states, shape (n_cars, n_maxwell);
- f_wr are the *total* generalised wheel–rail forces on the wheelsets, shape
  (n_cars, 4, 5) in DOF order (lateral y [N], vertical z [N], roll [N m], pitch [N m],
  yaw [N m]), positive along +y, +z (up) and the right-hand rotations; f_wr,static is their
  value in static equilibrium (gravity enters through it).

The explicit integrator (Zhai's two-step method for q, e.g. Euler/Heun for s) calls
:func:`vehicle_rates` once per stage; there are no Python loops over cars.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from railbridge.vehicle.dofs import N_DOF_PER_BODY, N_DOF_PER_CAR, WHEELSETS
from railbridge.vehicle.suspension import (
    SuspensionLayout,
    bump_stop_force,
    car_mass_vector,
    damper_velocity,
    linear_matrices,
    point_transfer,
    suspension_layout,
)
from railbridge.vehicle.train import Train

__all__ = [
    "FormationSystem",
    "VehicleSystem",
    "build_vehicle_system",
    "contact_point_displacements",
    "contact_point_transfer",
    "generalized_wheelset_forces",
    "vehicle_rates",
]

_WHEELSET_COLUMNS = slice(WHEELSETS[0] * N_DOF_PER_BODY, N_DOF_PER_CAR)  # 15..34


@dataclass(frozen=True)
class VehicleSystem:
    """Everything :func:`vehicle_rates` needs, built once per train.

    Attributes
    ----------
    train : Train
    layout : SuspensionLayout
        Element rows of one car (labels, nonlinear elements).
    mass, inverse_mass : ndarray (35,)
        Diagonal of M for one car and its inverse.
    stiffness, damping : ndarray (35, 35)
        K and C of one car's linear elements (symmetric).
    static_wheelset_forces : ndarray (4, 5)
        f_wr,static of one car.
    internal_state_labels : tuple of str
        Labels of the columns of s (one per Maxwell element of a car).
    """

    train: Train
    layout: SuspensionLayout
    mass: np.ndarray
    inverse_mass: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    static_wheelset_forces: np.ndarray
    internal_state_labels: tuple[str, ...]

    @property
    def n_cars(self) -> int:
        return self.train.n_cars

    @property
    def n_dof(self) -> int:
        return self.train.n_cars * N_DOF_PER_CAR

    @property
    def n_internal_per_car(self) -> int:
        return len(self.internal_state_labels)

    def initial_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Static equilibrium start: q = 0, q̇ = 0, s = 0 (Maxwell springs unloaded)."""
        return (
            np.zeros(self.n_dof),
            np.zeros(self.n_dof),
            np.zeros((self.n_cars, self.n_internal_per_car)),
        )


@dataclass(frozen=True)
class FormationSystem:
    """The equations of a train of different cars: one :class:`VehicleSystem` per run of
    consecutive identical cars (``groups``: first car, system).

    The internal states s keep one row per car and as many columns as the car type with the
    most Maxwell elements; a car type with fewer leaves its extra columns at 0 (their rate
    is 0).
    """

    train: Train
    groups: tuple[tuple[int, VehicleSystem], ...]

    @property
    def n_cars(self) -> int:
        return self.train.n_cars

    @property
    def n_dof(self) -> int:
        return self.train.n_cars * N_DOF_PER_CAR

    @property
    def n_internal_per_car(self) -> int:
        return max(system.n_internal_per_car for _, system in self.groups)


def _car_groups(train: Train) -> list[tuple[int, int]]:
    """(first car, number of cars) of each run of consecutive identical cars."""
    runs: list[tuple[int, int]] = []
    for k, (car, length) in enumerate(train.cars):
        if runs and train.cars[runs[-1][0]] == (car, length):
            runs[-1] = (runs[-1][0], runs[-1][1] + 1)
        else:
            runs.append((k, 1))
    return runs


def build_vehicle_system(train: Train) -> VehicleSystem | FormationSystem:
    """Assemble M, K, C and the nonlinear element rows of ``train`` (once); a formation of
    different cars gets one system per group of identical cars (:class:`FormationSystem`)."""
    if train.formation is not None and not train.uniform:
        groups = []
        for first, count in _car_groups(train):
            car, length = train.cars[first]
            group = Train(car, count, train.speed_m_per_s, length)
            groups.append((first, _uniform_system(group)))
        return FormationSystem(train, tuple(groups))
    return _uniform_system(train)


def _uniform_system(train: Train) -> VehicleSystem:
    """M, K, C and the nonlinear rows of a train of identical cars."""
    layout = suspension_layout(train.vehicle)
    stiffness, damping = linear_matrices(layout)
    mass = car_mass_vector(train.vehicle)
    for array in (mass, stiffness, damping):
        array.setflags(write=False)
    return VehicleSystem(
        train=train,
        layout=layout,
        mass=mass,
        inverse_mass=1.0 / mass,
        stiffness=stiffness,
        damping=damping,
        static_wheelset_forces=train.static.wheelset_forces,
        internal_state_labels=layout.maxwell_labels,
    )


def vehicle_rates(
    system: VehicleSystem,
    q: np.ndarray,
    qdot: np.ndarray,
    s: np.ndarray,
    wheelset_forces: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Accelerations q̈ from (1) and internal-state rates ṡ from (2).

    Parameters
    ----------
    q, qdot
        Displacements and velocities from static equilibrium, shape (35 n_cars,) or
        (n_cars, 35) (any shape with that many elements; q̈ is returned in the same shape).
    s
        Series-spring deflections of the Maxwell elements [m], shape (n_cars, n_maxwell),
        columns labelled by ``system.internal_state_labels``.
    wheelset_forces
        Total generalised wheel–rail forces on the wheelsets, shape (n_cars, 4, 5).

    Returns
    -------
    qddot : ndarray, shape of ``q``
    sdot : ndarray, shape (n_cars, n_maxwell)
    """
    if isinstance(system, FormationSystem):
        return _formation_rates(system, q, qdot, s, wheelset_forces)
    n = system.n_cars
    displacement = q.reshape(n, N_DOF_PER_CAR)
    velocity = qdot.reshape(n, N_DOF_PER_CAR)
    # K and C are symmetric, so Q @ K equals (K Qᵀ)ᵀ: one BLAS call for all cars.
    force = -(displacement @ system.stiffness) - velocity @ system.damping
    excess = wheelset_forces.reshape(n, -1) - system.static_wheelset_forces.reshape(-1)
    force[:, _WHEELSET_COLUMNS] += excess
    layout = system.layout
    if layout.bump_stop is not None:
        deflection = displacement @ layout.bump_stop_rows.T
        force -= bump_stop_force(layout.bump_stop, deflection) @ layout.bump_stop_rows
    sdot = np.empty_like(s)
    for group in layout.maxwell_groups:  # at most two groups (yaw, lateral), never cars
        rows = layout.maxwell_rows[group.columns]
        element_force = group.damper.series_stiffness_N_per_m * s[:, group.columns]
        force -= element_force @ rows
        sdot[:, group.columns] = velocity @ rows.T - damper_velocity(
            group.damper.law, element_force
        )
    qddot = force * system.inverse_mass
    return qddot.reshape(q.shape), sdot


def _formation_rates(system: FormationSystem, q, qdot, s, wheelset_forces):
    """:func:`vehicle_rates` group by group (cars are coupled only through the track)."""
    displacement = q.reshape(system.n_cars, N_DOF_PER_CAR)
    velocity = qdot.reshape(system.n_cars, N_DOF_PER_CAR)
    forces = wheelset_forces.reshape(system.n_cars, 4, 5)
    qddot = np.empty_like(displacement)
    sdot = np.zeros_like(s)
    for first, group in system.groups:
        cars = slice(first, first + group.n_cars)
        n_s = group.n_internal_per_car
        qddot[cars], sdot[cars, :n_s] = vehicle_rates(
            group, displacement[cars], velocity[cars], s[cars, :n_s], forces[cars]
        )
    return qddot.reshape(q.shape), sdot


def contact_point_transfer(train: Train) -> np.ndarray:
    """T (2, 3, 5): motion of the left/right nominal contact points from wheelset DOFs.

    Contact points sit at (0, ±b, −r₀) from the axle centre. The full small-angle kinematics
    is kept (the x row has the −r₀ β term: β is the wheelset's spin perturbation). The
    transpose maps a contact force to generalised wheelset forces, see
    :func:`generalized_wheelset_forces`.
    """
    r0 = train.wheel_radius_m
    return np.stack(
        [point_transfer(np.array([0.0, y, -r0])) for y in train.wheel_lateral_positions_m]
    )


def generalized_wheelset_forces(
    train: Train, wheel_forces_N: np.ndarray, transfer: np.ndarray | None = None
) -> np.ndarray:
    """Generalised forces (n_cars, 4, 5) of rail-on-wheel forces at the contact points.

    ``wheel_forces_N`` has shape (n_cars, 4, 2, 3): (car, axle, side, [F_x, F_y, F_z]) in
    track axes. Q = Σ_sides Tᵀ F, e.g. roll moment y F_z + r₀ F_y, pitch −r₀ F_x,
    yaw −y F_x. Moments of the creep spin moment M_z about the contact normal can be added
    to the yaw entry by the caller. ``transfer`` is :func:`contact_point_transfer` of the
    train, when the caller has it already (the time loop).
    """
    if transfer is None:
        transfer = contact_point_transfer(train)  # (side, xyz, dof)
    return np.einsum("sxd,casx->cad", transfer, wheel_forces_N)


def contact_point_displacements(train: Train, q: np.ndarray) -> np.ndarray:
    """Displacements (n_cars, 4, 2, 3) of the nominal contact points from static equilibrium."""
    wheelsets = q.reshape(train.n_cars, 7, N_DOF_PER_BODY)[:, WHEELSETS[0] :, :]
    return np.einsum("sxd,cad->casx", contact_point_transfer(train), wheelsets)
