"""The forward model of the identification (railbridge.identify.forward): the reduced
damped modes of a damaged structure against a rebuild of that structure, the basis's
convergence, and the Rayleigh refit's damping at its two orders."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.identify.forward import (
    damped_modes,
    exact_poles,
    modal_basis,
    scenario_with_damage,
    spring_coefficients,
)
from railbridge.structure.model import build_structure

F_MAX = 25.0


def _reduced_poles(basis, case: int, rate: float) -> np.ndarray:
    sc = scenario_with_damage(basis.scenario, ((case, rate),))
    k, c = spring_coefficients(sc)
    return damped_modes(basis, k, c, f_max_Hz=F_MAX).poles


@pytest.mark.parametrize(("case", "rate"), [(2, 0.8), (3, 0.8), (7, 0.5)])
def test_one_intact_basis_gives_the_damaged_structures_poles(basis, case, rate):
    """A change of bearing stiffness spans the basis's static bearing shapes, so the damaged
    structure's poles follow from the intact basis as from the damaged structure's own."""
    reduced = _reduced_poles(basis, case, rate)
    exact = exact_poles(scenario_with_damage(basis.scenario, ((case, rate),)), f_max_Hz=F_MAX)
    assert reduced.size == exact.size
    # 1e-3: the two bases differ only in the modes above the cut-off (75 Hz), which move
    # the ones below 25 Hz by far less; damage shifts them by 1-35 %
    np.testing.assert_allclose(np.abs(reduced), np.abs(exact), rtol=1e-3)
    zeta_r, zeta_e = -reduced.real / np.abs(reduced), -exact.real / np.abs(exact)
    # 2 % of ζ: the damping of the heavily damped modes (ζ 15-20 %) is the less converged
    np.testing.assert_allclose(zeta_r, zeta_e, rtol=2e-2)


@pytest.mark.slow
def test_intact_poles_match_the_rebuild(basis):
    k, c = spring_coefficients(basis.scenario)
    reduced = damped_modes(basis, k, c, f_max_Hz=F_MAX).poles
    exact = exact_poles(basis.scenario, f_max_Hz=F_MAX)
    # same basis, only the Rayleigh refit recomputed from the projected K: round-off only
    np.testing.assert_allclose(reduced, exact, rtol=1e-6)


def test_the_basis_is_converged_in_its_cut_off(basis):
    """60 Hz and 75 Hz bases give the same family poles at a strong damage."""
    small = modal_basis(basis.scenario, cutoff_Hz=60.0)
    p75, p60 = _reduced_poles(basis, 3, 0.8), _reduced_poles(small, 3, 0.8)
    assert p75.size == p60.size
    # 2e-3: the 60-75 Hz modes carry a small share of the bearing shapes' static correction
    np.testing.assert_allclose(np.abs(p60), np.abs(p75), rtol=2e-3)


def test_rayleigh_refit_uses_the_damaged_structures_orders(basis):
    """The reduced model refits α, β at the damaged structure's f₁ and f₂ as
    ``build_structure`` does (seed §4: 2 % at the first two vertical bending orders)."""
    sc = scenario_with_damage(basis.scenario, ((3, 0.8),))
    k, c = spring_coefficients(sc)
    reduced = damped_modes(basis, k, c, f_max_Hz=F_MAX).rayleigh_Hz
    # 1e-3: undamped orders of the reduced K against the full eigen-solution
    np.testing.assert_allclose(reduced, build_structure(sc).rayleigh_modes_Hz, rtol=1e-3)
