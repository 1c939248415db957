r"""Hysteresis loops of the bearing laws under harmonic motion (seed §2, Figs 2, 3 and 6).

For each law and damage rate μ the bearing is driven through d = d_m sin ωt; the loop
F(d) over one cycle, its area (the energy dissipated per cycle, by quadrature of ∮F dd), the
damping coefficient C and the equivalent loss factor η_eq = C ω / K_d are returned.

Defaults are the default scenario's vertical bearing: K₀ = 6e9 N/m, η = 0.25, ω the default
car-passage frequency 2π v / L_car (350 km/h, 24.775 m), and an amplitude of 0.1 mm (about
the static deflection of a vertical bearing under a train on the default bridge).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from railbridge.bearing.law_objects import LawParameters, bearing_law
from railbridge.bearing.laws import damaged_stiffness, dissipated_energy, harmonic_loop, loop_area
from railbridge.cost import check_memory
from railbridge.params.scenario import BearingLaw
from railbridge.params.units import m_per_s

__all__ = ["LoopSetup", "estimated_bytes", "run_loops"]

DEFAULT_REFERENCE_FREQUENCY_RAD_PER_S = 2.0 * math.pi * m_per_s(350.0) / 24.775
_MIN_POINTS = 8  # samples per cycle below which harmonic_loop refuses to draw a loop


@dataclass(frozen=True)
class LoopSetup:
    """Parameters of the loop study (seed §2); SI units in the names."""

    intact_stiffness_N_per_m: float = 6e9  # parameters.md §5, vertical
    loss_factor: float = 0.25  # parameters.md §5
    frequency_rad_per_s: float = DEFAULT_REFERENCE_FREQUENCY_RAD_PER_S
    amplitude_m: float = 1e-4
    slope_angle_deg: float = 60.0  # the slope-angle law's α (no value is given in the seed)
    laws: tuple[BearingLaw, ...] = (BearingLaw.LOOP, BearingLaw.SLOPE_ANGLE, BearingLaw.LINEAR)
    damage_rates: tuple[float, ...] = (0.0, 0.2, 0.4, 0.6, 0.8)  # seed §2.2
    n_points: int = 721

    def __post_init__(self) -> None:
        for name in ("intact_stiffness_N_per_m", "frequency_rad_per_s", "amplitude_m"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value}; allowed: finite and > 0")
        if not (math.isfinite(self.loss_factor) and self.loss_factor >= 0.0):
            raise ValueError(f"loss_factor = {self.loss_factor}; allowed: finite and >= 0")
        # the slope-angle law C = (1 + K tan α)/(tan² α − 1) needs tan α finite (α < 90°)
        # and tan² α ≠ 1 (α ≠ 45°); NaN fails the comparison
        if not 0.0 < self.slope_angle_deg < 90.0 or abs(self.slope_angle_deg - 45.0) < 1e-9:
            raise ValueError(
                f"slope_angle_deg = {self.slope_angle_deg}; allowed: 0 < angle < 90, not 45"
            )
        if any(not 0.0 <= mu < 1.0 for mu in self.damage_rates) or not self.damage_rates:
            raise ValueError(f"damage_rates = {self.damage_rates}; allowed: 0 <= rate < 1")
        if not self.laws:
            raise ValueError("laws must name at least one law")
        if self.n_points < _MIN_POINTS:  # what harmonic_loop needs to resolve a loop
            raise ValueError(f"n_points = {self.n_points}; allowed: >= {_MIN_POINTS}")

    def with_(self, **changes: object) -> LoopSetup:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)  # type: ignore[arg-type]


def _damping(setup: LoopSetup, law: BearingLaw, k_d: np.ndarray) -> np.ndarray:
    parameters = LawParameters(setup.loss_factor, setup.frequency_rad_per_s, setup.slope_angle_deg)
    return bearing_law(law).damping(k_d, parameters)


def estimated_bytes(setup: LoopSetup) -> float:
    """Bytes of the arrays :func:`run_loops` allocates: the loops and one loop's work space.

    ``displacement`` and ``force`` hold n_laws × n_rates × n_points float64 each; the phase
    coordinate and the temporaries of one :func:`harmonic_loop` call (phase, d, ḋ, K d, C ḋ,
    F, the trapezoid) add about 10 × n_points. The per-(law, rate) scalars are negligible.
    """
    n_loops = len(setup.laws) * len(setup.damage_rates)
    return 8.0 * float(setup.n_points) * (2 * n_loops + 10)


def run_loops(
    setup: LoopSetup | None = None, *, max_memory_bytes: float | None = None
) -> xr.Dataset:
    """Loops of every law at every damage rate.

    Parameters
    ----------
    setup
        The study's parameters (default: :class:`LoopSetup`).
    max_memory_bytes
        Refuse the study if :func:`estimated_bytes` exceeds this (default:
        :func:`railbridge.cost.memory_limit_bytes`).

    Returns
    -------
    xarray.Dataset
        Dimensions ``law``, ``damage_rate``, ``phase``; ``displacement`` and ``force`` over
        the cycle; ``stiffness``, ``damping``, ``loop_area`` (quadrature of ∮F dd),
        ``loop_area_closed_form`` (π C ω d_m²) and ``equivalent_loss_factor`` (C ω / K_d).

    Raises
    ------
    railbridge.errors.InputError
        If the loops would store more than the memory limit (checked before allocating).
    """
    setup = setup or LoopSetup()
    check_memory(
        f"bearing loop ({len(setup.laws)} laws × {len(setup.damage_rates)} damage rates × "
        f"n_points = {setup.n_points})",
        estimated_bytes(setup),
        max_memory_bytes,
        advice="lower n_points",
    )
    mu = np.asarray(setup.damage_rates)
    k_d = damaged_stiffness(setup.intact_stiffness_N_per_m, mu)
    n_law, n_mu = len(setup.laws), mu.size
    disp = np.empty((n_law, n_mu, setup.n_points))
    force = np.empty_like(disp)
    damping = np.empty((n_law, n_mu))
    area = np.empty((n_law, n_mu))
    for i, law in enumerate(setup.laws):
        damping[i] = _damping(setup, law, k_d)
        for j in range(n_mu):
            disp[i, j], force[i, j] = harmonic_loop(
                float(k_d[j]),
                float(damping[i, j]),
                setup.amplitude_m,
                setup.frequency_rad_per_s,
                setup.n_points,
            )
            area[i, j] = dissipated_energy(disp[i, j], force[i, j])
    ds = xr.Dataset(
        coords={
            "law": ("law", [law.value for law in setup.laws]),
            "damage_rate": ("damage_rate", mu, {"units": "1", "long_name": "damage rate μ"}),
            "phase": (
                "phase",
                np.linspace(0.0, 2.0 * np.pi, setup.n_points),
                {"units": "rad", "long_name": "phase ωt"},
            ),
        }
    )
    dims3 = ("law", "damage_rate", "phase")
    ds["displacement"] = (dims3, disp, {"units": "m", "long_name": "relative displacement d"})
    ds["force"] = (dims3, force, {"units": "N", "long_name": "bearing force F"})
    ds["stiffness"] = ("damage_rate", k_d, {"units": "N/m", "long_name": "K_d = (1 − μ) K₀"})
    dims2 = ("law", "damage_rate")
    ds["damping"] = (dims2, damping, {"units": "N s/m", "long_name": "damping C_d"})
    ds["loop_area"] = (dims2, area, {"units": "J", "long_name": "loop area ∮F dd (quadrature)"})
    ds["loop_area_closed_form"] = (
        dims2,
        loop_area(damping, setup.frequency_rad_per_s, setup.amplitude_m),
        {"units": "J", "long_name": "loop area π C ω d_m²"},
    )
    ds["equivalent_loss_factor"] = (
        dims2,
        damping * setup.frequency_rad_per_s / k_d[None, :],
        {"units": "1", "long_name": "equivalent loss factor C ω / K_d"},
    )
    ds.attrs.update(
        intact_stiffness_N_per_m=setup.intact_stiffness_N_per_m,
        loss_factor=setup.loss_factor,
        frequency_rad_per_s=setup.frequency_rad_per_s,
        amplitude_m=setup.amplitude_m,
        slope_angle_deg=setup.slope_angle_deg,
    )
    return ds
