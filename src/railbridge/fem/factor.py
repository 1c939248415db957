"""Factorisations of the constant SPD matrix K_eff, factored once and solved every step.

:func:`factor_spd` returns an object with ``solve(b)`` for one right-hand side (n,) or many
(n, m). Three methods, measured on the default model (12,012 DOF, docs/performance.md):

* ``"cholmod"`` (the default): supernodal sparse Cholesky of SuiteSparse's CHOLMOD with a
  fill-reducing ordering (Chen, Davis, Hager & Rajamanickam 2008, *ACM TOMS* 35(3) 22),
  through the ``cholespy`` wheel; 0.54 ms per solve inside a run.
* ``"banded"``: reverse Cuthill–McKee order and LAPACK banded Cholesky (``dpbtrf``); one
  right-hand side by ``dpbtrs``, many by block substitution with level-3 BLAS
  (:func:`blocked_band_solve`); 1.3 ms per solve. The fallback where CHOLMOD is missing.
* ``"superlu"``: SuperLU with a symmetric minimum-degree order and no pivoting; for wide
  systems whose band is too large (bandwidth > :data:`MAX_BANDWIDTH`).

All three give the same solution to round-off (≈1e-15 relative).
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from scipy.linalg.lapack import dpbtrs
from scipy.sparse.csgraph import reverse_cuthill_mckee

__all__ = ["MAX_BANDWIDTH", "METHODS", "band_blocks", "blocked_band_solve", "factor_spd"]

MAX_BANDWIDTH = 400  # above this a banded factor costs more than SuperLU's sparse one
METHODS = ("auto", "cholmod", "banded", "superlu")

try:  # the compiled CHOLMOD wheel; without it the banded factor serves (same answers)
    from cholespy import CholeskySolverD, MatrixType
except ImportError:  # pragma: no cover - exercised only where the wheel is missing
    CholeskySolverD = None


class _Cholmod:
    """CHOLMOD supernodal Cholesky (``cholespy``)."""

    name = "cholmod"

    def __init__(self, k: sp.csc_array) -> None:
        k = sp.csc_array(k)
        k.sort_indices()
        self._solver = CholeskySolverD(
            k.shape[0],
            k.indptr.astype(np.int32),
            k.indices.astype(np.int32),
            np.ascontiguousarray(k.data, dtype=float),
            MatrixType.CSC,
        )

    def solve(self, b: NDArray) -> NDArray:
        b = np.ascontiguousarray(b, dtype=float)
        x = np.empty_like(b)
        if b.size == 0:  # no right-hand side: the wheel would crash on it
            return x
        self._solver.solve(b, x)
        return x


class _Banded:
    """RCM order + LAPACK banded Cholesky; block substitution for many right-hand sides."""

    name = "banded"

    def __init__(self, kp: sp.coo_matrix, perm: NDArray, bandwidth: int) -> None:
        n = kp.shape[0]
        lower = kp.row >= kp.col
        ab = np.zeros((bandwidth + 1, n))
        ab[(kp.row - kp.col)[lower], kp.col[lower]] = kp.data[lower]
        self._chol = sla.cholesky_banded(ab, lower=True)
        self._perm = perm
        self._inverse_perm = np.argsort(perm)
        self._blocks: tuple[NDArray, NDArray] | None = None

    def solve(self, b: NDArray) -> NDArray:
        if b.ndim == 2 and b.shape[1] > 1:
            if self._blocks is None:
                self._blocks = band_blocks(self._chol)
            return blocked_band_solve(*self._blocks, b[self._perm])[self._inverse_perm]
        x, info = dpbtrs(self._chol, b[self._perm], lower=1)
        if info != 0:
            raise RuntimeError(f"banded Cholesky solve failed (info = {info})")
        return x[self._inverse_perm]


class _SuperLU:
    """SuperLU with a symmetric fill-reducing order, no pivoting (K_eff is SPD)."""

    name = "superlu"

    def __init__(self, k: sp.csc_array) -> None:
        # about a third of SuperLU's default fill on SPD track models
        self._lu = spla.splu(
            sp.csc_matrix(k),
            permc_spec="MMD_AT_PLUS_A",
            diag_pivot_thresh=0.0,
            options={"SymmetricMode": True},
        )

    def solve(self, b: NDArray) -> NDArray:
        return self._lu.solve(b)


def factor_spd(k: sp.sparray, method: str = "auto"):
    """Factor the SPD matrix ``k`` by ``method`` (module docstring); ``"auto"`` is CHOLMOD
    where its wheel is installed, else banded (or SuperLU for a wide band)."""
    if method not in METHODS:
        raise ValueError(f"unknown factorisation {method!r}; allowed: {', '.join(METHODS)}")
    if method == "cholmod" and CholeskySolverD is None:
        raise ValueError("factorisation 'cholmod' needs the cholespy package")
    if method in ("auto", "cholmod") and CholeskySolverD is not None:
        return _Cholmod(sp.csc_array(k))
    if method == "superlu":
        return _SuperLU(sp.csc_array(k))
    csr = sp.csr_matrix(k)
    perm = reverse_cuthill_mckee(csr, symmetric_mode=True)
    kp = sp.coo_matrix(csr[perm][:, perm])
    bandwidth = int(np.max(kp.row - kp.col)) if kp.nnz else 0
    if bandwidth > MAX_BANDWIDTH and method == "auto":
        return _SuperLU(sp.csc_array(k))
    return _Banded(kp, perm, bandwidth)


def band_blocks(ab: NDArray) -> tuple[NDArray, NDArray]:
    """Blocks of a banded lower factor (LAPACK lower band storage ``ab[k, j] = L[j+k, j]``).

    With blocks of size b = bandwidth + 1 ≥ the bandwidth, L is block-bidiagonal: diagonal
    blocks D_i (lower triangular) and sub-diagonal blocks S_i = L[block i, block i−1]. The
    size is padded to a multiple of b with identity rows. Returns the inverses D_i⁻¹ (nb, b,
    b) — triangular solves of small blocks run at a fraction of a matrix product's speed in
    BLAS, and D is the well-conditioned factor of K_eff ≈ a0 M — and S (nb, b, b), S_0 = 0.
    """
    p1, n = ab.shape
    b = p1
    nb = -(-n // b)
    m = nb * b
    dense_d = np.zeros((nb, b, b))
    dense_s = np.zeros((nb, b, b))
    k, j = np.nonzero(ab)
    i = j + k  # row of each stored entry
    keep = i < n
    i, j, v = i[keep], j[keep], ab[k[keep], j[keep]]
    bi, bj = i // b, j // b
    diag = bi == bj
    dense_d[bi[diag], i[diag] % b, j[diag] % b] = v[diag]
    dense_s[bi[~diag], i[~diag] % b, j[~diag] % b] = v[~diag]
    pad = np.arange(n, m)
    dense_d[pad // b, pad % b, pad % b] = 1.0
    eye = np.eye(b)
    inverse = np.stack(
        [sla.solve_triangular(d, eye, lower=True, check_finite=False) for d in dense_d]
    )
    return inverse, dense_s


def blocked_band_solve(inverse_d: NDArray, dense_s: NDArray, rhs: NDArray) -> NDArray:
    r"""Solve L Lᵀ X = B with L block-bidiagonal (:func:`band_blocks`), B of shape (n, m).

    Forward :math:`Y_i = D_i^{-1}(B_i - S_i Y_{i-1})`, backward
    :math:`X_i = D_i^{-T}(Y_i - S_{i+1}^T X_{i+1})` (block forward and back substitution,
    Golub & Van Loan 2013, §3.1 and §4.3): two matrix products per block and pass.
    """
    nb, b, _ = inverse_d.shape
    n = rhs.shape[0]
    one = rhs.ndim == 1
    y = np.zeros((nb * b, 1 if one else rhs.shape[1]))
    y[:n] = rhs.reshape(n, -1)
    blocks = y.reshape(nb, b, -1)
    for i in range(nb):
        if i:
            blocks[i] -= dense_s[i] @ blocks[i - 1]
        blocks[i] = inverse_d[i] @ blocks[i]
    for i in range(nb - 1, -1, -1):
        if i < nb - 1:
            blocks[i] -= dense_s[i + 1].T @ blocks[i + 1]
        blocks[i] = inverse_d[i].T @ blocks[i]
    out = y[:n]
    return out[:, 0] if one else out
