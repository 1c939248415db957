r"""Operational modal analysis of a free decay: the eigensystem realisation algorithm (ERA).

After the train has left the bridge the structure vibrates freely,
y_k = Σ_j Re(φ_j a_j z_j^k) with z_j = exp(λ_j Δt) and λ_j = −ζ_j ω_j + iω_j √(1−ζ_j²).
ERA (Juang & Pappa 1985, J. Guid. Control Dyn. 8:620) stacks the samples in a block Hankel
matrix H₀ (r block rows of the n_ch channels, s columns) and its one-step shift H₁; with the
truncated SVD H₀ ≈ U_n Σ_n V_nᵀ of order n,

.. math:: A_n = Σ_n^{-1/2} U_n^T H_1 V_n Σ_n^{-1/2}, \qquad
          λ_j = \ln(z_j)/Δt \ \text{for the eigenvalues } z_j \text{ of } A_n .

Noise and the finite record make some poles *spurious*; a physical pole reappears at every
model order. The *stabilisation diagram* keeps a pole of order n when order n − 2 has one
within :data:`STABLE_DF` in frequency, :data:`STABLE_DZETA` in damping and (several channels)
MAC ≥ :data:`STABLE_MAC` in shape; stable poles are grouped by frequency and shape, and a group
seen at :data:`MIN_STABLE_SHARE` of the orders or more is a mode. Its frequency and damping
are the group's medians, their scatter over the orders its standard deviation (a lower bound
of the estimation error: :mod:`railbridge.identify.inverse` adds a floor). The shape at the
channels and the mode's share of the signal follow from a least-squares fit of the complex
amplitudes to the record with the identified poles.

The record is low-passed and decimated first (:func:`scipy.signal.decimate`, zero-phase) to
about :data:`SAMPLES_PER_PERIOD` samples per period of ``f_max_Hz``: a coupled run's time step
(≈ 0.1 ms) would put every mode of interest at the unit circle's z = 1 and make the Hankel
matrix huge.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import scipy.signal as ss
from numpy.typing import NDArray

__all__ = ["IdentifiedMode", "era_poles", "free_decay_modes", "mac"]

#: Samples per period of the highest frequency of interest after decimation.
SAMPLES_PER_PERIOD = 4.0
#: Stability of a pole between consecutive orders: relative frequency change …
STABLE_DF = 0.01
#: … absolute damping-ratio change …
STABLE_DZETA = 0.02
#: … and shape correlation (used when there are several channels).
STABLE_MAC = 0.9
#: A mode is a group of stable poles seen at this share of the model orders or more.
MIN_STABLE_SHARE = 0.3
#: A mode must carry at least this share of the fitted signal's energy (else: noise).
MIN_ENERGY_SHARE = 1e-3


@dataclass(frozen=True)
class IdentifiedMode:
    """One mode found in a free decay.

    ``shape``: complex amplitude at each channel in the channels' own units (the fitted
    a_j φ_j, so a channel's value is what the mode put into it); ``energy_share``: its share
    of the fitted signal (channels weighted by ``channel_scale``); ``*_sd``: scatter over the
    stable model orders; ``n_orders``: at how many orders it was stable.
    """

    frequency_Hz: float
    damping_ratio: float
    frequency_sd_Hz: float
    damping_sd: float
    shape: NDArray
    energy_share: float
    n_orders: int


def mac(a: NDArray, b: NDArray) -> float:
    """Modal assurance criterion |aᴴb|² / (|a|²|b|²) of two complex shapes (Allemang 2003)."""
    den = float(np.vdot(a, a).real * np.vdot(b, b).real)
    return float(abs(np.vdot(a, b)) ** 2 / den) if den > 0.0 else 0.0


def _decimate(y: NDArray, dt: float, f_max_Hz: float) -> tuple[NDArray, float]:
    """Zero-phase low-pass and decimation to ≈ SAMPLES_PER_PERIOD samples per 1/f_max, in
    stages of at most 10 (scipy's advice for its IIR filter)."""
    q_total = max(1, int(1.0 / (dt * SAMPLES_PER_PERIOD * f_max_Hz)))
    while q_total > 1:
        q = min(q_total, 10)
        if y.shape[1] <= 3 * 8 * q:  # too short to filter: keep the rate
            break
        y = ss.decimate(y, q, axis=1, zero_phase=True)
        dt *= q
        q_total //= q
    return y, dt


def _hankel(y: NDArray, rows: int, shift: int) -> NDArray:
    """Block Hankel matrix of ``rows`` block rows starting at sample ``shift``."""
    _n_ch, n = y.shape
    cols = n - rows
    return np.vstack([y[:, shift + i : shift + i + cols] for i in range(rows)])


def era_poles(y: NDArray, dt: float, orders: range, rows: int) -> list[tuple[NDArray, NDArray]]:
    """ERA poles λ (Im > 0) and their observed shapes (n_ch, n_poles) at every model order.

    One SVD of H₀ serves all orders (module docstring)."""
    n_ch = y.shape[0]
    h0, h1 = _hankel(y, rows, 0)[:, :-1], _hankel(y, rows, 1)[:, :-1]
    u, s, vt = np.linalg.svd(h0, full_matrices=False)
    out = []
    for n in orders:
        n = min(n, s.size)
        si = 1.0 / np.sqrt(s[:n])
        a = (si[:, None] * (u[:, :n].T @ h1 @ vt[:n].T)) * si[None, :]
        z, w = np.linalg.eig(a)
        c = (u[:n_ch, :n] * np.sqrt(s[:n])[None, :]) @ w  # observed shapes
        with np.errstate(divide="ignore", invalid="ignore"):
            lam = np.log(z.astype(complex)) / dt
        keep = np.isfinite(lam) & (lam.imag > 0.0)
        out.append((lam[keep], c[:, keep]))
    return out


def _stable(orders: list[tuple[NDArray, NDArray]], multi: bool) -> list[tuple[complex, NDArray]]:
    """Poles of each order that order − 2 (the previous entry) confirms (module docstring)."""
    kept = []
    for (lam_p, c_p), (lam, c) in itertools.pairwise(orders):
        if lam_p.size == 0:
            continue
        f_p, z_p = np.abs(lam_p), -lam_p.real / np.abs(lam_p)
        for j, pole in enumerate(lam):
            f, z = abs(pole), -pole.real / abs(pole)
            i = int(np.argmin(np.abs(f_p - f)))
            ok = abs(f_p[i] - f) <= STABLE_DF * f and abs(z_p[i] - z) <= STABLE_DZETA
            if ok and multi:
                ok = mac(c_p[:, i], c[:, j]) >= STABLE_MAC
            if ok:
                kept.append((complex(pole), c[:, j]))
    return kept


def _groups(stable: list[tuple[complex, NDArray]], multi: bool) -> list[list[int]]:
    """Stable poles grouped: by frequency, each joining the first group within STABLE_DF of
    its running median (and MAC ≥ STABLE_MAC to the group's first shape)."""
    order = np.argsort([abs(p) for p, _ in stable])
    groups: list[list[int]] = []
    for k in order:
        lam, c = stable[k]
        for g in groups:
            f_g = float(np.median([abs(stable[i][0]) for i in g]))
            if abs(abs(lam) - f_g) <= STABLE_DF * f_g and (
                not multi or mac(stable[g[0]][1], c) >= STABLE_MAC
            ):
                g.append(int(k))
                break
        else:
            groups.append([int(k)])
    return groups


def _amplitudes(y: NDArray, dt: float, lam: NDArray) -> tuple[NDArray, NDArray]:
    """Least-squares complex amplitudes (n_ch, n_modes) of y_k = Σ Re(A_j e^{λ_j k Δt}) and
    each mode's share of the fitted energy."""
    t = np.arange(y.shape[1]) * dt
    e = np.exp(np.outer(t, lam))  # (N, n)
    basis = np.hstack([e.real, -e.imag])  # Re(A e) = Re A Re e − Im A Im e
    coef, *_ = np.linalg.lstsq(basis, y.T, rcond=None)
    n = lam.size
    amp = (coef[:n] + 1j * coef[n:]).T
    energy = np.array([np.sum((basis[:, [j, n + j]] @ coef[[j, n + j]]) ** 2) for j in range(n)])
    return amp, energy / max(float(np.sum(energy)), 1e-300)


def free_decay_modes(
    time_s: NDArray,
    channels: NDArray,
    *,
    f_min_Hz: float,
    f_max_Hz: float,
    max_modes: int = 10,
    channel_scale: NDArray | None = None,
) -> list[IdentifiedMode]:
    """Modes of a free decay in [f_min_Hz, f_max_Hz] by ERA and a stabilisation diagram.

    Parameters
    ----------
    time_s : (N,) uniformly spaced sample times of the free decay.
    channels : (n_ch, N) the channels' records over ``time_s``.
    max_modes : the largest number of modes expected in the band (sets the model orders,
        2 … 4·max_modes, and the Hankel size).
    channel_scale : (n_ch,) divisor of each channel before the analysis (e.g. its noise
        level or its RMS), so that channels of other units weigh alike. Default: the RMS.
    """
    t = np.asarray(time_s, float)
    y = np.atleast_2d(np.asarray(channels, float))
    if t.size < 16 or y.shape[1] != t.size:
        raise ValueError(f"a free decay needs ≥ 16 samples on every channel, got {y.shape}")
    dt = float(np.median(np.diff(t)))
    scale = np.sqrt(np.mean(y**2, axis=1)) if channel_scale is None else np.asarray(channel_scale)
    scale = np.where(scale > 0.0, scale, 1.0)
    y = (y - np.mean(y, axis=1, keepdims=True)) / scale[:, None]
    y, dt = _decimate(y, dt, f_max_Hz)
    n_ch, n = y.shape
    top = 4 * max_modes
    rows = min(max(int(np.ceil(1.5 * top / n_ch)), 4), n // 3)
    orders = range(2, min(top, rows * n_ch) + 1, 2)
    poles = era_poles(y, dt, orders, rows)
    multi = n_ch > 1
    stable = [
        (p, c)
        for p, c in _stable(poles, multi)
        if f_min_Hz <= abs(p) / (2 * np.pi) <= f_max_Hz and -p.real / abs(p) < 0.5
    ]
    groups = [g for g in _groups(stable, multi) if len(g) >= MIN_STABLE_SHARE * len(poles)]
    if not groups:
        return []
    lam = np.array([np.median([stable[i][0].real for i in g]) for g in groups]) + 1j * np.array(
        [np.median([stable[i][0].imag for i in g]) for g in groups]
    )
    amp, share = _amplitudes(y, dt, lam)
    modes = []
    for gi, g in enumerate(groups):
        ls = np.array([stable[i][0] for i in g])
        f, z = np.abs(ls) / (2 * np.pi), -ls.real / np.abs(ls)
        if share[gi] < MIN_ENERGY_SHARE:
            continue
        modes.append(
            IdentifiedMode(
                frequency_Hz=float(abs(lam[gi]) / (2 * np.pi)),
                damping_ratio=float(-lam[gi].real / abs(lam[gi])),
                frequency_sd_Hz=float(np.std(f)),
                damping_sd=float(np.std(z)),
                shape=amp[:, gi] * scale,
                energy_share=float(share[gi]),
                n_orders=len(g),
            )
        )
    modes.sort(key=lambda m: -m.energy_share)
    return sorted(modes[:max_modes], key=lambda m: m.frequency_Hz)
