r"""Forward model of the identification: damped modes of the bridge for any bearing damage.

A bearing damage changes only the springs and dampers of the bearings: with B the rows of
the bearings' relative displacements (girder − pier), k and c their coefficients,

.. math:: K(d) = K_0 + B^T \operatorname{diag}(k_d - k_0) B, \qquad
          C(d) = α_d M_b + β_d K_b + C_\text{track} + B^T \operatorname{diag}(c_d) B,

where M_b, K_b are the girders' and piers' own matrices (the Rayleigh part, refitted by
``railbridge run`` at the damaged structure's first and second vertical bending orders,
:func:`railbridge.structure.model.build_structure`). Projected on the intact structure's
modes below a cut-off *widened by the bearings' static shapes* K₀⁻¹Bᵀ
(:func:`railbridge.modal.response.damped_basis`), a change of k spans exactly the static part
of the bearing-force correction, so the low modes of every damaged structure follow from one
intact basis Ψ (load-dependent Ritz vectors; Wilson, Yuan & Dickens 1982, Earthq. Eng.
Struct. Dyn. 10:813): with Ψᵀ M Ψ = I, Ψᵀ K₀ Ψ = Λ₀,

.. math:: K_r = Λ_0 + (BΨ)^T \operatorname{diag}(Δk) (BΨ), \qquad
          \begin{bmatrix} \dot q \\ \ddot q \end{bmatrix} =
          \begin{bmatrix} 0 & I \\ -K_r & -C_r \end{bmatrix}
          \begin{bmatrix} q \\ \dot q \end{bmatrix},

whose eigenvalues are the damped poles λ = −ζω ± iω√(1−ζ²) (ζ = −Re λ/|λ|, f = |λ|/2π).
A hypothesis costs one small dense eigen-solution (≈ 10 ms), so a fine grid of damage rates
needs no interpolation. :func:`exact_poles` rebuilds a damaged structure from its scenario
for the check of this reduction (``tests/test_identify_forward.py``).

**Mode families.** The girder modes of the intact structure below ``f_max_Hz`` (kinetic
energy mostly in the girders) are named by their dominant girder motion and order
(``vertical 1``, ``lateral 1``, ``torsion 1``, ``longitudinal 1`` …). A damaged structure's
modes are followed from the intact ones along the damage rate in small steps by the modal
assurance criterion in the basis coordinates (M-orthonormal basis: the M-weighted MAC of two
shapes Ψa, Ψb is |aᴴb|²/(|a|²|b|²)), so ``lateral 1`` at 80 % damage of case #2 is the mode
the intact sway mode turns into (4.91 → 3.25 Hz on the default bridge).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
from numpy.typing import NDArray

from railbridge.bearing import bearing_set
from railbridge.fem import Dof
from railbridge.fem.damping import rayleigh_coefficients
from railbridge.fem.parts import NodeKind
from railbridge.modal.basis import damped_basis
from railbridge.params.scenario import DamageEntry, Scenario
from railbridge.structure.model import Structure, build_structure

__all__ = [
    "CUTOFF_HZ",
    "DampedModes",
    "ModalBasis",
    "PoleFeatures",
    "damped_modes",
    "exact_poles",
    "modal_basis",
    "scenario_with_damage",
    "spring_coefficients",
]

#: Cut-off of the intact modes in the basis: three times the highest family frequency of
#: interest (25 Hz), so that the Rayleigh refit (f₂ ≈ 18.6 Hz) and the modes in the band
#: are converged (the basis-convergence test checks 60 against 120 Hz).
CUTOFF_HZ = 75.0
#: A mode is a girder mode if the girders carry at least this share of its kinetic energy.
GIRDER_SHARE = 0.5
#: Share of girder u_z energy that makes a mode vertical (as ``build_structure``'s refit).
VERTICAL_SHARE = 0.5
_COMPONENTS = {"longitudinal": Dof.UX, "lateral": Dof.UY, "vertical": Dof.UZ, "torsion": Dof.RX}


def scenario_with_damage(
    base: Scenario, damage: tuple[tuple[int, float], ...], *, speed_km_per_h: float | None = None
) -> Scenario:
    """``base`` with its ``[[damage]]`` replaced by (case, rate) pairs on span 1 (and the
    train speed replaced, if given: the loop law's bearing damping depends on it)."""
    update: dict = {"damage": tuple(DamageEntry(case=c, rate=r) for c, r in damage if r > 0.0)}
    if speed_km_per_h is not None:
        update["train"] = base.train.model_copy(update={"speed_km_per_h": float(speed_km_per_h)})
    return base.model_copy(update=update)


def spring_coefficients(scenario: Scenario) -> tuple[NDArray, NDArray]:
    """(k, c) of every bearing spring of ``scenario``, in the order of
    ``structure.full.bearings.springs`` (span, bearing, restrained axis)."""
    train = scenario.train
    bearings = bearing_set(
        scenario.bearings, scenario.bridge, scenario.damage, train.speed_m_per_s, train.car_length_m
    )
    return bearings.stiffness_N_per_m, bearings.damping_N_s_per_m


@dataclass(frozen=True)
class ModalBasis:
    """The intact structure projected on its widened modal basis Ψ (module docstring).

    ``bearing`` (n_springs, m): BΨ; ``mass_bridge``, ``stiffness_bridge``, ``damping_track``
    (m, m): Ψᵀ M_b Ψ, Ψᵀ K_b Ψ, Ψᵀ C_track Ψ; ``girder_energy`` (4, m, m) the M-weighted
    Gram matrices of the girder u_x, u_y, u_z, r_x DOFs and ``girder_total`` (m, m) of all
    girder DOFs, so that a shape v in basis coordinates has the energy share vᴴ G v / vᴴv.
    """

    scenario: Scenario
    structure: Structure
    basis: NDArray  # Ψ (n_dofs, m)
    eigenvalues: NDArray  # Λ₀ (m,)
    bearing: NDArray
    spring_stiffness_N_per_m: NDArray
    mass_bridge: NDArray
    stiffness_bridge: NDArray
    damping_track: NDArray
    girder_energy: NDArray
    girder_total: NDArray
    cutoff_Hz: float

    @property
    def n_basis(self) -> int:
        return int(self.eigenvalues.size)


def _gram(psi: NDArray, m_psi: NDArray, dofs: NDArray) -> NDArray:
    """Ψ_Sᵀ (MΨ)_S: the energy of DOF subset S in basis coordinates (symmetrised)."""
    g = psi[dofs].T @ m_psi[dofs]
    return 0.5 * (g + g.T)


def modal_basis(scenario: Scenario, *, cutoff_Hz: float = CUTOFF_HZ) -> ModalBasis:
    """Build ``scenario``'s intact structure (its ``[[damage]]`` dropped) and project it."""
    intact = scenario.model_copy(update={"damage": ()})
    structure = build_structure(intact)
    lam, psi = damped_basis(structure, cutoff_Hz)
    full, red = structure.full, structure.full.reduction
    m_psi = np.asarray(structure.mass @ psi)
    mb = red.matrix(full.bridge_mass)
    kb = red.matrix(full.bridge_stiffness)
    ct = red.matrix(full.track_damping)
    energies = np.stack(
        [_gram(psi, m_psi, structure.group_dofs(NodeKind.GIRDER, c)) for c in _COMPONENTS.values()]
    )
    return ModalBasis(
        scenario=intact,
        structure=structure,
        basis=psi,
        eigenvalues=lam,
        bearing=np.asarray(structure.bearing_relative @ psi),
        spring_stiffness_N_per_m=np.asarray(full.bearings.springs.stiffness_N_per_m, float),
        mass_bridge=np.asarray(psi.T @ (mb @ psi)),
        stiffness_bridge=np.asarray(psi.T @ (kb @ psi)),
        damping_track=np.asarray(psi.T @ (ct @ psi)),
        girder_energy=energies,
        girder_total=_gram(psi, m_psi, structure.group_dofs(NodeKind.GIRDER)),
        cutoff_Hz=float(cutoff_Hz),
    )


class PoleFeatures:
    """Frequency f = |λ|/2π and damping ratio ζ = −Re λ/|λ| of the ``poles`` of a record."""

    poles: NDArray

    @property
    def frequency_Hz(self) -> NDArray:
        return np.abs(self.poles) / (2.0 * np.pi)

    @property
    def damping_ratio(self) -> NDArray:
        return -self.poles.real / np.abs(self.poles)


@dataclass(frozen=True)
class DampedModes(PoleFeatures):
    """Damped modes of one damaged structure, one per pole with Im λ > 0, by frequency.

    ``shapes`` (m, n): displacement shapes in basis coordinates (u = Ψ v), unit norm.
    ``girder_share`` (n,), ``component_share`` (n, 4): kinetic-energy shares of the girders
    and of their u_x, u_y, u_z, r_x motion.
    """

    poles: NDArray
    shapes: NDArray
    girder_share: NDArray
    component_share: NDArray
    rayleigh_Hz: tuple[float, float]


def _shares(basis: ModalBasis, v: NDArray) -> tuple[NDArray, NDArray]:
    """Girder and per-component energy shares of shapes v (m, n) in basis coordinates."""
    norm = np.einsum("in,in->n", v.conj(), v).real
    total = np.einsum("in,ij,jn->n", v.conj(), basis.girder_total, v).real / norm
    comp = np.einsum("in,cij,jn->nc", v.conj(), basis.girder_energy, v).real / norm[:, None]
    return total, comp


def _rayleigh_pair(basis: ModalBasis, k_r: NDArray) -> tuple[float, float]:
    """ω₁, ω₂ of the Rayleigh refit: the lowest vertical girder mode and the lowest one at
    or above 1.5 f₁ (the rule of ``build_structure``), from the projected K_r."""
    lam, vec = np.linalg.eigh(k_r)
    _, comp = _shares(basis, vec)
    vertical = np.flatnonzero(comp[:, 2] >= VERTICAL_SHARE)
    w = np.sqrt(np.clip(lam[vertical], 0.0, None))
    if w.size < 2 or not np.any(w >= 1.5 * w[0]):
        raise RuntimeError(
            f"the basis (cut-off {basis.cutoff_Hz:g} Hz) holds no second vertical order"
        )
    return float(w[0]), float(w[np.argmax(w >= 1.5 * w[0])])


def damped_modes(
    basis: ModalBasis,
    spring_stiffness_N_per_m: NDArray,
    spring_damping_N_s_per_m: NDArray,
    *,
    f_max_Hz: float | None = None,
) -> DampedModes:
    """Damped modes of the structure with these bearing coefficients (module docstring).

    ``f_max_Hz``: keep the poles up to this frequency (default: the basis cut-off).
    """
    b = basis.bearing
    dk = np.asarray(spring_stiffness_N_per_m, float) - basis.spring_stiffness_N_per_m
    k_r = np.diag(basis.eigenvalues) + b.T @ (dk[:, None] * b)
    k_r = 0.5 * (k_r + k_r.T)
    w1, w2 = _rayleigh_pair(basis, k_r)
    zeta = basis.scenario.bridge.damping_ratio
    alpha, beta = rayleigh_coefficients(w1, w2, zeta) if zeta > 0.0 else (0.0, 0.0)
    c_r = (
        alpha * basis.mass_bridge
        + beta * basis.stiffness_bridge
        + basis.damping_track
        + b.T @ (np.asarray(spring_damping_N_s_per_m, float)[:, None] * b)
    )
    m = basis.n_basis
    a = np.block([[np.zeros((m, m)), np.eye(m)], [-k_r, -c_r]])
    mu, vec = sla.eig(a)
    f_max = basis.cutoff_Hz if f_max_Hz is None else f_max_Hz
    keep = (mu.imag > 0.0) & (np.abs(mu) <= 2.0 * np.pi * f_max)
    mu, v = mu[keep], vec[:m, keep]
    order = np.argsort(np.abs(mu))
    mu, v = mu[order], v[:, order]
    v = v / np.linalg.norm(v, axis=0)[None, :]
    girder, comp = _shares(basis, v)
    return DampedModes(mu, v, girder, comp, (w1 / (2 * np.pi), w2 / (2 * np.pi)))


def exact_poles(scenario: Scenario, *, cutoff_Hz: float = CUTOFF_HZ, f_max_Hz: float = 25.0):
    """Poles (Im > 0, by frequency, up to ``f_max_Hz``) of ``scenario``'s own structure,
    damage included, in *its own* widened basis: the reference of the reduction's check."""
    structure = build_structure(scenario)
    lam, psi = damped_basis(structure, cutoff_Hz)
    c_r = np.asarray(psi.T @ (structure.damping @ psi))
    m = lam.size
    a = np.block([[np.zeros((m, m)), np.eye(m)], [-np.diag(lam), -c_r]])
    mu = sla.eigvals(a)
    mu = mu[(mu.imag > 0.0) & (np.abs(mu) <= 2 * np.pi * f_max_Hz)]
    return mu[np.argsort(np.abs(mu))]
