r"""Influence lines of the measured channels, for any bearing damage: the forward model of
the quasi-static features (:mod:`railbridge.identify.quasistatic`).

While the train is on the bridge, each displacement or force channel c carries the static
response to the axle loads at their current positions, plus the dynamic response and the
wheel-force variations of the track irregularity. Low-passed well below the lowest
structural mode (:data:`LOWPASS_HZ`), what is left is mostly the static part,

.. math:: y_c(t) = -\sum_a \sum_{w=L,R} P_{aw}\, α(x_a)\, \big(R_{w}(x_a)\, K^{-1} r_c^T\big),
          \qquad x_a(t) = x_\text{end} + L_\text{train} + o_a + v\,(t - t_\text{exit}),

with P the static wheel loads, α the FE blend weight (:func:`railbridge.track.reduced.
blend_weight`), R_w(x) the contact row of wheel w on its rail
(:class:`railbridge.structure.track_lines.TrackGeometry`) and r_c the channel's row over the
structure's DOFs (mid-span DOF, bearing relative displacement d = girder − pier, or k_s d for
a bearing force). By reciprocity K⁻¹r_cᵀ is one solve per channel (Maxwell–Betti; the
influence line of c is the contact-row reading of it). A damage changes only the bearing
springs, K(d) = K₀ + Bᵀ Δ B, and Woodbury's identity gives every damaged structure from the
intact factorisation,

.. math:: K(d)^{-1} = K_0^{-1} - S\,(I + Δ G)^{-1} Δ\, S^T, \qquad S = K_0^{-1} B^T,\; G = B S,

so a hypothesis costs an n_springs × n_springs solve (Hager 1989, SIAM Rev. 31:221).

**Inertia.** Below the cut-off the bridge is not quite static ((f/f₁)² is 9 % at the cut-off
against the first vertical mode), so the prediction keeps the first inertia term of
(K − ω²M)⁻¹ ≈ K⁻¹ + ω²K⁻¹MK⁻¹: u ≈ K⁻¹F − K⁻¹MK⁻¹F̈. With Woodbury for both inverses its
damaged form needs the lines of K₀⁻¹MW (W = K₀⁻¹Rᵀ) and T = K₀⁻¹MS, and SᵀMW, SᵀMS
(:func:`bearing_terms`). Damping's first-order term, odd about the load's peak, is left out.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse.linalg as spla
from numpy.typing import NDArray

from railbridge.bridge.girder import span_geometry
from railbridge.identify.forward import ModalBasis
from railbridge.identify.table import Channel, channel_locations
from railbridge.indices.filters import lowpass
from railbridge.params.scenario import Scenario, TrainModel
from railbridge.solver.trains import TRAIN_MODELS
from railbridge.structure.model import Structure
from railbridge.structure.track_lines import track_geometry
from railbridge.track.reduced import blend_weight

__all__ = [
    "LOWPASS_HZ",
    "STATION_STEP_M",
    "Components",
    "QuasiStaticModel",
    "RecordedPassage",
    "bearing_terms",
    "components",
    "correction",
    "force_factor",
    "force_stiffness",
    "passage_of",
    "quasi_static_model",
    "signals",
    "structure_model",
]

#: Low-pass cut-off: 0.4 × the lowest family (longitudinal 1, 3.92 Hz on the default bridge).
#: A 4th-order Butterworth run forwards and backwards passes 5.2 Hz (vertical 1) at 1e-3 of its
#: amplitude; a one-car passage at 350 km/h over 32.6 m (0.6 s) keeps most of its weight
#: signal below it.
LOWPASS_HZ = 1.6
#: Influence lines are tabulated at this spacing and interpolated linearly (the rail's
#: elements are 0.6 m; the low-pass smooths what is left).
STATION_STEP_M = 0.1


@dataclass(frozen=True)
class RecordedPassage:
    """What the record says of the train: axle offsets (≤ 0 behind the leading axle), static
    axle loads, speed and the time its last axle left the bridge end; and where the bridge
    starts and ends."""

    axle_offsets_m: NDArray
    axle_loads_N: NDArray
    speed_m_per_s: float
    exit_time_s: float
    bridge_start_m: float
    bridge_end_m: float

    @property
    def duration_s(self) -> float:
        """From the first axle onto the bridge to the last axle off it."""
        length = -float(np.min(self.axle_offsets_m))
        return (self.bridge_end_m - self.bridge_start_m + length) / self.speed_m_per_s

    def axle_positions(self, time_s: NDArray) -> NDArray:
        """x (n_axles, n_t) of every axle at ``time_s`` (module docstring)."""
        length = -float(np.min(self.axle_offsets_m))
        lead = self.bridge_end_m + length + self.speed_m_per_s * (time_s - self.exit_time_s)
        return lead[None, :] + self.axle_offsets_m[:, None]

    def window(self, time_s: NDArray) -> NDArray:
        """The samples from one filter period before the first axle enters the bridge to one
        after the last leaves (the passage's weight signal, with the filter's spread)."""
        pad = 1.0 / LOWPASS_HZ
        enter = self.exit_time_s - self.duration_s
        return (time_s >= enter - pad) & (time_s <= self.exit_time_s + pad)


def passage_of(
    scenario: Scenario, exit_time_s: float, speed_km_per_h: float | None, n_cars: int | None
) -> RecordedPassage:
    """The passage of ``scenario``'s train (``n_cars`` and speed replaced where measured)."""
    cfg = scenario.train
    if n_cars is not None:
        cfg = cfg.model_copy(update={"n_cars": int(n_cars)})
    if speed_km_per_h is not None:
        cfg = cfg.model_copy(update={"speed_km_per_h": float(speed_km_per_h)})
    # the forward model carries the train's weight as moving forces
    consist = TRAIN_MODELS[TrainModel.MOVING_FORCE].consist(cfg)
    geo = span_geometry(scenario.bridge)
    return RecordedPassage(
        axle_offsets_m=consist.axle_offsets_m,
        axle_loads_N=consist.axle_loads_N,
        speed_m_per_s=cfg.speed_m_per_s,
        exit_time_s=float(exit_time_s),
        bridge_start_m=float(np.min(geo.girder_start_m)),
        bridge_end_m=float(np.max(geo.girder_end_m)),
    )


@dataclass(frozen=True)
class QuasiStaticModel:
    """The intact structure's influence lines and the bearings' correction terms.

    On the station grid ``x_m`` (n_x,), for a downward unit axle load (half on each rail):
    ``lines`` (n_x, n_ch) the channels' intact influence lines (displacement rows; a bearing
    force channel is its spring's deformation, scaled by k_s at prediction);
    ``bearing_lines`` (n_x, n_s) those of Sᵀ (the bearing deformations, intact);
    ``compliance`` G (n_s, n_s); ``rs`` (n_ch, n_s) R S; the intact spring stiffness k₀; the
    spring of each bearing channel (−1 for a mid-span one); and the terms of the inertia
    correction (module docstring): the lines of K₀⁻¹MW and K₀⁻¹MS, SᵀMW, SᵀMS.
    """

    channels: tuple[Channel, ...]
    x_m: NDArray
    lines: NDArray
    bearing_lines: NDArray
    compliance: NDArray
    rs: NDArray
    spring_stiffness_N_per_m: NDArray
    spring: NDArray
    spring_labels: tuple[str, ...]
    inertia_lines: NDArray  # (n_x, n_ch) lines of K₀⁻¹ M W
    inertia_bearing_lines: NDArray  # (n_x, n_s) lines of T = K₀⁻¹ M S
    smw: NDArray  # Sᵀ M W (n_s, n_ch)
    sms: NDArray  # Sᵀ M S (n_s, n_s)

    @property
    def force_spring(self) -> NDArray:
        """The spring of each force channel (−1 for the others)."""
        force = np.array([ch.kind == "force" for ch in self.channels], dtype=bool)
        return np.where(force, self.spring, -1)


def _channel_row_matrix(structure: Structure, channels: tuple[Channel, ...]) -> tuple:
    """Dense rows (n_ch, n) of the channels' displacements and their springs (−1 for a
    mid-span channel)."""
    dof, spring = channel_locations(structure, channels)
    b = structure.bearing_relative
    rows = np.zeros((len(channels), structure.n_dofs))
    for i, (d, s) in enumerate(zip(dof, spring, strict=True)):
        if s >= 0:
            rows[i] = b[[s]].toarray()[0]
        else:
            rows[i, d] = 1.0
    return rows, spring


def quasi_static_model(basis: ModalBasis, channels: tuple[Channel, ...]) -> QuasiStaticModel:
    """The model of the identification's intact structure (:func:`structure_model`)."""
    return structure_model(basis.structure, basis.scenario, channels)


def structure_model(
    structure: Structure, scenario: Scenario, channels: tuple[Channel, ...]
) -> QuasiStaticModel:
    """Factor ``structure``'s K once and tabulate the influence lines (module docstring);
    its bearing springs, as built, are the reference k₀ of the Woodbury correction."""
    rows, spring = _channel_row_matrix(structure, channels)
    b = structure.bearing_relative.toarray()
    lu = spla.splu(structure.stiffness.tocsc())
    w = lu.solve(np.ascontiguousarray(rows.T)) if rows.size else np.zeros((structure.n_dofs, 0))
    s = lu.solve(np.ascontiguousarray(b.T))  # S = K₀⁻¹ Bᵀ (n, n_s)
    geo = track_geometry(structure, scenario.track.rail)
    x = np.arange(geo.x_range[0], geo.x_range[1] + 1e-9, STATION_STEP_M)
    contact = geo.rows(x, weight=_blend(scenario, structure, x))

    def lines_of(cols: NDArray) -> NDArray:
        """(n_x, n_cols): a downward unit axle load, half on each rail, does work −w."""
        out = np.empty((x.size, cols.shape[1]))
        for j in range(cols.shape[1]):
            vertical, _ = contact.gather(np.ascontiguousarray(cols[:, j]))
            out[:, j] = -0.5 * vertical.sum(axis=1)
        return out

    mw, ms = structure.mass @ w, structure.mass @ s
    return QuasiStaticModel(
        channels=tuple(channels),
        x_m=x,
        lines=lines_of(w),
        bearing_lines=lines_of(s),
        compliance=b @ s,
        rs=rows @ s,
        spring_stiffness_N_per_m=np.asarray(
            structure.full.bearings.springs.stiffness_N_per_m, float
        ).copy(),
        spring=spring,
        spring_labels=tuple(structure.bearing_labels),
        inertia_lines=lines_of(lu.solve(np.ascontiguousarray(mw))),
        inertia_bearing_lines=lines_of(lu.solve(np.ascontiguousarray(ms))),
        smw=s.T @ mw,
        sms=s.T @ ms,
    )


def _blend(scenario: Scenario, structure: Structure, x: NDArray) -> NDArray:
    """The FE rails' share α(x) of a wheel's load (1 on the bridge; the reduced track
    carries the rest on the approaches)."""
    if structure.full.rail_nodes is None:  # no rails: the wheels load the girders directly
        return np.ones_like(x)
    lo, hi = structure.full.wheel_range_m
    return blend_weight(x, lo, hi, scenario.track.fe_blend_length_m)


def _train_signals(
    x_m: NDArray, lines: NDArray, passage: RecordedPassage, time_s: NDArray
) -> NDArray:
    """Σ_axles P_a line(x_a(t)) of every line (columns of ``lines`` on ``x_m``),
    low-passed: (n_lines, n_t)."""
    x = passage.axle_positions(time_s)
    out = np.zeros((lines.shape[1], time_s.size))
    for load, xa in zip(passage.axle_loads_N, x, strict=True):
        for j in range(lines.shape[1]):
            out[j] += load * np.interp(xa, x_m, lines[:, j], left=0.0, right=0.0)
    return lowpass(out, float(np.median(np.diff(time_s))), LOWPASS_HZ)


@dataclass(frozen=True)
class Components:
    """The low-passed time series a prediction combines (displacement units)."""

    base: NDArray  # Y0 − D²Yw2 (n_ch, n_t): the intact bridge
    term1: NDArray  # −YS + D²YT (n_s, n_t)
    term2: NDArray  # D²YS (n_s, n_t)


def components(model: QuasiStaticModel, passage: RecordedPassage, time_s: NDArray) -> Components:
    """The passage's signals of every line set, in one sweep over the axles; d²/dt² by
    central differences of the low-passed signals."""
    sets = (model.lines, model.bearing_lines, model.inertia_lines, model.inertia_bearing_lines)
    y = _train_signals(model.x_m, np.hstack(sets), passage, time_s)
    y0, ys, yw2, yt = np.split(y, np.cumsum([a.shape[1] for a in sets])[:-1])
    dt = float(np.median(np.diff(time_s)))

    def d2(v: NDArray) -> NDArray:
        return np.gradient(np.gradient(v, dt, axis=-1), dt, axis=-1)

    return Components(y0 - d2(yw2), -ys + d2(yt), d2(ys))


def correction(model: QuasiStaticModel, k: NDArray) -> NDArray:
    """M_d = (I + Δ G)⁻¹ Δ for spring stiffness k (…, n_s): (…, n_s, n_s)."""
    delta = np.asarray(k, float) - model.spring_stiffness_N_per_m
    n = delta.shape[-1]
    a = np.eye(n) + delta[..., :, None] * model.compliance
    return np.linalg.solve(a, delta[..., :, None] * np.eye(n))


def bearing_terms(model: QuasiStaticModel, k: NDArray) -> tuple[NDArray, NDArray]:
    """B₁ = M_d RSᵀ and E = M_d (SᵀMW − SᵀMS B₁), (…, n_s, n_ch), of springs k (…, n_s)."""
    md = correction(model, k)
    b1 = md @ model.rs.T
    return b1, md @ (model.smw - model.sms @ b1)


def force_stiffness(model: QuasiStaticModel, k: NDArray | None = None) -> NDArray:
    """k_s of each force channel's spring in ``k`` (…, n_s) (default: the intact k₀), 1 for
    the other channels: (…, n_ch), what turns a deformation into the channel's units."""
    k = model.spring_stiffness_N_per_m if k is None else np.asarray(k, float)
    spring = model.force_spring
    return np.where(spring >= 0, k[..., np.maximum(spring, 0)], 1.0)


def force_factor(model: QuasiStaticModel, k: NDArray) -> NDArray:
    """k_s(h)/k_s⁰ of each force channel's spring, 1 for the others: (…, n_ch)."""
    return force_stiffness(model, k) / force_stiffness(model)


def signals(
    model: QuasiStaticModel, passage: RecordedPassage, time_s: NDArray, k: NDArray | None = None
) -> NDArray:
    """Low-passed quasi-static response (n_ch, n_t) of every channel to the passage, with
    bearing springs ``k`` (n_s,) (default: the model's own), in the channels' units."""
    time_s = np.asarray(time_s, float)
    comp = components(model, passage, time_s)
    k = model.spring_stiffness_N_per_m if k is None else np.asarray(k, float)
    b1, e = bearing_terms(model, k)
    y = comp.base + b1.T @ comp.term1 + e.T @ comp.term2
    return y * force_stiffness(model, k)[:, None]
