"""Multibody vehicles and trains (DESIGN §3.2): 35-DOF cars, simplified verification models.

Coordinates (DESIGN §2): x along the track in the direction of travel, y lateral to the left,
z vertical up. Rotations are right-handed about the body axes parallel to x, y, z:

- roll φ about x: positive lowers the right side (−y) and lifts the left side (+y);
- pitch β about y: positive lowers the front (+x) and lifts the rear;
- yaw ψ about z: positive turns the front to the left (+y).

A point at r from a body's CoG moves by u = (0, y, z) + (φ, β, ψ) × r (small angles).
DOF order per body: (y, z, roll, pitch, yaw); state layout in :mod:`.dofs`; q is measured
from static equilibrium on rigid level track (:mod:`.static`). Units are SI throughout.

Modules: ``records`` (frozen records), ``definitions`` (vehicle-file definitions to objects
and back), ``library`` (named vehicles), ``catalog`` (the vehicle kinds and every name a
scenario may give; the train of a scenario), ``dofs`` (index maps),
``suspension`` (element kinematics and nonlinear laws), ``static`` (equilibrium and wheel
loads), ``train`` (formation, wheel positions and labels), ``equations`` (vectorised
right-hand side), ``modes`` (natural frequencies), ``simple`` (moving forces, sprung mass,
quarter car).
"""

from railbridge.vehicle.catalog import make_train, train_from_config
from railbridge.vehicle.dofs import DOF_NAMES, TrainDofs, car_dof_labels, train_dofs
from railbridge.vehicle.equations import (
    VehicleSystem,
    build_vehicle_system,
    contact_point_displacements,
    contact_point_transfer,
    generalized_wheelset_forces,
    vehicle_rates,
)
from railbridge.vehicle.library import (
    QUARTER_CAR_NAMES,
    VEHICLE_NAMES,
    manchester_benchmark_1,
    quarter_car_by_name,
    seed_crh380b,
    vehicle_by_name,
)
from railbridge.vehicle.modes import Clamp, vehicle_modes
from railbridge.vehicle.records import (
    BumpStop,
    LinearDamper,
    MaxwellDamper,
    PiecewiseLinearDamperLaw,
    PrimarySuspension,
    RigidBody,
    SecondarySuspension,
    Vehicle,
    VehicleGeometry,
)
from railbridge.vehicle.simple import (
    MOVING_FORCE_NAMES,
    SPRUNG_MASS_NAMES,
    HslmEndCoach,
    MovingForceTrain,
    QuarterCar,
    SprungMass,
    hslm_a,
    moving_force_train_by_name,
    quarter_car_from_vehicle,
    quarter_car_rates,
    quarter_car_transfer,
    sprung_mass_by_name,
    sprung_mass_contact_force,
    sprung_mass_rates,
)
from railbridge.vehicle.static import GRAVITY_M_PER_S2, StaticEquilibrium, static_equilibrium
from railbridge.vehicle.suspension import (
    bump_stop_force,
    damper_force,
    damper_velocity,
    point_transfer,
)
from railbridge.vehicle.train import SIDE_NAMES, Train, moving_forces_from_train

__all__ = [
    "DOF_NAMES",
    "GRAVITY_M_PER_S2",
    "MOVING_FORCE_NAMES",
    "QUARTER_CAR_NAMES",
    "SIDE_NAMES",
    "SPRUNG_MASS_NAMES",
    "VEHICLE_NAMES",
    "BumpStop",
    "Clamp",
    "HslmEndCoach",
    "LinearDamper",
    "MaxwellDamper",
    "MovingForceTrain",
    "PiecewiseLinearDamperLaw",
    "PrimarySuspension",
    "QuarterCar",
    "RigidBody",
    "SecondarySuspension",
    "SprungMass",
    "StaticEquilibrium",
    "Train",
    "TrainDofs",
    "Vehicle",
    "VehicleGeometry",
    "VehicleSystem",
    "build_vehicle_system",
    "bump_stop_force",
    "car_dof_labels",
    "contact_point_displacements",
    "contact_point_transfer",
    "damper_force",
    "damper_velocity",
    "generalized_wheelset_forces",
    "hslm_a",
    "make_train",
    "manchester_benchmark_1",
    "moving_force_train_by_name",
    "moving_forces_from_train",
    "point_transfer",
    "quarter_car_by_name",
    "quarter_car_from_vehicle",
    "quarter_car_rates",
    "quarter_car_transfer",
    "seed_crh380b",
    "sprung_mass_by_name",
    "sprung_mass_contact_force",
    "sprung_mass_rates",
    "static_equilibrium",
    "train_dofs",
    "train_from_config",
    "vehicle_by_name",
    "vehicle_modes",
    "vehicle_rates",
]
