"""The three factorisations of K_eff give the same solutions (issue 11)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from railbridge.fem.factor import METHODS, factor_spd


def _banded_spd(n=300, half_band=9):
    """A random SPD matrix with a narrow band, scrambled so that RCM has work to do."""
    rng = np.random.default_rng(2)
    diags = [rng.uniform(-1.0, 1.0, n - k) for k in range(1, half_band + 1)]
    a = sp.diags(diags, range(1, half_band + 1), shape=(n, n))
    a = a + a.T + sp.diags(np.full(n, 2.0 * half_band + 1.0))
    perm = rng.permutation(n)
    return sp.csc_array(sp.csr_matrix(a)[perm][:, perm])


@pytest.mark.parametrize("method", [m for m in METHODS if m != "auto"])
def test_every_factorisation_solves_one_and_many_right_hand_sides(method):
    k = _banded_spd()
    dense = k.toarray()
    b = np.random.default_rng(5).standard_normal((k.shape[0], 37))
    factor = factor_spd(k, method)
    # direct solves of a well-conditioned (diagonally dominant) system: round-off only
    np.testing.assert_allclose(dense @ factor.solve(b), b, rtol=0, atol=1e-12)
    np.testing.assert_allclose(dense @ factor.solve(b[:, 0]), b[:, 0], rtol=0, atol=1e-12)
    assert factor.name == method


def test_auto_is_cholmod_and_unknown_methods_are_refused():
    assert factor_spd(_banded_spd(), "auto").name == "cholmod"
    with pytest.raises(ValueError, match="allowed"):
        factor_spd(_banded_spd(), "cholesky")
