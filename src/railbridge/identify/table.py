"""The hypotheses' modal table: every damage case on a fine grid of rates, by mode family.

A *hypothesis* is one damage case of seed Table 3 at one rate (rate 0: the intact bridge,
the same for every case). For each, :func:`railbridge.identify.forward.damped_modes` gives
the damped modes; the modes of the intact bridge up to :data:`F_MAX_HZ` name the *families*
(:func:`families_of`) and each family is followed along the rate of every case in steps of
:data:`RATE_STEP` by the modal assurance criterion (:func:`track`), so that a feature
"frequency of lateral 1" means the same mode in every hypothesis.

The predicted signal of a mode at a channel (:func:`channel_shapes`) is its displacement
shape (u = Ψv) read by the channel's row, times λ² for an accelerometer and (k + cλ) for a
bearing's force (the damaged bearing's own k and c).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from railbridge.bearing.types import DAMAGE_CASES
from railbridge.identify.forward import (
    GIRDER_SHARE,
    DampedModes,
    ModalBasis,
    PoleFeatures,
    damped_modes,
    scenario_with_damage,
    spring_coefficients,
)
from railbridge.structure.model import Structure

__all__ = [
    "CHANNEL_VARIABLES",
    "RATE_STEP",
    "Channel",
    "ModalTable",
    "channel_locations",
    "channel_shapes",
    "families_of",
    "modal_table",
    "rate_grid_sd",
    "track",
]

#: Step of the rate grid (the hypotheses, and the tracking of the families along it).
RATE_STEP = 0.02
#: Highest damage rate of the table (the scenario allows rates below 1).
MAX_RATE = 0.9
#: Highest frequency of a family (the band of an operational modal analysis of the deck).
F_MAX_HZ = 25.0
_COMPONENT_NAMES = ("longitudinal", "lateral", "vertical", "torsion")

#: Result variables a channel may read, and what they measure.
CHANNEL_VARIABLES: dict[str, str] = {
    "bridge_midspan_vertical_displacement": "displacement",
    "bridge_midspan_lateral_displacement": "displacement",
    "bridge_midspan_vertical_acceleration": "acceleration",
    "bridge_midspan_lateral_acceleration": "acceleration",
    "bearing_force": "force",
    # girder − pier at each bearing spring (railbridge run does not write it yet; a
    # measurement may hold it, and the map can ask what it would add)
    "bearing_deformation": "displacement",
}


@dataclass(frozen=True)
class Channel:
    """One sensor: a result variable at one coordinate value (span number or bearing label)."""

    variable: str
    index: int | str

    @property
    def kind(self) -> str:
        return CHANNEL_VARIABLES[self.variable]

    @property
    def label(self) -> str:
        return f"{self.variable}[{self.index}]"


def families_of(modes: DampedModes, f_max_Hz: float = F_MAX_HZ) -> tuple[NDArray, list[str]]:
    """Indices and names (``vertical 1``, ``lateral 2`` …) of the intact modes up to
    ``f_max_Hz``: a girder mode's name is its dominant girder motion and its order among
    them; a mode the girders carry less than :data:`GIRDER_SHARE` of is ``pier/track k``."""
    keep = np.flatnonzero(modes.frequency_Hz <= f_max_Hz)
    names, count = [], dict.fromkeys((*_COMPONENT_NAMES, "pier/track"), 0)
    for i in keep:
        if modes.girder_share[i] >= GIRDER_SHARE:
            comp = _COMPONENT_NAMES[int(np.argmax(modes.component_share[i]))]
        else:
            comp = "pier/track"
        count[comp] += 1
        names.append(f"{comp} {count[comp]}")
    return keep, names


def _mac(a: NDArray, b: NDArray) -> NDArray:
    """|aᴴb|² / (|a|²|b|²) of every pair of columns (basis coordinates are M-orthonormal)."""
    num = np.abs(a.conj().T @ b) ** 2
    return num / np.outer(np.sum(np.abs(a) ** 2, 0), np.sum(np.abs(b) ** 2, 0))


def track(previous: NDArray, modes: DampedModes) -> NDArray:
    """Index in ``modes`` of each previous family shape (columns of ``previous``), assigned
    one-to-one by the largest total MAC (Hungarian method)."""
    mac = _mac(previous, modes.shapes)
    rows, cols = linear_sum_assignment(-mac)
    out = np.empty(previous.shape[1], dtype=int)
    out[rows] = cols
    return out


@dataclass(frozen=True)
class ModalTable(PoleFeatures):
    """Damped family modes of every hypothesis.

    Arrays are over (case, rate, family): ``cases`` 1..8, ``rates`` 0 … :data:`MAX_RATE`;
    ``shapes`` (case, rate, family, m) in basis coordinates; ``spring_stiffness`` and
    ``spring_damping`` (case, rate, spring) the bearings' coefficients.
    """

    basis: ModalBasis
    families: tuple[str, ...]
    cases: tuple[int, ...]
    rates: NDArray
    poles: NDArray
    shapes: NDArray
    spring_stiffness: NDArray
    spring_damping: NDArray


def modal_table(
    basis: ModalBasis,
    *,
    rate_step: float = RATE_STEP,
    max_rate: float = MAX_RATE,
    f_max_Hz: float = F_MAX_HZ,
) -> ModalTable:
    """Follow the intact families along the rate of every damage case (module docstring)."""
    rates = np.round(np.arange(0.0, max_rate + 1e-9, rate_step), 6)
    base = basis.scenario
    k0, c0 = spring_coefficients(base)
    intact = damped_modes(basis, k0, c0, f_max_Hz=2.0 * f_max_Hz)
    index, names = families_of(intact, f_max_Hz)
    cases = tuple(sorted(DAMAGE_CASES))
    n_c, n_r, n_f = len(cases), rates.size, index.size
    poles = np.empty((n_c, n_r, n_f), complex)
    shapes = np.empty((n_c, n_r, n_f, basis.n_basis), complex)
    k_all = np.empty((n_c, n_r, k0.size))
    c_all = np.empty_like(k_all)
    for ci, case in enumerate(cases):
        prev = intact.shapes[:, index]
        poles[ci, 0], shapes[ci, 0] = intact.poles[index], prev.T
        k_all[ci, 0], c_all[ci, 0] = k0, c0
        for ri in range(1, n_r):
            sc = scenario_with_damage(base, ((case, float(rates[ri])),))
            k, c = spring_coefficients(sc)
            modes = damped_modes(basis, k, c, f_max_Hz=2.0 * f_max_Hz)
            j = track(prev, modes)
            prev = modes.shapes[:, j]
            poles[ci, ri], shapes[ci, ri] = modes.poles[j], prev.T
            k_all[ci, ri], c_all[ci, ri] = k, c
    return ModalTable(basis, tuple(names), cases, rates, poles, shapes, k_all, c_all)


def channel_locations(structure: Structure, channels: tuple[Channel, ...]) -> tuple:
    """Where each channel reads the structure: its reduced DOF (a mid-span channel; −1 for
    a bearing) and its bearing spring (a bearing channel; −1 for a mid-span one)."""
    labels = list(structure.bearing_labels)
    dof, spring = [], []
    for ch in channels:
        if ch.variable in ("bearing_force", "bearing_deformation"):
            dof.append(-1)
            spring.append(labels.index(str(ch.index)))
            continue
        vertical = "vertical" in ch.variable
        dofs = structure.midspan_vertical_dof if vertical else structure.midspan_lateral_dof
        dof.append(int(dofs[int(ch.index) - 1]))
        spring.append(-1)
    return np.asarray(dof, dtype=np.int64), np.asarray(spring, dtype=np.int64)


def _channel_rows(basis: ModalBasis, channels: tuple[Channel, ...]) -> tuple[NDArray, NDArray]:
    """Basis rows (n_ch, m) of every channel's displacement (a bearing: its relative
    displacement) and the spring index of bearing channels (−1 otherwise)."""
    dof, spring = channel_locations(basis.structure, channels)
    rows = np.where((spring >= 0)[:, None], basis.bearing[np.maximum(spring, 0)], basis.basis[dof])
    return rows.reshape(len(channels), basis.n_basis), spring


def channel_shapes(table: ModalTable, channels: tuple[Channel, ...]) -> NDArray:
    """Complex signal of every family at every channel, (case, rate, family, channel).

    Displacement: the row times the shape; acceleration: times λ²; bearing force: times
    (k_s + c_s λ) of that hypothesis's spring s.
    """
    rows, spring = _channel_rows(table.basis, channels)
    u = np.einsum("km,crfm->crfk", rows, table.shapes)
    lam = table.poles[..., None]
    kinds = [ch.kind for ch in channels]
    out = u.copy()
    for i, kind in enumerate(kinds):
        if kind == "acceleration":
            out[..., i] = u[..., i] * lam[..., 0] ** 2
        elif kind == "force":
            s = spring[i]
            k = table.spring_stiffness[:, :, s][..., None]
            c = table.spring_damping[:, :, s][..., None]
            out[..., i] = u[..., i] * (k + c * lam[..., 0])
    return out


def rate_grid_sd(p: NDArray, rate_axes: tuple[int, ...]) -> NDArray:
    """The rate grid's own error of predictions p: a truth between grid points lies up to
    half a step away in each rate, uniformly, so the variance is Σ Δ²/12 with Δ the change
    over one step along each rate axis (one-sided at the grid's end). Used for the pair grid's
    modal features (10 % steps) and for the quasi-static amplitudes, which move fast at high
    rates (≈ 1/(1 − r)) even at 2 % steps."""
    var = np.zeros_like(p)
    for ax in rate_axes:
        d = np.abs(np.diff(p, axis=ax))
        last = np.take(d, [-1], axis=ax)
        var = var + np.concatenate([d, last], axis=ax) ** 2 / 12.0
    return np.sqrt(var)
