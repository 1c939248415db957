"""Natural frequencies and mode shapes of one car on rigid track (linearised suspension).

"On rigid track" means the wheelsets are held in all their DOFs. Vertically the wheel–rail
contact (≈ 1e9 N/m per wheel) is three orders stiffer than the primary suspension; laterally
a rolling wheelset is held by creep forces, which act like dampers (∝ 1/v) and have no static
stiffness, so clamping is the usual convention for carbody and bogie suspension modes. The
linearisation is about static equilibrium: the bump stops are inside their gaps (no
stiffness), the Maxwell dampers are either left out (default: they have no static stiffness)
or replaced by their series spring, their high-frequency limit.

The undamped problem K φ = ω² M φ is solved with :func:`scipy.linalg.eigh`. Each mode is
described from its kinetic-energy distribution m_k φ_k²: the body kind (carbody or bogies)
holding most of it and, within it, the dominant motion. A carbody mode combining sway and
roll is a *lower sway* (lower-centre roll) if it rotates about a centre below the carbody
CoG, so that the carbody moves mostly sideways with some roll, and an *upper sway*
(upper-centre roll) if the centre lies above the CoG, so that it mostly rolls and its lower
part swings most (the usual terminology, e.g. in Iwnicki (ed.), Handbook of Railway Vehicle
Dynamics, 2006). The lower sway has the lower frequency.
"""

from __future__ import annotations

from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np
from scipy.linalg import eigh

from railbridge.vehicle.dofs import (
    BOGIES,
    CARBODY,
    N_DOF_PER_BODY,
    PITCH,
    ROLL,
    YAW,
    Y,
    Z,
    car_dof_labels,
)
from railbridge.vehicle.records import Vehicle

if TYPE_CHECKING:  # xarray is imported where the table is made: importing vehicle stays light
    import xarray as xr
from railbridge.vehicle.suspension import car_mass_vector, linear_matrices, suspension_layout

__all__ = ["Clamp", "vehicle_modes"]


class Clamp(StrEnum):
    """Which bodies are held fixed in the modal analysis."""

    WHEELSETS = "wheelsets"  # car on rigid track: carbody and bogies free (15 DOF)
    BOGIES_AND_WHEELSETS = "bogies_and_wheelsets"  # carbody on its secondary springs (5 DOF)


_MOTION = {Y: "sway", Z: "bounce", ROLL: "roll", PITCH: "pitch", YAW: "yaw"}


def _free_bodies(clamp: Clamp) -> tuple[int, ...]:
    if clamp is Clamp.WHEELSETS:
        return (CARBODY, *BOGIES)
    return (CARBODY,)


def vehicle_modes(
    vehicle: Vehicle,
    *,
    clamp: Clamp | str = Clamp.WHEELSETS,
    maxwell_as_spring: bool = False,
) -> xr.Dataset:
    """Undamped natural frequencies and mode shapes of one car on rigid track.

    Parameters
    ----------
    vehicle
        The vehicle (e.g. ``vehicle_by_name("seed_crh380b")``).
    clamp
        ``"wheelsets"`` (default, car on rigid track) or ``"bogies_and_wheelsets"``.
    maxwell_as_spring
        Represent the Maxwell elements by their series spring instead of leaving them out.

    Returns
    -------
    xarray.Dataset
        Dimension ``mode`` (1.., ascending frequency) and ``dof`` (labels such as
        ``"carbody.roll"``); variables ``frequency_Hz`` (mode), ``description`` (mode),
        ``shape`` (mode, dof; unit-max, largest component positive; m or rad per unit) and
        ``energy_fraction`` (mode, dof; kinetic-energy share of each DOF).
    """
    try:
        clamp = Clamp(clamp)
    except ValueError:
        allowed = ", ".join(repr(c.value) for c in Clamp)
        raise ValueError(f"unknown clamp {clamp!r}; allowed: {allowed}") from None
    layout = suspension_layout(vehicle)
    stiffness, _ = linear_matrices(layout, maxwell_as_spring=maxwell_as_spring)
    mass = car_mass_vector(vehicle)
    bodies = _free_bodies(clamp)
    free = np.concatenate([np.arange(b * N_DOF_PER_BODY, (b + 1) * N_DOF_PER_BODY) for b in bodies])
    k_ff = stiffness[np.ix_(free, free)]
    m_ff = mass[free]
    eigenvalues, vectors = eigh(k_ff, np.diag(m_ff))
    if eigenvalues.min() <= 0.0:
        raise ValueError(
            f"vehicle {vehicle.name!r} has a mechanism with {clamp.value} clamped "
            f"(eigenvalue {eigenvalues.min():.3g}); check the suspension stiffnesses"
        )
    frequency = np.sqrt(eigenvalues) / (2.0 * np.pi)

    shapes = vectors / np.abs(vectors).max(axis=0)
    # Sign convention: the largest component of each shape is positive.
    largest = np.argmax(np.abs(shapes), axis=0)
    shapes *= np.sign(shapes[largest, np.arange(shapes.shape[1])])
    energy = m_ff[:, None] * vectors**2
    energy /= energy.sum(axis=0)

    labels = [car_dof_labels()[i] for i in free]
    heights = {CARBODY: vehicle.carbody.cog_height_m}
    descriptions = [
        _describe(shapes[:, j], energy[:, j], bodies, heights) for j in range(len(frequency))
    ]
    n = len(frequency)
    import xarray as xr

    return xr.Dataset(
        data_vars={
            "frequency_Hz": (
                "mode",
                frequency,
                {"units": "Hz", "long_name": "undamped natural frequency"},
            ),
            "description": (
                "mode",
                np.array(descriptions, dtype=str),
                {"units": "1", "long_name": "mode description"},
            ),
            "shape": (
                ("mode", "dof"),
                shapes.T,
                {"units": "1", "long_name": "mode shape (m or rad), largest component 1"},
            ),
            "energy_fraction": (
                ("mode", "dof"),
                energy.T,
                {"units": "1", "long_name": "kinetic-energy fraction of each DOF"},
            ),
        },
        coords={
            "mode": ("mode", np.arange(1, n + 1), {"units": "1", "long_name": "mode number"}),
            "dof": ("dof", labels, {"units": "1", "long_name": "vehicle DOF: body.motion"}),
        },
        attrs={
            "vehicle": vehicle.name,
            "clamp": clamp.value,
            "maxwell_elements": "series spring" if maxwell_as_spring else "omitted",
            "linearisation": "about static equilibrium on rigid level track; bump stops open",
        },
    )


def _describe(
    shape: np.ndarray, energy: np.ndarray, bodies: tuple[int, ...], heights: dict[int, float]
) -> str:
    """Name a mode from its shape and kinetic-energy distribution (module docstring)."""
    per_body = energy.reshape(len(bodies), N_DOF_PER_BODY)
    body_shape = shape.reshape(len(bodies), N_DOF_PER_BODY)
    carbody_share = per_body[0].sum()
    if carbody_share >= 0.5 or len(bodies) == 1:
        return _describe_carbody(body_shape[0], per_body[0], heights[CARBODY])
    bogie_energy = per_body[1:].sum(axis=0)
    dof = int(np.argmax(bogie_energy))
    a, b = body_shape[1, dof], body_shape[2, dof]
    if min(abs(a), abs(b)) < 0.1 * max(abs(a), abs(b)):
        which = "bogie 1" if abs(a) > abs(b) else "bogie 2"
        return f"{which} {_MOTION[dof]}"
    phase = "in phase" if a * b > 0 else "anti-phase"
    return f"bogie {_MOTION[dof]} ({phase})"


def _describe_carbody(shape: np.ndarray, energy: np.ndarray, cog_height_m: float) -> str:
    lateral = energy[Y] + energy[ROLL]
    dominant = int(np.argmax(energy))
    if dominant in (Y, ROLL) and lateral > energy[YAW] and min(energy[Y], energy[ROLL]) > 0.02:
        # Centre of rotation where the lateral motion y − φ r_z vanishes: r_z = y / φ.
        centre = shape[Y] / shape[ROLL]
        kind = "lower sway" if centre < 0.0 else "upper sway"
        return f"carbody {kind} (roll centre at z = {cog_height_m + centre:+.2f} m)"
    return f"carbody {_MOTION[dominant]}"
