"""Simplified vehicles for verification: moving forces, a sprung mass, a quarter car.

These are the rungs of the verification ladder (DESIGN §6, verification.md §1, §2, §6):

- :class:`MovingForceTrain`: axle loads at fixed offsets, e.g. HSLM-A1…A10 (EN 1991-2
  Annex E) or the static axle loads of a full train;
- :class:`SprungMass`: a mass on a spring(-damper) over an optional unsprung (wheel) mass
  (Yang & Yau 1997 parameters: 5750 kg on 1595 kN/m);
- :class:`QuarterCar`: carbody share on the secondary over a bogie share on the primary,
  the wheel following the rail, with the closed-form frequency response |H(ω)|.

Sign conventions as for the full vehicle: z up, displacements from static equilibrium,
contact forces positive in compression (wheel pressed onto the rail).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from itertools import pairwise

import numpy as np

from railbridge.vehicle.records import Vehicle
from railbridge.vehicle.static import GRAVITY_M_PER_S2

__all__ = [
    "HSLM_A",
    "MOVING_FORCE_NAMES",
    "SPRUNG_MASS_NAMES",
    "HslmEndCoach",
    "MovingForceTrain",
    "QuarterCar",
    "SprungMass",
    "hslm_a",
    "moving_force_train_by_name",
    "quarter_car_from_vehicle",
    "quarter_car_rates",
    "quarter_car_transfer",
    "sprung_mass_by_name",
    "sprung_mass_contact_force",
    "sprung_mass_rates",
]


# --------------------------------------------------------------------------- moving forces


@dataclass(frozen=True)
class MovingForceTrain:
    """Constant vertical axle loads at fixed offsets behind the leading axle.

    ``axle_offsets_m`` are x positions relative to the leading axle (first entry 0, then
    non-increasing, i.e. behind it); axle x at time t is ``x0 + v t + offset``.
    """

    name: str
    axle_offsets_m: tuple[float, ...]
    axle_loads_N: tuple[float, ...]

    def __post_init__(self) -> None:
        offsets, loads = self.axle_offsets_m, self.axle_loads_N
        if len(offsets) != len(loads) or not offsets:
            raise ValueError(
                f"MovingForceTrain needs as many axle_offsets_m as axle_loads_N (>= 1), got "
                f"{len(offsets)} and {len(loads)}"
            )
        if offsets[0] != 0.0 or any(b > a for a, b in pairwise(offsets)):
            raise ValueError(
                "MovingForceTrain.axle_offsets_m must start at 0 and not increase "
                f"(axles behind the leading one); got {offsets[:4]}..."
            )
        if any(not p > 0.0 for p in loads):
            raise ValueError("MovingForceTrain.axle_loads_N must all be > 0")

    @property
    def n_axles(self) -> int:
        return len(self.axle_loads_N)

    @property
    def length_m(self) -> float:
        """Distance from the first to the last axle."""
        return -self.axle_offsets_m[-1]

    @property
    def total_load_N(self) -> float:
        return float(sum(self.axle_loads_N))

    def axle_x_m(self, time_s: np.ndarray | float, speed_m_per_s: float, x0_m: float) -> np.ndarray:
        """Axle positions at the given times, shape (*time.shape, n_axles)."""
        t = np.asarray(time_s, dtype=float)[..., None]
        return x0_m + speed_m_per_s * t + np.asarray(self.axle_offsets_m)


class HslmEndCoach(StrEnum):
    """Reading of EN 1991-2 Fig. E.8 for the end coach of HSLM-A (verification.md §6).

    The figure fixes the power car (axles 0, 3, 14, 17 m), the 3.525 m between its last axle
    and the end coach's first axle, and articulated coaches of length D; published
    implementations differ in where the end coach's length D is measured from.

    - ``GAP_MIDPOINT`` (default): every coach, the end coach included, is D long between its
      ends, the end coach's front end being the middle of the 3.525 m gap; so the first
      end-coach axle is D − 1.7625 m from the first articulation. A1 first-to-last axle
      397.525 m.
    - ``FIRST_AXLE``: D is measured from the end coach's first axle to the first
      articulation. A1 first-to-last axle 401.050 m.

    The default was chosen because it treats all coaches alike (coach length = D between
    coach ends); EN 1991-2 itself was not at hand to settle it.
    """

    GAP_MIDPOINT = "gap_midpoint"
    FIRST_AXLE = "first_axle"


HSLM_A: dict[int, tuple[int, float, float, float]] = {
    # number: (intermediate coaches N, coach length D [m], bogie axle spacing d [m], P [N])
    1: (18, 18.0, 2.0, 170e3),
    2: (17, 19.0, 3.5, 200e3),
    3: (16, 20.0, 2.0, 180e3),
    4: (15, 21.0, 3.0, 190e3),
    5: (14, 22.0, 2.0, 170e3),
    6: (13, 23.0, 2.0, 180e3),
    7: (13, 24.0, 2.0, 190e3),
    8: (12, 25.0, 2.5, 190e3),
    9: (11, 26.0, 2.0, 210e3),
    10: (11, 27.0, 2.0, 210e3),
}
"""HSLM-A1…A10 (EN 1991-2 Annex E, Table E.4; verification.md §6)."""

_POWER_CAR_AXLES_M = (0.0, 3.0, 14.0, 17.0)
_POWER_TO_END_COACH_M = 3.525


def hslm_a(
    number: int, end_coach: HslmEndCoach | str = HslmEndCoach.GAP_MIDPOINT
) -> MovingForceTrain:
    """HSLM-A``number`` as moving axle loads (all 2N + 14 axles carry P).

    Layout: power car (4 axles), end coach with one bogie (spacing d) at its outer end,
    N + 1 articulation bogies at spacing D, the mirrored end coach and power car.
    """
    if number not in HSLM_A:
        raise ValueError(f"HSLM-A{number} does not exist; allowed: 1..10")
    end_coach = HslmEndCoach(end_coach)
    n, coach, d, load = HSLM_A[number]
    first_end_axle = _POWER_CAR_AXLES_M[-1] + _POWER_TO_END_COACH_M
    to_first_joint = coach - (
        _POWER_TO_END_COACH_M / 2.0 if end_coach is HslmEndCoach.GAP_MIDPOINT else 0.0
    )
    joints = first_end_axle + to_first_joint + coach * np.arange(n + 1)
    front = [*_POWER_CAR_AXLES_M, first_end_axle, first_end_axle + d]
    middle = np.stack([joints - d / 2.0, joints + d / 2.0], axis=1).ravel()
    # The rear half mirrors the front about the middle of the articulation span.
    mirror = joints[0] + joints[-1]
    rear = [mirror - x for x in reversed(front)]
    positions = np.concatenate([front, middle, rear])
    return MovingForceTrain(
        name=f"hslm_a{number}",
        axle_offsets_m=tuple(-positions),
        axle_loads_N=(load,) * len(positions),
    )


# ----------------------------------------------------------------------------- sprung mass


@dataclass(frozen=True)
class SprungMass:
    """Mass M on a spring k and damper c over an unsprung mass m (m = 0: wheel massless)."""

    name: str
    sprung_mass_kg: float
    stiffness_N_per_m: float
    damping_N_s_per_m: float
    unsprung_mass_kg: float

    def __post_init__(self) -> None:
        if not (self.sprung_mass_kg > 0 and self.stiffness_N_per_m > 0):
            raise ValueError("SprungMass needs sprung_mass_kg > 0 and stiffness_N_per_m > 0")
        if self.damping_N_s_per_m < 0 or self.unsprung_mass_kg < 0:
            raise ValueError("SprungMass needs damping_N_s_per_m >= 0 and unsprung_mass_kg >= 0")

    @property
    def natural_frequency_Hz(self) -> float:
        """f = √(k/M) / 2π, the sprung mass on its spring over a fixed wheel."""
        return float(np.sqrt(self.stiffness_N_per_m / self.sprung_mass_kg) / (2.0 * np.pi))

    def static_contact_force_N(self, gravity_m_per_s2: float = GRAVITY_M_PER_S2) -> float:
        return (self.sprung_mass_kg + self.unsprung_mass_kg) * gravity_m_per_s2


def sprung_mass_rates(
    model: SprungMass,
    z_sprung: np.ndarray,
    zdot_sprung: np.ndarray,
    z_wheel: np.ndarray,
    zdot_wheel: np.ndarray,
) -> np.ndarray:
    """Sprung-mass acceleration M z̈ = −k (z − z_w) − c (ż − ż_w), vectorised over axles.

    Displacements from static equilibrium, z up. With a massless wheel z_w is the rail (or
    beam) displacement under the wheel; with m > 0 the caller integrates the wheel with
    m z̈_w = k (z − z_w) + c (ż − ż_w) + (P − P_static).
    """
    spring = model.stiffness_N_per_m * (z_sprung - z_wheel)
    damper = model.damping_N_s_per_m * (zdot_sprung - zdot_wheel)
    return -(spring + damper) / model.sprung_mass_kg


def sprung_mass_contact_force(
    model: SprungMass,
    z_sprung: np.ndarray,
    zdot_sprung: np.ndarray,
    z_wheel: np.ndarray,
    zdot_wheel: np.ndarray,
    zddot_wheel: np.ndarray | float = 0.0,
    gravity_m_per_s2: float = GRAVITY_M_PER_S2,
) -> np.ndarray:
    """Wheel–rail contact force P (compression positive) of a sprung mass without separation.

    P = (M + m) g + k (z − z_w) + c (ż − ż_w) − m z̈_w; for m = 0 this is verification.md
    §2's M_v g + k_v (y_v − w_c).
    """
    return (
        model.static_contact_force_N(gravity_m_per_s2)
        + model.stiffness_N_per_m * (z_sprung - z_wheel)
        + model.damping_N_s_per_m * (zdot_sprung - zdot_wheel)
        - model.unsprung_mass_kg * np.asarray(zddot_wheel)
    )


_SPRUNG_MASSES: dict[str, Callable[[], SprungMass]] = {
    # Yang & Yau (1997), J. Struct. Eng. 123(11); verification.md §2: no damping, no wheel.
    "yang_yau_1997": lambda: SprungMass("yang_yau_1997", 5750.0, 1595e3, 0.0, 0.0),
}
SPRUNG_MASS_NAMES: tuple[str, ...] = tuple(_SPRUNG_MASSES)


def sprung_mass_by_name(name: str) -> SprungMass:
    """The named sprung mass; ValueError listing the allowed names otherwise."""
    return _lookup(_SPRUNG_MASSES, name, "sprung mass")()


# ------------------------------------------------------------------------------ quarter car


@dataclass(frozen=True)
class QuarterCar:
    """Two-mass quarter car: body m₁ —(k₂, c₂)— bogie m₂ —(k₁, c₁)— wheel on the rail.

    The wheel follows the rail profile u (rigid contact); its mass only adds to the
    contact force.
    """

    name: str
    body_mass_kg: float
    bogie_mass_kg: float
    secondary_stiffness_N_per_m: float
    secondary_damping_N_s_per_m: float
    primary_stiffness_N_per_m: float
    primary_damping_N_s_per_m: float
    wheel_mass_kg: float

    def __post_init__(self) -> None:
        positive = ("body_mass_kg", "bogie_mass_kg", "secondary_stiffness_N_per_m",
                    "primary_stiffness_N_per_m")  # fmt: skip
        for field in positive:
            if not getattr(self, field) > 0:
                raise ValueError(f"QuarterCar.{field} = {getattr(self, field)}; allowed: > 0")
        for field in ("secondary_damping_N_s_per_m", "primary_damping_N_s_per_m", "wheel_mass_kg"):
            if getattr(self, field) < 0:
                raise ValueError(f"QuarterCar.{field} = {getattr(self, field)}; allowed: >= 0")


def quarter_car_from_vehicle(vehicle: Vehicle) -> QuarterCar:
    """One bogie side of a full vehicle: m₁ = M_c/4, m₂ = m_b/2 on one air spring (k₂, c₂)
    and two axle boxes (k₁ = 2 k_1z, c₁ = 2 c_1z), wheel mass m_w (two half wheelsets)."""
    p, s = vehicle.primary, vehicle.secondary
    return QuarterCar(
        name=f"{vehicle.name}_quarter_car",
        body_mass_kg=vehicle.carbody.mass_kg / 4.0,
        bogie_mass_kg=vehicle.bogie_frame.mass_kg / 2.0,
        secondary_stiffness_N_per_m=s.vertical_stiffness_N_per_m,
        secondary_damping_N_s_per_m=s.vertical_damping_N_s_per_m,
        primary_stiffness_N_per_m=2.0 * p.vertical_stiffness_N_per_m,
        primary_damping_N_s_per_m=2.0 * p.vertical_damping_N_s_per_m,
        wheel_mass_kg=vehicle.wheelset.mass_kg,
    )


def quarter_car_transfer(
    model: QuarterCar, omega_rad_per_s: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Complex receptances H₁ = Z₁/U (body) and H₂ = Z₂/U (bogie) for rail input u = U e^{iωt}.

    With s₁ = k₁ + iωc₁ and s₂ = k₂ + iωc₂, the harmonic equations
    (s₂ − ω²m₁) Z₁ = s₂ Z₂ and (s₁ + s₂ − ω²m₂) Z₂ − s₂ Z₁ = s₁ U give

        H₁ = s₁ s₂ / [(s₂ − ω²m₁)(s₁ + s₂ − ω²m₂) − s₂²],
        H₂ = (s₂ − ω²m₁) H₁ / s₂.

    |H₁| → 1 as ω → 0 (the car follows a long wave) and decays above the bogie resonance
    (as ω⁻⁴ undamped, ω⁻² with dampers). For a cosine irregularity of wavelength λ at
    speed v, ω = 2π v / λ.
    """
    w = np.asarray(omega_rad_per_s, dtype=float)
    s1 = model.primary_stiffness_N_per_m + 1j * w * model.primary_damping_N_s_per_m
    s2 = model.secondary_stiffness_N_per_m + 1j * w * model.secondary_damping_N_s_per_m
    a = s2 - w**2 * model.body_mass_kg
    h_body = s1 * s2 / (a * (s1 + s2 - w**2 * model.bogie_mass_kg) - s2**2)
    return h_body, a * h_body / s2


def quarter_car_rates(
    model: QuarterCar, state: np.ndarray, rail_z: float, rail_zdot: float
) -> np.ndarray:
    """First-order rates of the state (z₁, z₂, ż₁, ż₂) for a prescribed rail motion."""
    z1, z2, v1, v2 = state
    f2 = model.secondary_stiffness_N_per_m * (z1 - z2) + model.secondary_damping_N_s_per_m * (
        v1 - v2
    )
    f1 = model.primary_stiffness_N_per_m * (z2 - rail_z) + model.primary_damping_N_s_per_m * (
        v2 - rail_zdot
    )
    return np.array([v1, v2, -f2 / model.body_mass_kg, (f2 - f1) / model.bogie_mass_kg])


MOVING_FORCE_NAMES: tuple[str, ...] = tuple(f"hslm_a{k}" for k in HSLM_A)


def moving_force_train_by_name(name: str) -> MovingForceTrain:
    """``"hslm_a1"`` … ``"hslm_a10"`` (default end-coach reading, see :class:`HslmEndCoach`)."""
    if name not in MOVING_FORCE_NAMES:
        allowed = ", ".join(repr(n) for n in MOVING_FORCE_NAMES)
        raise ValueError(f"unknown moving-force train {name!r}; allowed: {allowed}")
    return hslm_a(int(name.removeprefix("hslm_a")))


def _lookup(table: dict[str, Callable], name: str, kind: str) -> Callable:
    try:
        return table[name]
    except KeyError:
        allowed = ", ".join(repr(n) for n in table)
        raise ValueError(f"unknown {kind} {name!r}; allowed: {allowed}") from None
