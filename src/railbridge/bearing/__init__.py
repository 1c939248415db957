"""Bridge-bearing damage model (seed §2-3): laws, types and elements.

The bearing studies (loop, impact, compare) live in :mod:`railbridge.bearing.studies`.
"""

from railbridge.bearing.elements import (
    BearingElement,
    BearingSet,
    bearing_elements,
    bearing_set,
    reference_frequency,
)
from railbridge.bearing.law_objects import LawParameters, bearing_law
from railbridge.bearing.laws import (
    bearing_force,
    damaged_stiffness,
    dissipated_energy,
    harmonic_loop,
    loop_area,
    loop_damping,
    loss_factor_damping,
    slope_angle_damping,
)
from railbridge.bearing.types import (
    DAMAGE_CASES,
    RESTRAINED,
    BearingType,
    Direction,
    GirderEnd,
    damage_case,
    damage_case_number,
)

__all__ = [
    "DAMAGE_CASES",
    "RESTRAINED",
    "BearingElement",
    "BearingSet",
    "BearingType",
    "Direction",
    "GirderEnd",
    "LawParameters",
    "bearing_elements",
    "bearing_force",
    "bearing_law",
    "bearing_set",
    "damage_case",
    "damage_case_number",
    "damaged_stiffness",
    "dissipated_energy",
    "harmonic_loop",
    "loop_area",
    "loop_damping",
    "loss_factor_damping",
    "reference_frequency",
    "slope_angle_damping",
]
