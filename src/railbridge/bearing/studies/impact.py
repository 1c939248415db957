r"""Impact test of a mass on a damaged laminated rubber bearing (seed §2.3, Fig 4–5).

Zhuang's test (seed ref [11]): a 100 kg mass block on a laminated rubber bearing of elastic
modulus 584 MPa is struck by a 10 kN impact; the frequency and the attenuation rate of the
free vibration are measured. Here the bearing is the seed's damage model in the vertical
direction, K_d = (1 − μ) E A / T_r and C from the chosen law, the impact a half-sine pulse,
and the response is integrated in time (Newmark, :mod:`railbridge.fem.newmark`). The
frequency and the decay are then read off the simulated signal, like in a test, and set next
to the closed-form single-degree-of-freedom values

.. math:: \omega_n = \sqrt{K_d/m},\quad \zeta = \frac{C}{2 m \omega_n},\quad
   f_d = \frac{\omega_n\sqrt{1-\zeta^2}}{2\pi},\quad
   \delta = \frac{2\pi\zeta}{\sqrt{1-\zeta^2}},\quad r = 1 - e^{-\delta}

(δ the logarithmic decrement, r the attenuation rate: the fraction by which each peak is
smaller than the one before).

The bearing's plan area and rubber thickness are not given in the seed; the defaults
(0.15 m × 0.10 m, 20 mm of rubber) are an assumption for a laboratory specimen. The 584 MPa is
taken as the bearing's effective compression modulus E_c, so K = E_c A / T_r.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import StrEnum

import numpy as np
import xarray as xr
from numpy.typing import NDArray

from railbridge.bearing.law_objects import LawParameters, bearing_law
from railbridge.bearing.laws import damaged_stiffness
from railbridge.cost import check_memory
from railbridge.fem.newmark import newmark_linear
from railbridge.params.scenario import BearingLaw

__all__ = [
    "ImpactReference",
    "ImpactSetup",
    "closed_form_sdof",
    "estimated_bytes",
    "free_vibration_peaks",
    "run_impact",
]


class ImpactReference(StrEnum):
    """Frequency at which the loop law's loss factor is evaluated in the impact test."""

    NATURAL = "natural"  # the damaged system's own natural frequency (material loss factor)
    INTACT = "intact"  # the intact bearing's natural frequency, for every damage rate


@dataclass(frozen=True)
class ImpactSetup:
    """Parameters of the impact test (seed §2.3); SI units in the names."""

    mass_kg: float = 100.0  # seed §2.3
    youngs_modulus_Pa: float = 584e6  # seed §2.3
    bearing_area_m2: float = 0.015  # A: 0.15 m x 0.10 m specimen (not in the seed)
    rubber_thickness_m: float = 0.02  # A: total rubber thickness (not in the seed)
    impact_force_N: float = 10e3  # seed §2.3
    pulse_duration_s: float = 1e-3  # A: half-sine impact pulse duration
    law: BearingLaw = BearingLaw.LOOP
    loss_factor: float = 0.25  # parameters.md §5
    reference: ImpactReference = ImpactReference.NATURAL
    slope_angle_deg: float = 60.0  # only for law = slope_angle
    damage_rates: tuple[float, ...] = (0.0, 0.2, 0.4, 0.6, 0.8)  # seed §2.2
    n_cycles: int = 12  # free-vibration cycles simulated (of the slowest case)
    steps_per_period: int = 400  # Newmark period error ≈ (2π/400)²/12 ≈ 2e-5

    def __post_init__(self) -> None:
        for name in (
            "mass_kg",
            "youngs_modulus_Pa",
            "bearing_area_m2",
            "rubber_thickness_m",
            "impact_force_N",
            "pulse_duration_s",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value}; allowed: finite and > 0")
        if not (math.isfinite(self.loss_factor) and self.loss_factor >= 0.0):
            raise ValueError(f"loss_factor = {self.loss_factor}; allowed: finite and >= 0")
        # the slope-angle law C = (1 + K tan α)/(tan² α − 1) is singular at 45°, needs tan α
        # finite (α < 90°) and gives C < 0 below 45°: a damper that feeds energy in, which a
        # time integration turns into growth; checked for every law so a bad value never
        # passes silently
        if not 45.0 < self.slope_angle_deg < 90.0:
            raise ValueError(
                f"slope_angle_deg = {self.slope_angle_deg}; allowed: 45 < angle < 90 (below 45 "
                "the closed form gives negative damping; 45 is singular)"
            )
        if any(not 0.0 <= mu < 1.0 for mu in self.damage_rates) or not self.damage_rates:
            raise ValueError(f"damage_rates = {self.damage_rates}; allowed: 0 <= rate < 1")
        if self.n_cycles < 4:
            raise ValueError(f"n_cycles = {self.n_cycles}; allowed: >= 4")
        if self.steps_per_period < 50:
            raise ValueError(f"steps_per_period = {self.steps_per_period}; allowed: >= 50")

    @property
    def intact_stiffness_N_per_m(self) -> float:
        """K₀ = E A / T_r."""
        return self.youngs_modulus_Pa * self.bearing_area_m2 / self.rubber_thickness_m

    def with_(self, **changes: object) -> ImpactSetup:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)  # type: ignore[arg-type]


def _stiffness_damping(setup: ImpactSetup) -> tuple[NDArray, NDArray]:
    mu = np.asarray(setup.damage_rates)
    k0 = setup.intact_stiffness_N_per_m
    k = damaged_stiffness(k0, mu)
    # the loop law's reference frequency; the other laws do not read it
    if setup.reference is ImpactReference.NATURAL:
        omega = np.sqrt(k / setup.mass_kg)
    else:
        omega = np.full_like(k, math.sqrt(k0 / setup.mass_kg))
    parameters = LawParameters(setup.loss_factor, omega, setup.slope_angle_deg)
    return k, bearing_law(setup.law).damping(k, parameters)


def closed_form_sdof(mass_kg: float, stiffness: NDArray, damping: NDArray) -> dict[str, NDArray]:
    """Damped natural frequency, log decrement and attenuation rate of m ẍ + c ẋ + k x = 0.

    Over-damped systems (ζ ≥ 1) do not oscillate: their frequency, decrement and attenuation
    rate are NaN.
    """
    k = np.asarray(stiffness, dtype=float)
    c = np.asarray(damping, dtype=float)
    omega_n = np.sqrt(k / mass_kg)
    zeta = c / (2.0 * mass_kg * omega_n)
    under = zeta < 1.0
    root = np.sqrt(np.where(under, 1.0 - zeta**2, np.nan))
    delta = 2.0 * np.pi * zeta / root
    return {
        "natural_frequency_Hz": omega_n / (2.0 * np.pi),
        "damping_ratio": zeta,
        "damped_frequency_Hz": omega_n * root / (2.0 * np.pi),
        "log_decrement": delta,
        "attenuation_rate": 1.0 - np.exp(-delta),
    }


def free_vibration_peaks(
    time_s: NDArray, displacement: NDArray, velocity: NDArray, t_start_s: float
) -> tuple[NDArray, NDArray]:
    """Times and heights of the displacement maxima after ``t_start_s``.

    A maximum is where the velocity changes sign from + to −; its time comes from linear
    interpolation of the velocity zero and its height from the parabola through the three
    samples around it (errors O(Δt²)).
    """
    t, u, v = (np.asarray(a, dtype=float) for a in (time_s, displacement, velocity))
    i = np.nonzero((v[:-1] > 0.0) & (v[1:] <= 0.0) & (t[:-1] >= t_start_s))[0]
    i = i[(i >= 1) & (i + 1 < t.size)]
    frac = v[i] / (v[i] - v[i + 1])
    t_peak = t[i] + frac * (t[i + 1] - t[i])
    # parabola through (i-1, i, i+1) — or (i, i+1, i+2) when the peak is nearer i+1
    j = np.where(frac > 0.5, i + 1, i)
    j = np.minimum(j, t.size - 2)
    y0, y1, y2 = u[j - 1], u[j], u[j + 1]
    denom = y0 - 2.0 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(denom != 0.0, 0.5 * (y0 - y2) / denom, 0.0)
    peak = y1 - 0.25 * (y0 - y2) * s
    keep = peak > 0.0
    return t_peak[keep], peak[keep]


def _measure(time_s: NDArray, u: NDArray, v: NDArray, t_start_s: float, n_use: int) -> NDArray:
    """Frequency, log decrement, attenuation rate and amplitude ratio from the signal."""
    t_pk, x_pk = free_vibration_peaks(time_s, u, v, t_start_s)
    if t_pk.size < 3 or x_pk[0] <= 1e-9 * np.max(np.abs(u)):
        return np.full(4, np.nan)  # no free oscillation (over-damped)
    t_pk, x_pk = t_pk[:n_use], x_pk[:n_use]
    n = t_pk.size - 1
    period = (t_pk[-1] - t_pk[0]) / n
    delta = math.log(x_pk[0] / x_pk[-1]) / n
    ratio = float(np.mean(x_pk[:-1] / x_pk[1:]))
    return np.array([1.0 / period, delta, 1.0 - math.exp(-delta), ratio])


def _time_grid(setup: ImpactSetup) -> tuple[float, float]:
    """Time step and number of steps (a float, possibly huge) of the impact simulation.

    Δt resolves the stiffest case's period with ``steps_per_period`` steps and the pulse with
    20; the run covers the pulse and ``n_cycles`` periods of the softest case.
    """
    k = damaged_stiffness(setup.intact_stiffness_N_per_m, np.asarray(setup.damage_rates))
    omega_max = math.sqrt(float(np.max(k)) / setup.mass_kg)
    omega_min = math.sqrt(float(np.min(k)) / setup.mass_kg)
    dt = 2.0 * math.pi / omega_max / setup.steps_per_period
    dt = min(dt, setup.pulse_duration_s / 20.0)  # resolve the pulse too
    t_end = setup.pulse_duration_s + setup.n_cycles * 2.0 * math.pi / omega_min
    return dt, t_end / dt


def estimated_bytes(setup: ImpactSetup) -> float:
    """Bytes of the arrays :func:`run_impact` allocates, from its time grid.

    Per time point: the Newmark displacement, velocity and acceleration of every damage rate
    (3 × n_rates float64), plus the time, the pulse and their temporaries (about 5 more).
    """
    _, n_steps = _time_grid(setup)
    return 8.0 * (n_steps + 1.0) * (3 * len(setup.damage_rates) + 5)


def run_impact(
    setup: ImpactSetup | None = None, *, max_memory_bytes: float | None = None
) -> xr.Dataset:
    """Simulate the impact test for every damage rate and measure the free vibration.

    Parameters
    ----------
    setup
        The test's parameters (default: :class:`ImpactSetup`).
    max_memory_bytes
        Refuse the run if :func:`estimated_bytes` exceeds this (default:
        :func:`railbridge.cost.memory_limit_bytes`).

    Returns
    -------
    xarray.Dataset
        Dimension ``damage_rate``; time histories ``displacement`` / ``velocity`` over
        (damage_rate, time); closed-form and simulated ``*_frequency_Hz``, ``*_log_decrement``,
        ``*_attenuation_rate``, plus ``simulated_amplitude_ratio`` (successive peaks).

    Raises
    ------
    railbridge.errors.InputError
        If the histories would store more than the memory limit (checked before allocating).
    """
    setup = setup or ImpactSetup()
    dt, n_steps_float = _time_grid(setup)
    check_memory(
        f"bearing impact ({n_steps_float:.3g} time steps of {dt:.3g} s × "
        f"{len(setup.damage_rates)} damage rates; steps_per_period = {setup.steps_per_period}, "
        f"n_cycles = {setup.n_cycles})",
        estimated_bytes(setup),
        max_memory_bytes,
        advice="lower steps_per_period, n_cycles or the largest damage rate",
    )
    k, c = _stiffness_damping(setup)
    closed = closed_form_sdof(setup.mass_kg, k, c)
    n_steps = math.ceil(n_steps_float)
    t = dt * np.arange(n_steps + 1)
    pulse = np.where(
        t <= setup.pulse_duration_s,
        setup.impact_force_N * np.sin(np.pi * t / setup.pulse_duration_s),
        0.0,
    )
    hist = newmark_linear(
        np.full((k.size, 1, 1), setup.mass_kg),
        c[:, None, None],
        k[:, None, None],
        pulse[:, None],
        dt,
    )
    u = hist.displacement[:, :, 0].T
    v = hist.velocity[:, :, 0].T
    n_use = 6  # the first six peaks: well above round-off for every damping in range
    measured = np.array(
        [_measure(t, u[b], v[b], setup.pulse_duration_s, n_use) for b in range(k.size)]
    )
    mu = np.asarray(setup.damage_rates)
    coords = {"damage_rate": ("damage_rate", mu, {"units": "1", "long_name": "damage rate μ"})}
    ds = xr.Dataset(coords=coords)
    ds = ds.assign_coords(time=("time", t, {"units": "s", "long_name": "time"}))
    ds["displacement"] = (
        ("damage_rate", "time"),
        u,
        {"units": "m", "long_name": "mass displacement"},
    )
    ds["velocity"] = (("damage_rate", "time"), v, {"units": "m/s", "long_name": "mass velocity"})
    ds["impact_force"] = ("time", pulse, {"units": "N", "long_name": "impact force"})
    ds["stiffness"] = (
        "damage_rate",
        k,
        {"units": "N/m", "long_name": "damaged bearing stiffness K_d"},
    )
    ds["damping"] = ("damage_rate", c, {"units": "N s/m", "long_name": "bearing damping C_d"})
    ds["damping_ratio"] = ("damage_rate", closed["damping_ratio"], {"units": "1", "long_name": "ζ"})
    for name, units, values in (
        ("frequency_Hz", "Hz", (closed["damped_frequency_Hz"], measured[:, 0])),
        ("log_decrement", "1", (closed["log_decrement"], measured[:, 1])),
        ("attenuation_rate", "1", (closed["attenuation_rate"], measured[:, 2])),
    ):
        ds[f"closed_form_{name}"] = (
            "damage_rate",
            values[0],
            {"units": units, "long_name": f"closed-form {name}"},
        )
        ds[f"simulated_{name}"] = (
            "damage_rate",
            values[1],
            {"units": units, "long_name": f"simulated {name}"},
        )
    ds["simulated_amplitude_ratio"] = (
        "damage_rate",
        measured[:, 3],
        {"units": "1", "long_name": "successive-peak amplitude ratio x_i / x_(i+1)"},
    )
    ds.attrs.update(
        law=setup.law.value,
        reference=setup.reference.value,
        mass_kg=setup.mass_kg,
        youngs_modulus_Pa=setup.youngs_modulus_Pa,
        bearing_area_m2=setup.bearing_area_m2,
        rubber_thickness_m=setup.rubber_thickness_m,
        impact_force_N=setup.impact_force_N,
        pulse_duration_s=setup.pulse_duration_s,
        loss_factor=setup.loss_factor,
        time_step_s=dt,
        integrator="Newmark average acceleration",
    )
    return ds
