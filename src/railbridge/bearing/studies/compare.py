r"""The seed's §3 comparison: a beam on two bearings under a harmonic force (seed Fig 7–10).

A simply supported beam A–C rests on one bearing at each end (vertical spring–dampers of the
bearing law) and carries a harmonic force F(t) = F₀ sin ωt at B. It starts from rest. The
response is computed with the proposed (loop or slope-angle) law and with the linear law
(seed eq 14) for each damage rate: displacement and acceleration at B, support forces F_A and
F_C (seed Fig 8), their amplitude spectra (Fig 9) and peak values against μ (Fig 10).

The seed gives F₀ = 1e4 N and ω = 0.2 rad/s; the other parameters of its Fig 7 are not in
the text. The defaults here are the default bridge's girder (31.5 m span, EI = 3.45e10 ×
10.95 N m², 36 t/m) on two vertical bearings of 6e9 N/m with loss factor 0.25, the loop law
evaluated at the excitation frequency (ω in seed eq 2 is "the frequency of excitation"). The
beam itself is undamped, so every difference between the laws comes from the bearings.

What to expect physically: at ω = 0.2 rad/s the response is quasi-static except for the free
vibration that the start excites. The loop law makes each bearing a complex stiffness
K_d(1 + iη) at ω, so the quasi-static bearing displacement shrinks by 1/√(1 + η²) (≈3 % for
η = 0.25) and lags; the support forces still sum to F (statics). The free vibration rings
undamped in the linear model and is damped out in the proposed one — the "obvious difference
in the frequency domain" the seed reports.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from enum import StrEnum

import numpy as np
import xarray as xr

from railbridge.bearing.law_objects import LawParameters, bearing_law
from railbridge.bearing.laws import damaged_stiffness
from railbridge.cost import check_memory
from railbridge.fem.newmark import newmark_linear
from railbridge.fem.planar_beam import uniform_planar_beam
from railbridge.params.scenario import BearingLaw

__all__ = ["CompareSetup", "DamagedSupport", "estimated_bytes", "run_compare"]


class DamagedSupport(StrEnum):
    """Which bearing(s) of the comparison beam carry the damage."""

    A = "A"
    C = "C"
    BOTH = "both"


@dataclass(frozen=True)
class CompareSetup:
    """Parameters of the beam-on-bearings comparison (seed §3, Fig 7); SI units in names."""

    force_amplitude_N: float = 1e4  # seed §3
    frequency_rad_per_s: float = 0.2  # seed §3
    length_m: float = 31.5  # A: default bridge span
    load_position_ratio: float = 0.5  # A: B at mid-span
    bending_stiffness_N_m2: float = 3.45e10 * 10.95  # A: default girder E I
    mass_per_length_kg_per_m: float = 36e3  # A: default girder
    bearing_stiffness_N_per_m: float = 6e9  # parameters.md §5, per bearing
    loss_factor: float = 0.25  # parameters.md §5
    proposed_law: BearingLaw = BearingLaw.LOOP
    slope_angle_deg: float = 60.0  # only for proposed_law = slope_angle
    damaged: DamagedSupport = DamagedSupport.BOTH
    damage_rates: tuple[float, ...] = (0.0, 0.2, 0.4, 0.6, 0.8)
    n_elements: int = 16
    n_periods: float = 2.0  # simulated excitation periods
    time_step_s: float = 2e-3  # resolves the bearing bounce mode (~16 Hz) with Ω ≈ 0.2
    output_interval_s: float = 0.01  # sampling of the stored time histories
    spectrum_max_frequency_Hz: float = 50.0  # highest frequency kept in the spectra

    def __post_init__(self) -> None:
        for name in (
            "force_amplitude_N",
            "frequency_rad_per_s",
            "length_m",
            "bending_stiffness_N_m2",
            "mass_per_length_kg_per_m",
            "bearing_stiffness_N_per_m",
            "n_periods",
            "time_step_s",
            "output_interval_s",
            "spectrum_max_frequency_Hz",
        ):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} = {value}; allowed: finite and > 0")
        if not 0.0 < self.load_position_ratio < 1.0:
            raise ValueError(
                f"load_position_ratio = {self.load_position_ratio}; allowed: 0 < ratio < 1"
            )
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
        if self.proposed_law is BearingLaw.LINEAR:
            raise ValueError(
                "proposed_law must be 'loop' or 'slope_angle' (linear is the reference)"
            )
        if any(not 0.0 <= mu < 1.0 for mu in self.damage_rates) or not self.damage_rates:
            raise ValueError(f"damage_rates = {self.damage_rates}; allowed: 0 <= rate < 1")
        if self.n_elements < 2:
            raise ValueError(f"n_elements = {self.n_elements}; allowed: >= 2")
        if self.output_interval_s < self.time_step_s:
            raise ValueError(
                f"output_interval_s = {self.output_interval_s}; "
                f"allowed: >= time_step_s = {self.time_step_s}"
            )

    def with_(self, **changes: object) -> CompareSetup:
        """A copy with some fields changed (validated again)."""
        return replace(self, **changes)  # type: ignore[arg-type]


def _support_properties(setup: CompareSetup, law: BearingLaw) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and damping (n_rates, 2) of the bearings at A and C under ``law``."""
    mu = np.asarray(setup.damage_rates)[:, None] * np.array(
        [
            setup.damaged in (DamagedSupport.A, DamagedSupport.BOTH),
            setup.damaged in (DamagedSupport.C, DamagedSupport.BOTH),
        ],
        dtype=float,
    )
    k = damaged_stiffness(setup.bearing_stiffness_N_per_m, mu)
    # the loop law is evaluated at the excitation frequency (seed eq 2)
    parameters = LawParameters(setup.loss_factor, setup.frequency_rad_per_s, setup.slope_angle_deg)
    return k, bearing_law(law).damping(k, parameters)


def _amplitude_spectrum(signal: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Single-sided amplitude spectrum 2|X(f)|/N of the last axis (DC halved back)."""
    n = signal.shape[-1]
    spec = np.abs(np.fft.rfft(signal, axis=-1)) * 2.0 / n
    spec[..., 0] *= 0.5
    return np.fft.rfftfreq(n, dt), spec


def _n_steps(setup: CompareSetup) -> float:
    """Time steps of ``n_periods`` excitation periods (a float: may be huge before the check)."""
    return setup.n_periods * 2.0 * math.pi / setup.frequency_rad_per_s / setup.time_step_s


def _estimated_parts(setup: CompareSetup) -> tuple[float, float]:
    """Bytes of the dense matrices and of the time histories (see :func:`estimated_bytes`)."""
    n_dof = 2.0 * (setup.n_elements + 1)
    n_batch = 2 * len(setup.damage_rates)
    n_time = _n_steps(setup) + 1.0
    return 8.0 * (2 + 5 * n_batch) * n_dof**2, 8.0 * n_time * (n_dof + 14 * n_batch + 3)


def estimated_bytes(setup: CompareSetup) -> float:
    """Bytes of the arrays :func:`run_compare` allocates, before allocating any.

    With n = 2 (n_elements + 1) DOFs, b = 2 n_rates systems (two laws) and N time points:
    the dense beam K and M and, per system, K, C and the three n × n temporaries of the
    Newmark effective stiffness and its inverse, (2 + 5 b) n²; the load history N n; the
    recorded u, u̇, ü of three DOFs, the support forces, spectra and peaks, about 14 b N.
    """
    matrices, histories = _estimated_parts(setup)
    return matrices + histories


def _check_size(setup: CompareSetup, max_memory_bytes: float | None) -> None:
    """Refuse, before allocating, a run that would store more than the memory limit."""
    matrices, histories = _estimated_parts(setup)
    check_memory(
        f"bearing compare (n_elements = {setup.n_elements}, {_n_steps(setup):.3g} time steps "
        f"of time_step_s = {setup.time_step_s:g} over n_periods = {setup.n_periods:g})",
        matrices + histories,
        max_memory_bytes,
        advice="lower n_elements (dense matrices)"
        if matrices > histories
        else "raise time_step_s or lower n_periods (time histories)",
    )


def run_compare(
    setup: CompareSetup | None = None, *, max_memory_bytes: float | None = None
) -> xr.Dataset:
    """Solve the beam on two bearings with the proposed and the linear law.

    Parameters
    ----------
    setup
        The comparison's parameters (default: :class:`CompareSetup`).
    max_memory_bytes
        Refuse the run if :func:`estimated_bytes` exceeds this (default:
        :func:`railbridge.cost.memory_limit_bytes`).

    Returns
    -------
    xarray.Dataset
        Dimensions ``law`` (proposed law, "linear"), ``damage_rate``, ``time``, ``frequency``.
        Time histories ``displacement_B``, ``acceleration_B``, ``force_A``, ``force_C``; their
        amplitude spectra ``*_spectrum``; peak absolute values ``peak_*`` over (law,
        damage_rate). Upward displacement and upward support force on the beam positive.

    Raises
    ------
    railbridge.errors.InputError
        If the run would store more than the memory limit (checked before allocating).
    """
    setup = setup or CompareSetup()
    _check_size(setup, max_memory_bytes)
    k_beam, m_beam, x_nodes = uniform_planar_beam(
        setup.bending_stiffness_N_m2,
        setup.mass_per_length_kg_per_m,
        setup.length_m,
        setup.n_elements,
    )
    n_dof = k_beam.shape[0]
    w_a, w_c = 0, 2 * setup.n_elements
    node_b = round(setup.load_position_ratio * setup.n_elements)
    w_b = 2 * node_b
    laws = (setup.proposed_law, BearingLaw.LINEAR)
    n_rates = len(setup.damage_rates)
    k_all = np.repeat(k_beam[None], 2 * n_rates, axis=0)
    c_all = np.zeros_like(k_all)
    supports = []
    for li, law in enumerate(laws):
        k_s, c_s = _support_properties(setup, law)
        supports.append((k_s, c_s))
        for r in range(n_rates):
            b = li * n_rates + r
            for j, dof in enumerate((w_a, w_c)):
                k_all[b, dof, dof] += k_s[r, j]
                c_all[b, dof, dof] += c_s[r, j]

    dt = setup.time_step_s
    n_steps = math.ceil(_n_steps(setup))
    t = dt * np.arange(n_steps + 1)
    load = np.zeros((n_steps + 1, n_dof))
    # downward force at B (z up): the beam deflects downwards, supports push up
    load[:, w_b] = -setup.force_amplitude_N * np.sin(setup.frequency_rad_per_s * t)
    hist = newmark_linear(m_beam, c_all, k_all, load, dt, record=[w_a, w_b, w_c])

    shape = (2, n_rates, -1)
    u = hist.displacement.transpose(1, 2, 0)  # (batch, 3, time), full rate
    v = hist.velocity.transpose(1, 2, 0)
    a = hist.acceleration.transpose(1, 2, 0)
    k_sup = np.concatenate([s[0] for s in supports])  # (batch, 2)
    c_sup = np.concatenate([s[1] for s in supports])
    # support force on the beam, upward positive: −(K u + C u̇) at the bearing point
    f_a = -(k_sup[:, 0, None] * u[:, 0] + c_sup[:, 0, None] * v[:, 0])
    f_c = -(k_sup[:, 1, None] * u[:, 2] + c_sup[:, 1, None] * v[:, 2])
    series = {
        "displacement_B": (u[:, 1].reshape(shape), "m", "vertical displacement at B"),
        "acceleration_B": (a[:, 1].reshape(shape), "m/s2", "vertical acceleration at B"),
        "force_A": (f_a.reshape(shape), "N", "support force F_A on the beam"),
        "force_C": (f_c.reshape(shape), "N", "support force F_C on the beam"),
    }
    # Peaks and spectra come from the full-rate signal (the undamped higher modes of the linear
    # model would alias into a decimated spectrum); only the stored histories are decimated.
    stride = max(1, round(setup.output_interval_s / dt))
    freq, _ = _amplitude_spectrum(np.zeros(n_steps + 1), dt)
    keep = freq <= setup.spectrum_max_frequency_Hz
    ds = xr.Dataset(
        coords={
            "law": ("law", [law.value for law in laws], {"long_name": "bearing law"}),
            "damage_rate": ("damage_rate", np.asarray(setup.damage_rates), {"units": "1"}),
            "time": ("time", t[::stride], {"units": "s"}),
            "frequency": ("frequency", freq[keep], {"units": "Hz"}),
        }
    )
    for name, (values, units, long_name) in series.items():
        ds[name] = (
            ("law", "damage_rate", "time"),
            values[..., ::stride],
            {"units": units, "long_name": long_name},
        )
        ds[f"{name}_spectrum"] = (
            ("law", "damage_rate", "frequency"),
            _amplitude_spectrum(values, dt)[1][..., keep],
            {"units": units, "long_name": f"amplitude spectrum of {long_name}"},
        )
        ds[f"peak_{name}"] = (
            ("law", "damage_rate"),
            np.max(np.abs(values), axis=-1),
            {"units": units, "long_name": f"peak |{long_name}|"},
        )
    ds.attrs.update(
        force_amplitude_N=setup.force_amplitude_N,
        frequency_rad_per_s=setup.frequency_rad_per_s,
        length_m=setup.length_m,
        load_position_m=float(x_nodes[node_b]),
        bending_stiffness_N_m2=setup.bending_stiffness_N_m2,
        mass_per_length_kg_per_m=setup.mass_per_length_kg_per_m,
        bearing_stiffness_N_per_m=setup.bearing_stiffness_N_per_m,
        loss_factor=setup.loss_factor,
        damaged=setup.damaged.value,
        time_step_s=dt,
        integrator="Newmark average acceleration",
        beam_damping="none (bearings only)",
    )
    return ds
