r"""Lowest natural modes of (K, M) and helpers to tell modes apart by their motion.

The generalised eigenproblem :math:`K φ = λ M φ`, λ = ω², is solved by Lanczos (ARPACK, via
:func:`scipy.sparse.linalg.eigsh`) in shift-invert mode about a *negative* shift σ:
the operator :math:`(K - σM)^{-1} M` is then built from a positive definite matrix even when K
is singular (free structures, rigid-body modes with λ = 0), and the eigenvalues nearest to σ
are the lowest ones (Ericsson & Ruhe 1980, Math. Comp. 35, 1251–1268; Bathe 1996, ch. 11).
Small problems use dense LAPACK instead. Shapes are mass-normalised, φᵀMφ = 1, and signed so
that their largest component is positive; ARPACK's start vector comes from a fixed seed, so
results are reproducible.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import ArrayLike, NDArray

__all__ = ["Modes", "direction_fractions", "energy_fractions", "lowest_modes", "modes_near"]

_DEFAULT_SHIFT = -((2.0 * np.pi * 1.0) ** 2)  # −(2π·1 Hz)²: below every λ ≥ 0
_SEED = 20240611  # fixed ARPACK start vector (DESIGN §7: no unseeded randomness)


@dataclass(frozen=True, eq=False)
class Modes:
    """Eigenpairs in ascending order.

    Attributes
    ----------
    eigenvalues_rad2_per_s2 : ndarray, shape (n_modes,)
        λ = ω²; rigid-body modes give |λ| at round-off level (may be slightly negative).
    shapes : ndarray, shape (n_dofs, n_modes)
        Mass-normalised mode shapes, ``shapes.T @ M @ shapes = I``.
    """

    eigenvalues_rad2_per_s2: NDArray[np.float64]
    shapes: NDArray[np.float64]

    @property
    def angular_frequencies_rad_per_s(self) -> NDArray[np.float64]:
        """ω = √max(λ, 0)."""
        return np.sqrt(np.clip(self.eigenvalues_rad2_per_s2, 0.0, None))

    @property
    def frequencies_Hz(self) -> NDArray[np.float64]:
        """f = ω / 2π."""
        return self.angular_frequencies_rad_per_s / (2.0 * np.pi)


def _normalise(shapes: NDArray, mass) -> NDArray:
    """Scale columns to φᵀMφ = 1 and make the largest-magnitude entry positive."""
    gm = np.einsum("ij,ij->j", shapes, mass @ shapes)
    phi = shapes / np.sqrt(gm)[None, :]
    idx = np.argmax(np.abs(phi), axis=0)
    sign = np.sign(phi[idx, np.arange(phi.shape[1])])
    return phi * np.where(sign == 0, 1.0, sign)[None, :]


def _shift_inverse(
    k: sp.csc_array, m: sp.csc_array, sigma: float, pivot_threshold: float
) -> spla.LinearOperator:
    """(K − σM)⁻¹ as an operator, by SuperLU with a symmetric fill-reducing order; a
    diagonal pivot is kept while it is at least ``pivot_threshold`` of its column's largest
    entry (0: never pivot, for a definite K − σM)."""
    lu = spla.splu(
        sp.csc_array(k - sigma * m),
        permc_spec="MMD_AT_PLUS_A",
        diag_pivot_thresh=pivot_threshold,
        options={"SymmetricMode": True},
    )
    n = k.shape[0]
    return spla.LinearOperator((n, n), matvec=lu.solve, dtype=np.float64)


def lowest_modes(
    stiffness: sp.sparray | sp.spmatrix | ArrayLike,
    mass: sp.sparray | sp.spmatrix | ArrayLike,
    n_modes: int,
    *,
    shift_rad2_per_s2: float = _DEFAULT_SHIFT,
    dense_below: int = 400,
    residual_tol: float = 1e-6,
) -> Modes:
    r"""The ``n_modes`` lowest eigenpairs of :math:`K φ = ω^2 M φ`.

    Parameters
    ----------
    stiffness, mass
        Symmetric K (positive semidefinite) and M (positive definite), sparse or dense.
    n_modes
        Number of modes wanted.
    shift_rad2_per_s2
        Shift σ < 0 of the shift-invert transformation. The default −(2π·1 Hz)² suits
        structures whose first elastic frequency lies between ~0.1 Hz and ~1 kHz; it only
        affects the speed of convergence, not which modes are returned.
    dense_below
        Problems with fewer DOFs are solved densely (exact, and ARPACK needs n_modes < n).
    residual_tol
        Largest accepted relative residual ‖Kφ − λMφ‖ / ((‖K‖ + |λ|‖M‖)‖φ‖).

    Raises
    ------
    ValueError
        For σ ≥ 0 or an impossible ``n_modes``.
    RuntimeError
        If a returned pair fails the residual check (e.g. M not positive definite).
    """
    n = stiffness.shape[0]
    if not 0 < n_modes <= n:
        raise ValueError(f"lowest_modes: n_modes = {n_modes}, must be in 1…{n}")
    if not shift_rad2_per_s2 < 0.0:
        raise ValueError("lowest_modes: the shift must be negative (K may be singular)")
    if n < dense_below or n_modes >= n - 1:
        k = stiffness.toarray() if sp.issparse(stiffness) else np.asarray(stiffness, float)
        m = mass.toarray() if sp.issparse(mass) else np.asarray(mass, float)
        try:
            lam, phi = sla.eigh(k, m, subset_by_index=[0, n_modes - 1])
        except np.linalg.LinAlgError as exc:
            raise RuntimeError(
                f"lowest_modes: dense solve failed, M not positive definite? ({exc})"
            ) from exc
        k_op, m_op = k, m
    else:
        k_op, m_op = sp.csc_array(stiffness), sp.csc_array(mass)
        # K − σM is symmetric positive definite for σ < 0: no pivoting (≈10× less fill than
        # SuperLU's defaults on slab-track models, see benchmarks/fem_assembly.py)
        opinv = _shift_inverse(k_op, m_op, shift_rad2_per_s2, pivot_threshold=0.0)
        v0 = np.random.default_rng(_SEED).standard_normal(n)
        lam, phi = spla.eigsh(
            k_op, k=n_modes, M=m_op, sigma=shift_rad2_per_s2, which="LM", v0=v0, OPinv=opinv
        )
    order = np.argsort(lam)
    lam, phi = lam[order], _normalise(phi[:, order], m_op)
    kphi, mphi = k_op @ phi, m_op @ phi
    res = np.linalg.norm(kphi - mphi * lam[None, :], axis=0)
    # backward-error scale ‖K‖ + |λ|‖M‖ (∞-norms): meaningful for rigid modes too, where
    # Kφ and λ are both at round-off level
    norm_k, norm_m = (float(abs(a).sum(axis=1).max()) for a in (k_op, m_op))
    scale = (norm_k + np.abs(lam) * norm_m) * np.linalg.norm(phi, axis=0)
    worst = float(np.max(res / scale))
    if not worst <= residual_tol:
        raise RuntimeError(
            f"lowest_modes: eigenpair residual {worst:.3g} > {residual_tol:g} "
            "(is M positive definite and K symmetric?)"
        )
    return Modes(lam, phi)


def modes_near(
    stiffness: sp.sparray | sp.spmatrix,
    mass: sp.sparray | sp.spmatrix,
    frequency_Hz: float,
    n_modes: int,
    *,
    dense_below: int = 400,
) -> Modes:
    r"""The ``n_modes`` eigenpairs of :math:`K φ = ω^2 M φ` nearest to ``frequency_Hz``.

    Shift-invert Lanczos about the positive shift σ = (2π f)² (Ericsson & Ruhe 1980):
    K − σM is indefinite there, so it is factored with partial pivoting (SuperLU). Used for
    a mode well above the lowest ones, e.g. the third vertical bending order of a span,
    without computing every mode below it. Returned in ascending order, mass-normalised.
    """
    n = stiffness.shape[0]
    n_modes = min(n_modes, n - 2)
    sigma = (2.0 * np.pi * frequency_Hz) ** 2
    if n < dense_below:
        k, m = sp.csc_array(stiffness).toarray(), sp.csc_array(mass).toarray()
        lam, phi = sla.eigh(k, m)
        pick = np.sort(np.argsort(np.abs(lam - sigma))[:n_modes])
        return Modes(lam[pick], _normalise(phi[:, pick], m))
    k_op, m_op = sp.csc_array(stiffness), sp.csc_array(mass)
    # the diagonal pivot preferred unless it is below a tenth of its column's largest entry
    # (threshold pivoting keeps the indefinite factor stable): 3-4× less fill and time than
    # SuperLU's defaults on a viaduct
    opinv = _shift_inverse(k_op, m_op, sigma, pivot_threshold=0.1)
    v0 = np.random.default_rng(_SEED).standard_normal(n)
    lam, phi = spla.eigsh(k_op, k=n_modes, M=m_op, sigma=sigma, which="LM", v0=v0, OPinv=opinv)
    order = np.argsort(lam)
    return Modes(lam[order], _normalise(phi[:, order], m_op))


def energy_fractions(
    shapes: ArrayLike, mass: sp.sparray | sp.spmatrix | ArrayLike, dofs: ArrayLike
) -> NDArray[np.float64]:
    r"""Share of each mode's kinetic energy carried by the DOF subset S.

    .. math:: e_S = \sum_{i\in S} φ_i (Mφ)_i \Big/ φ^T M φ

    The shares of a partition of all DOFs sum to 1 (a consistent M can make a single share
    slightly negative or above 1).
    """
    phi = np.asarray(shapes, dtype=np.float64)
    if phi.ndim == 1:
        phi = phi[:, None]
    mphi = mass @ phi
    s = np.asarray(dofs, dtype=np.int64).reshape(-1)
    return np.einsum("ij,ij->j", phi[s], mphi[s]) / np.einsum("ij,ij->j", phi, mphi)


def direction_fractions(
    shapes: ArrayLike,
    mass: sp.sparray | sp.spmatrix | ArrayLike,
    translation_dofs: ArrayLike,
    direction: ArrayLike,
) -> NDArray[np.float64]:
    r"""Share of each mode's kinetic energy in translations along a direction e.

    .. math:: d_e = \frac{(P_e φ)^T M (P_e φ)}{φ^T M φ}

    where :math:`P_e φ` keeps, at the listed nodes, only the translation component along e
    (rotations and other DOFs set to zero). Mass weighting makes a mode without translations
    (pure torsion of a beam) score 0 instead of a ratio of round-off noise.

    Parameters
    ----------
    shapes
        Mode shapes in the numbering of ``mass``, shape ``(n_dofs, n_modes)`` (expand reduced
        shapes with :meth:`railbridge.fem.constraints.Reduction.expand` first).
    mass
        Mass matrix, shape ``(n_dofs, n_dofs)``.
    translation_dofs
        ``(n_nodes, 3)`` equation numbers of ux, uy, uz of the nodes to look at (e.g.
        ``dofmap.node_dofs(girder_ids, SOLID_COMPONENTS)``).
    direction
        Vector e (normalised here), e.g. (0, 0, 1) for vertical modes.

    Returns
    -------
    ndarray, shape (n_modes,)
        About 1 for translation along e, 0 for motion normal to it or rotation only.
    """
    phi = np.asarray(shapes, dtype=np.float64)
    if phi.ndim == 1:
        phi = phi[:, None]
    t = np.asarray(translation_dofs, dtype=np.int64).reshape(-1, 3)
    e = np.asarray(direction, dtype=np.float64)
    e = e / np.linalg.norm(e)
    along = np.einsum("nim,i->nm", phi[t], e)  # (n_nodes, n_modes)
    projected = np.zeros_like(phi)
    projected[t] = along[:, None, :] * e[None, :, None]  # (n_nodes, 3, n_modes) rows of t
    num = np.einsum("ij,ij->j", projected, mass @ projected)
    return num / np.einsum("ij,ij->j", phi, mass @ phi)
