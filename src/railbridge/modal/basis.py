r"""The structure's damped modal basis: modes below a cut-off widened by the dampers' shapes.

The undamped modes Φ below a cut-off frequency do not hold the shapes a structure moves in
when its damping is far from proportional: the bearing dampers of the loop law
(≈ 7·10⁷ N s/m across 6·10⁹ N/m bearings on the default bridge) are stiffer than their
springs above ≈ 14 Hz, and the bearing forces converged only with ≈ 900 modes (to 1 kHz).
The basis is therefore widened by the static shapes of the dampers' forces, K⁻¹ Bᵀ (B: the
bearing relative rows; load-dependent Ritz vectors, Wilson, Yuan & Dickens 1982, Earthq.
Eng. Struct. Dyn. 10:813), and re-diagonalised (:func:`with_damper_vectors`).

This is the modal layer below every feature that reduces the structure: the design
assessment's moving-force path (:mod:`railbridge.modal.response`) and the identification's
forward model use it alike. :func:`dead_load` is the static state under the structure's own
weight; :func:`structural_damping` projects (or replaces) the damping on a basis.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from numpy.typing import NDArray

from railbridge.fem import Dof, lowest_modes
from railbridge.fem.factor import factor_spd
from railbridge.fem.parts import NodeKind
from railbridge.structure.model import Structure
from railbridge.vehicle.static import GRAVITY_M_PER_S2

__all__ = [
    "damped_basis",
    "dead_load",
    "modes_below",
    "stiffness_factor",
    "structural_damping",
    "with_damper_vectors",
]


def stiffness_factor(structure: Structure):
    """The structure's stiffness K factored once (CHOLMOD where available)."""
    return factor_spd(sp.csc_array(structure.stiffness), "auto")


def modes_below(structure: Structure, cutoff_Hz: float):
    """All modes below ``cutoff_Hz`` (at least 4), searched in growing batches."""
    n = min(40, structure.n_dofs - 2)
    while True:
        modes = lowest_modes(structure.stiffness, structure.mass, n)
        f = modes.frequencies_Hz
        if f[-1] > cutoff_Hz or n >= structure.n_dofs - 2:
            keep = max(4, int(np.count_nonzero(f <= cutoff_Hz)))
            return f[:keep], modes.eigenvalues_rad2_per_s2[:keep], modes.shapes[:, :keep]
        n = min(2 * n, structure.n_dofs - 2)


def with_damper_vectors(structure: Structure, factor, phi: NDArray) -> tuple[NDArray, NDArray]:
    """Modes plus the static shapes of the bearing dampers' forces, re-diagonalised.

    Ψ₀ = [Φ, K⁻¹ Bᵀ] (B: the bearing relative rows) is made M-orthonormal (Gram–Schmidt
    against Φ, then an eigen-decomposition of the new vectors' Gram matrix, dropping those
    below 1e-10 of the largest), and K, M projected on it are diagonalised again, so the
    basis stays M-orthonormal with Ψᵀ K Ψ = diag(ω²). Returns (ω², Ψ) in ascending order.
    """
    m_mat, k_mat = structure.mass, structure.stiffness
    y = factor.solve(np.asarray(structure.bearing_relative.T.toarray(), dtype=float))
    y = y - phi @ (phi.T @ (m_mat @ y))
    gram = y.T @ (m_mat @ y)
    g_val, g_vec = np.linalg.eigh(gram)
    keep = g_val > 1e-10 * g_val.max()
    extra = y @ (g_vec[:, keep] / np.sqrt(g_val[keep])[None, :])
    basis = np.hstack([phi, extra])
    k_r = basis.T @ (k_mat @ basis)
    m_r = basis.T @ (m_mat @ basis)  # I up to round-off; solved with it, not assumed
    lam, rot = sla.eigh(0.5 * (k_r + k_r.T), 0.5 * (m_r + m_r.T))
    return lam, basis @ rot


def damped_basis(structure: Structure, cutoff_Hz: float) -> tuple[NDArray, NDArray]:
    """(ω², Ψ): the modes below ``cutoff_Hz`` widened by the bearing dampers' static shapes
    (:func:`with_damper_vectors`), M-orthonormal with Ψᵀ K Ψ = diag(ω²)."""
    _, _, phi = modes_below(structure, cutoff_Hz)
    factor = stiffness_factor(structure)
    return with_damper_vectors(structure, factor, phi)


def dead_load(structure: Structure, factor) -> NDArray:
    """Reduced displacement under the structure's own weight: K u = −g M e_z, e_z = 1 on
    every retained u_z (slave u_z follow their masters as rigid links carry translations)."""
    ez = np.zeros(structure.n_dofs)
    for kind in range(len(NodeKind.NAMES)):
        ez[structure.group_dofs(kind, Dof.UZ)] = 1.0
    return factor.solve(-GRAVITY_M_PER_S2 * (structure.mass @ ez))


def structural_damping(structure: Structure, phi: NDArray, lam: NDArray, zeta: float | None):
    """C_r: the structure's C projected on Φ, or with ``zeta`` its Rayleigh part (α M + β K
    of girders and piers) replaced by the modal damping 2 ζ ωᵢ of every basis vector.

    EN 1991-2 §6.4.6.3.1 gives ζ as the lower limit for every mode; Rayleigh damping fitted
    at f₁ and f₂ gives more above f₂ (1.6 ζ at f₃ = 35 Hz on the default bridge) and so
    would understate the accelerations of the higher modes. The discrete dampers (track,
    bearings) stay as they are.
    """
    c_r = np.asarray(phi.T @ (structure.damping @ phi))
    if zeta is None:
        return c_r
    red, full = structure.full.reduction, structure.full
    a, b = structure.rayleigh_alpha_per_s, structure.rayleigh_beta_s
    rayleigh = a * red.matrix(full.bridge_mass) + b * red.matrix(full.bridge_stiffness)
    c_r = c_r - np.asarray(phi.T @ (rayleigh @ phi))
    return c_r + np.diag(2.0 * zeta * np.sqrt(np.clip(lam, 0.0, None)))
