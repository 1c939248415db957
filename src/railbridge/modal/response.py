r"""Moving forces on the 3D structure by its modes: influence lines, one train at any speed.

Moving forces on a linear structure need no coupled time loop. With the mass-normalised
modes Φ (n × m) of the undamped structure below a cut-off frequency, Λ = diag(ω²), the
structure's damping projected on them, :math:`C_r = Φ^T C Φ` (full: bearing dampers and
track damping are not proportional), and the modal forces p(t) = Φᵀ f(t),

.. math:: \ddot q + C_r \dot q + Λ q = p(t), \qquad
          u_\text{obs}(t) = O Φ q(t) + O\,(K^{-1} - Φ Λ^{-1} Φ^T)\,f(t),

the second term being the *static correction*: the modes above the cut-off answer
quasi-statically (mode-acceleration method; Craig & Kurdila 2006, *Fundamentals of
Structural Dynamics*, §11.6).

**Damper vectors.** C is far from proportional: the bearing dampers of the loop law (≈ 7·10⁷
N s/m across 6·10⁹ N/m bearings on the default bridge) are stiffer than their springs above
≈ 14 Hz, so the damped structure moves in shapes the undamped modes below the cut-off do not
hold, and the bearing forces converged only with ≈ 900 modes (to 1 kHz). The basis is
therefore widened by the static shapes of the dampers' forces, K⁻¹ Bᵀ (B: the bearing
relative rows; load-dependent Ritz vectors, Wilson, Yuan & Dickens 1982, Earthq. Eng.
Struct. Dyn. 10:813), and re-diagonalised
(:func:`railbridge.modal.basis.with_damper_vectors`); Φ below stands for that widened basis.
Accelerations are O Φ q̈ (the modes above the cut-off carry none in the EN band when the
cut-off is twice its upper end).

**Forces.** An axle of load P at x pushes down on both rails (or the girder's track line)
with P/2 each, through the rows of :func:`railbridge.structure.track_lines.track_geometry` — the
load model of ``railbridge run`` with ``train.model = "moving_force"``. Every response is
a sum over axles of an *influence line* s(x) evaluated at x_j(t) = x₀ + v t + o_j. The lines
are tabulated once on a grid of step h₀ over the FE track; the time step is chosen so that
the train moves a whole number r of grid steps per step (v Δt = r h₀), and each axle is
spread linearly on its two neighbouring grid points. Then every response of a train at
*every* speed is one correlation of the tabulated lines with the train's load comb,
computed once per train by FFT and sampled with stride r (:func:`train_lines`).

**Time integration.** The state x = (q, q̇) obeys ẋ = A x + B p with
A = [[0, I], [−Λ, −C_r]]; with A = V diag(μ) V⁻¹ each complex mode z = V⁻¹x is a scalar
first-order equation, integrated exactly for a force linear between samples (first-order
hold):

.. math:: z_{k+1} = e^{μΔt} z_k + g_0 u_k + g_1 u_{k+1}, \quad
          g_1 = \frac{e^{μΔt} - 1 - μΔt}{μ^2 Δt}, \quad g_0 = \frac{e^{μΔt} - 1}{μ} - g_1,

one IIR filter per mode (``scipy.signal.lfilter``). There is no period error at any Δt:
Δt only samples the forces and the peaks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray
from scipy.signal import fftconvolve, lfilter

from railbridge.errors import NumericalError
from railbridge.modal.basis import (
    dead_load,
    modes_below,
    stiffness_factor,
    structural_damping,
    with_damper_vectors,
)
from railbridge.modal.observe import Observations
from railbridge.structure.model import Structure
from railbridge.structure.track_lines import TrackGeometry

__all__ = [
    "GRID_STEP_M",
    "ModalModel",
    "ModalResponse",
    "TrainLines",
    "modal_model",
    "respond",
    "train_lines",
]

#: Step h₀ of the tabulated influence lines (and of the load comb).
GRID_STEP_M = 0.025
_LINE_CHUNK = 24  # columns gathered at once (memory: grid × 20 × chunk floats)
_MAX_CONDITION = 1e8  # of the complex eigenvectors: beyond it the modal solve loses digits


@dataclass(frozen=True)
class ModalModel:
    """Modes, projected matrices and tabulated influence lines of one structure.

    ``modal_lines`` (G, m): modal force φ_iᵀ f(x) of a unit downward axle at grid point g
    (x = grid_x0_m + g h₀, h₀ = ``grid_step_m``); ``residual_lines`` (G, n_obs): the
    static correction of every observation for that axle; ``static_lines`` (G, n_obs):
    its full static response O K⁻¹ f(x); ``dead_load`` (n_obs,): the observations under
    the structure's own weight.
    """

    structure: Structure
    observations: Observations
    frequencies_Hz: NDArray
    eigenvalues: NDArray  # ω² (rad²/s²)
    damping_r: NDArray  # Φᵀ C Φ with the structure's own bearing damping
    bearing_modal: NDArray  # (n_springs, m): bearing relative rows times Φ
    obs_modal: NDArray  # (n_obs, m): O Φ
    grid_x0_m: float
    grid_step_m: float
    modal_lines: NDArray
    residual_lines: NDArray
    static_lines: NDArray
    dead_load: NDArray
    cutoff_Hz: float

    @property
    def n_modes(self) -> int:
        return int(self.eigenvalues.size)

    def damping_with(self, bearing_damping_N_s_per_m: NDArray | None) -> NDArray:
        """C_r with other bearing damping coefficients (one per spring): the change is
        (BΦ)ᵀ diag(c − c₀) (BΦ), as the bearing dampers act on the relative rows B."""
        if bearing_damping_N_s_per_m is None:
            return self.damping_r
        dc = np.asarray(bearing_damping_N_s_per_m, float) - self.structure.bearing_damping_N_s_per_m
        b = self.bearing_modal
        return self.damping_r + b.T @ (dc[:, None] * b)


def _lines(geometry: TrackGeometry, x: NDArray, columns: NDArray) -> NDArray:
    """Response of every column to a unit downward axle at each x: −(w_left + w_right)/2."""
    rows = geometry.rows(x)
    dofs = rows.dofs
    valid = dofs >= 0
    coeff = np.where(valid[:, None, :], rows.vertical, 0.0).sum(axis=1)  # both rails
    idx = np.where(valid, dofs, 0)
    out = np.empty((x.size, columns.shape[1]))
    for c0 in range(0, columns.shape[1], _LINE_CHUNK):
        block = columns[:, c0 : c0 + _LINE_CHUNK]
        vals = block[idx] * valid[:, :, None]
        out[:, c0 : c0 + _LINE_CHUNK] = -0.5 * np.einsum("pd,pdc->pc", coeff, vals)
    return out


def modal_model(
    structure: Structure,
    geometry: TrackGeometry,
    observations: Observations,
    cutoff_Hz: float,
    *,
    grid_step_m: float = GRID_STEP_M,
    modal_damping_ratio: float | None = None,
) -> ModalModel:
    """Modes below ``cutoff_Hz``, C_r, O Φ and the influence lines (module docstring).

    ``grid_step_m``: h₀ of the tabulated lines; a response at speed v needs v Δt ≥ h₀.
    ``modal_damping_ratio``: None keeps the structure's Rayleigh damping (as ``railbridge
    run``); a ratio ζ gives every basis vector 2 ζ ω instead
    (:func:`railbridge.modal.basis.structural_damping`).
    """
    _, _, phi = modes_below(structure, cutoff_Hz)
    obs = observations.rows
    factor = stiffness_factor(structure)
    lam, phi = with_damper_vectors(structure, factor, phi)
    f = np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi)
    # K⁻¹ Oᵀ: the static response of every observation to a unit load anywhere
    flex = factor.solve(np.asarray(obs.T.toarray(), dtype=float))
    obs_modal = np.asarray(obs @ phi)
    x0, x1 = geometry.x_range
    x = x0 + grid_step_m * np.arange(int(np.floor((x1 - x0) / grid_step_m)) + 1)
    modal_lines = _lines(geometry, x, phi)
    static_lines = _lines(geometry, x, flex)
    # the modal part of the static response, Σ_i (OΦ)_i s_i(x) / ω_i², is removed
    residual = static_lines - (modal_lines / lam[None, :]) @ obs_modal.T
    u_dead = dead_load(structure, factor)
    damping_r = structural_damping(structure, phi, lam, modal_damping_ratio)
    return ModalModel(
        structure=structure,
        observations=observations,
        frequencies_Hz=f,
        eigenvalues=lam,
        damping_r=damping_r,
        bearing_modal=obs_modal[observations.blocks["bearing"]],
        obs_modal=obs_modal,
        grid_x0_m=float(x0),
        grid_step_m=float(grid_step_m),
        modal_lines=modal_lines,
        residual_lines=residual,
        static_lines=static_lines,
        dead_load=np.asarray(obs @ u_dead),
        cutoff_Hz=float(cutoff_Hz),
    )


@dataclass(frozen=True)
class TrainLines:
    """One train's responses as functions of its front position (speed-independent).

    ``modal[n]``, ``residual[n]``, ``static[n]``: the modal forces, static correction and
    full static response with the leading axle at ``front_x0_m + (n − shift) h₀`` (zero
    outside the tables: the train is off the FE track).
    """

    modal: NDArray
    residual: NDArray
    static: NDArray
    shift: int
    front_x0_m: float


def train_lines(
    model: ModalModel, axle_offsets_m: NDArray, axle_loads_N: NDArray, front_x0_m: float
) -> TrainLines:
    """Correlate the tabulated lines with the train's load comb (module docstring).

    Axle j (offset o_j ≤ 0) sits at grid index a_j = (front − x_grid0 + o_j)/h₀ when the front
    is at ``front_x0_m``; it is spread as (1 − r_j) P_j on ⌊a_j⌋ and r_j P_j on ⌊a_j⌋ + 1.
    """
    o = np.asarray(axle_offsets_m, float)
    p = np.asarray(axle_loads_N, float)
    a = (front_x0_m - model.grid_x0_m + o) / model.grid_step_m
    base = np.floor(a).astype(np.int64)
    frac = a - base
    e0 = int(base.min())
    comb = np.zeros(int(base.max()) - e0 + 2)
    np.add.at(comb, base - e0, (1.0 - frac) * p)
    np.add.at(comb, base - e0 + 1, frac * p)
    # out[n] = Σ_i comb[i] s[n − (W − 1) + i]: with the front moved by k grid steps the
    # response is out[e0 + k + W − 1]
    rev = comb[::-1, None]
    return TrainLines(
        modal=fftconvolve(model.modal_lines, rev, axes=0),
        residual=fftconvolve(model.residual_lines, rev, axes=0),
        static=fftconvolve(model.static_lines, rev, axes=0),
        shift=e0 + comb.size - 1,
        front_x0_m=front_x0_m,
    )


def _sample(table: NDArray, index: NDArray) -> NDArray:
    """Rows of ``table`` at ``index``, zero outside it (the train off the FE track)."""
    inside = (index >= 0) & (index < table.shape[0])
    out = np.zeros((index.size, table.shape[1]))
    out[inside] = table[index[inside]]
    return out


@dataclass(frozen=True)
class ModalResponse:
    """Modal histories of one train at one speed; observations by :meth:`observe`."""

    model: ModalModel
    time_s: NDArray
    q: NDArray  # (n_t, m)
    qd: NDArray
    qdd: NDArray  # q̈ (filtered when the response was asked for a deck band)
    residual: NDArray  # (n_t, n_obs) static correction
    time_step_s: float

    def displacement(self, rows: slice | NDArray) -> NDArray:
        """Observed displacement (n_t, n_rows)."""
        return self.q @ self.model.obs_modal[rows].T + self.residual[:, rows]

    def velocity(self, rows: slice | NDArray) -> NDArray:
        """Observed velocity; the static correction's rate by central differences."""
        corr = np.gradient(self.residual[:, rows], self.time_step_s, axis=0)
        return self.qd @ self.model.obs_modal[rows].T + corr

    def acceleration(self, rows: slice | NDArray) -> NDArray:
        """Observed acceleration O Φ q̈ (module docstring)."""
        return self.qdd @ self.model.obs_modal[rows].T


def _first_order_hold(mu: NDArray, dt: float, u: NDArray) -> NDArray:
    """z for ż = μ z + u(t), u linear between samples, z(0) = 0 (module docstring)."""
    e = np.exp(mu * dt)
    g1 = (e - 1.0 - mu * dt) / (mu * mu * dt)
    g0 = (e - 1.0) / mu - g1
    z = np.empty_like(u)
    for i in range(mu.size):
        z[:, i] = lfilter([g1[i], g0[i]], [1.0, -e[i]], u[:, i])
    return z


def respond(
    model: ModalModel,
    lines: TrainLines,
    speed_m_per_s: float,
    *,
    time_step_s: float,
    end_time_s: float,
    bearing_damping_N_s_per_m: NDArray | None = None,
    acceleration_filter=None,
) -> ModalResponse:
    """The train's response at one speed (module docstring).

    The step actually used is h₀ r / v ≤ ``time_step_s`` with r = ⌊v Δt / h₀⌋ ≥ 1 (a
    slower speed is refused: build the model with a finer grid).
    ``acceleration_filter(qdd, dt)``, if given, filters q̈ (e.g. the EN
    deck band); filtering the modal accelerations equals filtering every observation.

    Raises
    ------
    NumericalError
        If the modal system is unstable or gives non-finite values.
    """
    v = float(speed_m_per_s)
    h0 = model.grid_step_m
    r = int(np.floor(v * time_step_s / h0 + 1e-9))
    if r < 1:
        raise ValueError(
            f"speed {v:g} m/s: below the modal model's lowest speed {h0 / time_step_s:g} m/s "
            f"for Δt = {time_step_s:g} s (grid step {h0:g} m)"
        )
    dt = r * h0 / v
    n_t = int(np.ceil(end_time_s / dt)) + 1
    k = np.arange(n_t)
    index = lines.shift + k * r
    p = _sample(lines.modal, index)
    residual = _sample(lines.residual, index)
    p[0] = 0.0  # the structure starts at rest and unloaded, as a coupled run does
    residual[0] = 0.0
    c_r = model.damping_with(bearing_damping_N_s_per_m)
    m = model.n_modes
    a = np.zeros((2 * m, 2 * m))
    a[:m, m:] = np.eye(m)
    a[m:, :m] = -np.diag(model.eigenvalues)
    a[m:, m:] = -c_r
    mu, vec = sla.eig(a)
    if np.any(mu.real > 1e-9 * np.abs(mu)):
        raise NumericalError("the damped modal system has a growing mode", time_s=0.0, step=0)
    condition = np.linalg.cond(vec)
    if condition > _MAX_CONDITION:
        # a (nearly) critically damped pair has (nearly) parallel eigenvectors
        raise NumericalError(
            f"the damped modal system is nearly defective (eigenvector condition {condition:.2g})",
            time_s=0.0,
            step=0,
        )
    w = np.linalg.solve(vec, np.vstack([np.zeros((m, m)), np.eye(m)]))
    z = _first_order_hold(mu, dt, p @ w.T)
    x = z @ vec.T
    q, qd = x[:, :m].real, x[:, m:].real
    qdd = p - qd @ c_r.T - q * model.eigenvalues[None, :]
    if acceleration_filter is not None:
        qdd = acceleration_filter(qdd, dt)
    if not (np.isfinite(q).all() and np.isfinite(qdd).all()):
        bad = int(np.argmax(~np.isfinite(q).all(axis=1)))
        raise NumericalError("non-finite modal response", time_s=bad * dt, step=bad)
    return ModalResponse(model, k * dt, q, qd, qdd, residual, dt)
