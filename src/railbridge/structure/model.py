"""The reduced track–bridge system of a scenario, with damping, and its natural modes.

:func:`build_structure` turns a scenario into the reduced sparse M, C, K the coupled solver
integrates, together with integer DOF maps for the rails, the girder mid-spans and the
bearings. :func:`structure_modes` returns the lowest natural modes with a description of
each (girder vertical / lateral bending, torsion, longitudinal, pier, rail, slab) from the
distribution of its kinetic energy.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp
import xarray as xr
from numpy.typing import NDArray

from railbridge.bearing import BearingSet, bearing_set
from railbridge.fem import (
    Dof,
    Modes,
    energy_fractions,
    lowest_modes,
    modes_near,
    rayleigh_coefficients,
)
from railbridge.fem.parts import NodeKind
from railbridge.params.scenario import Scenario
from railbridge.structure.build import FullModel, assemble_full_model

__all__ = ["Structure", "build_structure", "structure_modes"]

_VERTICAL_MODE_FRACTION = 0.5  # girder z-translation share that makes a mode "vertical"
# f ≥ 1.5 f₁: second vertical order (√3 … 4 f₁ on two supports; N spans spread f₁ by ~5 %)
_SECOND_ORDER_RATIO = 1.5


@dataclass(frozen=True)
class Structure:
    """Reduced linear system and its maps (all DOF indices in the reduced numbering)."""

    full: FullModel
    mass: sp.csr_array
    damping: sp.csr_array
    stiffness: sp.csr_array
    full_to_reduced: NDArray  # −1 for removed (fixed or slave) DOFs
    rayleigh_alpha_per_s: float
    rayleigh_beta_s: float
    rayleigh_modes_Hz: tuple[float, float]
    midspan_vertical_dof: NDArray  # (n_spans,) girder axis uz at mid-span
    midspan_lateral_dof: NDArray  # (n_spans,) girder axis uy at mid-span
    bearing_damping_N_s_per_m: NDArray  # per bearing spring, as in ``damping``

    @property
    def n_dofs(self) -> int:
        """Size of the reduced system."""
        return int(self.stiffness.shape[0])

    @functools.cached_property
    def third_vertical_mode_Hz(self) -> float:
        """f₃: the lowest vertical girder mode of the third bending order (EN 1990 A2.4.4.2.1(4)).

        The lowest vertical girder mode (≥ 50 % of its kinetic energy in girder u_z) at or
        above 1.5 f₂, as f₂ is the lowest one at or above 1.5 f₁ (:func:`_rayleigh_modes`).
        A simply supported beam has f₃ = 2.25 f₂, a girder on soft bearings ≈ 1.9 f₂ (the
        default span: 34.95 Hz = 1.88 f₂). Windows of the 6 N + 10 modes nearest to a
        frequency (N spans) walk up from just above 1.5 f₂ until one holds a vertical mode;
        the first window reaches below 1.5 f₂, so none is skipped. Computed on first use
        (one factorisation a window, ≈ 0.3-1.5 s).

        Raises
        ------
        RuntimeError
            If no such mode is found.
        """
        f2 = self.rayleigh_modes_Hz[1]
        threshold = _SECOND_ORDER_RATIO * f2
        girder_z = self.group_dofs(NodeKind.GIRDER, Dof.UZ)
        n_modes = 6 * self.full.geometry.girder_start_m.size + 10
        # windows of modes walking up from just above 1.5 f2: the first holds the modes on
        # both sides of the threshold, each next one starts where the last one ended
        centre = 1.1 * threshold
        for _ in range(8):
            modes = modes_near(self.stiffness, self.mass, centre, n_modes)
            f = modes.frequencies_Hz
            frac = energy_fractions(modes.shapes, self.mass, girder_z)
            third = f[(frac >= _VERTICAL_MODE_FRACTION) & (f >= threshold)]
            if third.size:
                return float(third.min())
            centre = f[-1] + 0.5 * (f[-1] - f[0])
        raise RuntimeError(
            f"no vertical girder mode at or above 1.5 f2 = {threshold:.4g} Hz up to {f[-1]:.4g} Hz"
        )

    def reduced(self, full_dofs: NDArray) -> NDArray:
        """Reduced index of full DOFs (−1 where removed)."""
        return self.full_to_reduced[np.asarray(full_dofs, dtype=np.int64)]

    def group_dofs(self, kind: int, component: Dof | None = None) -> NDArray:
        """Retained reduced DOFs of all nodes of one :class:`NodeKind` (one component or all)."""
        dm = self.full.dofmap
        nodes = dm.node_ids[self.full.node_kind == kind]
        if nodes.size == 0:
            return np.empty(0, dtype=np.int64)
        if component is None:
            starts = dm.first_dof[dm.node_index(nodes)]
            counts = dm.dofs_per_node[dm.node_index(nodes)]
            full = np.concatenate([s + np.arange(c) for s, c in zip(starts, counts, strict=True)])
        else:
            six = dm.dofs_per_node[dm.node_index(nodes)] == 6
            if int(component) >= 3:
                nodes = nodes[six]
            full = dm.dofs(nodes, component)
        red = self.reduced(full)
        return red[red >= 0]

    @property
    def bearing_labels(self) -> tuple[str, ...]:
        """One label per bearing spring, like ``span1.fixed.z``."""
        return self.full.bearings.labels

    @property
    def bearing_relative(self) -> sp.csr_array:
        """Rows d = girder − pier of every bearing spring over the reduced DOFs (u_full = T u)."""
        t_red = sp.csr_array(self.full.reduction.transformation)
        b = self.full.bearings.springs
        return sp.csr_array(
            sp.vstack([t_red[[i]] - t_red[[j]] for i, j in zip(b.dof_i, b.dof_j, strict=True)])
        )

    @property
    def observation_rows(self) -> sp.csr_array:
        """What a run records of the structure: mid-span uz of every span, then mid-span uy,
        then :attr:`bearing_relative` (the layout of :class:`railbridge.results.RunHistory`)."""
        mid = np.concatenate([self.midspan_vertical_dof, self.midspan_lateral_dof])
        select = sp.csr_array(
            (np.ones(mid.size), (np.arange(mid.size), mid)), shape=(mid.size, self.n_dofs)
        )
        return sp.csr_array(sp.vstack([select, self.bearing_relative]))

    def bearing_forces_from_relative(self, d_m: NDArray, v_m_per_s: NDArray) -> NDArray:
        """Bearing forces K d + C ḋ from relative displacements and velocities (…, n_springs)."""
        return d_m * self.full.bearings.springs.stiffness_N_per_m + v_m_per_s * (
            self.bearing_damping_N_s_per_m
        )

    def bearing_forces(self, u: NDArray, v: NDArray) -> NDArray:
        """Bearing forces K d + C ḋ (N) of the reduced state u, v (``(n,)`` or ``(n_t, n)``);
        d = girder − pier, so z < 0 is compression."""
        rel = self.bearing_relative
        return self.bearing_forces_from_relative(
            (rel @ np.asarray(u).T).T, (rel @ np.asarray(v).T).T
        )

    def with_bearing_damping(self, damping_N_s_per_m: NDArray) -> Structure:
        """The same structure with new bearing damping coefficients (one per spring).

        Mass, stiffness, modes and the Rayleigh coefficients do not depend on the bearing
        damping, so only C is rebuilt: a speed sweep under the loop law (ω = 2π v / L_car)
        reuses one assembled structure and its eigen-solution.
        """
        c_b = np.asarray(damping_N_s_per_m, dtype=float)
        if c_b.shape != self.bearing_damping_N_s_per_m.shape:
            raise ValueError(
                f"bearing damping needs {self.bearing_damping_N_s_per_m.size} values, "
                f"got {c_b.size}"
            )
        c = _damping_matrix(self.full, c_b, self.rayleigh_alpha_per_s, self.rayleigh_beta_s)
        return replace(self, damping=c, bearing_damping_N_s_per_m=c_b)


def _damping_matrix(
    full: FullModel, bearing_damping: NDArray, alpha: float, beta: float
) -> sp.csr_array:
    """C = C_track + C_bearings + α M_bridge + β K_bridge in reduced DOFs."""
    red = full.reduction
    c_discrete = red.matrix(
        sp.csr_array(full.track_damping + full.bearing_damping_matrix(bearing_damping))
    )
    c = c_discrete + alpha * red.matrix(full.bridge_mass) + beta * red.matrix(full.bridge_stiffness)
    return sp.csr_array(c)


def _midspan_dofs(full: FullModel, f2r: NDArray) -> tuple[NDArray, NDArray]:
    """Reduced uz and uy DOFs of the girder axis at each mid-span."""
    dm = full.dofmap
    mid_v, mid_l = [], []
    for ids, xs, xm in zip(
        full.girder_nodes, full.girder_x_m, full.geometry.midspan_m, strict=True
    ):
        node = ids[int(np.argmin(np.abs(xs - xm)))]
        mid_v.append(f2r[dm.dofs(np.array([node]), Dof.UZ)[0]])
        mid_l.append(f2r[dm.dofs(np.array([node]), Dof.UY)[0]])
    return np.array(mid_v), np.array(mid_l)


def _rayleigh_pair(
    modes: Modes, m: sp.csr_array, girder_z: NDArray
) -> tuple[int | None, int | None]:
    """Indices of f₁ and f₂ (:func:`_rayleigh_modes`) among ``modes`` (None: not there)."""
    frac = energy_fractions(modes.shapes, m, girder_z)
    f = modes.frequencies_Hz
    vertical = np.flatnonzero((frac >= _VERTICAL_MODE_FRACTION) & (f > 0.01))
    if vertical.size == 0:
        return None, None
    first = int(vertical[0])
    second = vertical[f[vertical] >= _SECOND_ORDER_RATIO * f[first]]
    return first, (int(second[0]) if second.size else None)


def _rayleigh_modes(
    k: sp.csr_array, m: sp.csr_array, girder_z: NDArray, n_spans: int
) -> tuple[float, float]:
    """Circular frequencies ω₁ < ω₂ at which the Rayleigh damping gives the bridge its ζ.

    ω₁ is the lowest vertical girder mode of the whole structure (f₁, first vertical order),
    ω₂ the lowest vertical girder mode at or above 1.5 f₁ (f₂, second vertical order): the
    frequencies one span is damped at, whatever the number of spans. A mode is vertical if
    girder u_z carries at least half of its kinetic energy. On its two supports a girder has
    its second vertical order between √3 f₁ (rigid girder on soft bearings: bounce, then
    pitch) and 4 f₁ (flexible girder on rigid supports): 3.55 f₁ for the default 31.5 m span
    with its track, 1.88 f₁ for an 11 m span on the same bearings and piers. N spans coupled
    through their shared piers and the rails spread the first order into a band of N modes
    up to +5 % above f₁ (10 spans of 31.5 m, slab track; +16 % for 11 m spans), so 1.5 f₁
    separates the orders. The second vertical mode would, for N ≥ 2, lie in that band: ζ(ω)
    would be fixed twice near f₁ and rise to 3.75 % instead of 2 % at f₂ (2 spans, slab
    track: 5.20 and 5.37 Hz instead of 5.20 and 18.29 Hz).

    For one span the pair is the first two vertical modes, as before, unless the second lies
    below 1.5 f₁. Below f₂ each span has about five modes (longitudinal, lateral, torsion,
    pier, first vertical bending), so the lowest 6 N + 10 modes are searched (16 for one
    span), then two and four times as many if f₂ is not among them.

    Raises
    ------
    RuntimeError
        If f₁ or f₂ is not among the lowest 4 (6 N + 10) modes, or among all modes of a
        small model: there is no vertical girder mode of the second order to damp at.
    """
    n = int(k.shape[0])
    n_modes = min(6 * n_spans + 10, n)
    for attempt in range(3):
        if attempt:
            n_modes = min(2 * n_modes, n)
        modes = lowest_modes(k, m, n_modes)
        first, second = _rayleigh_pair(modes, m, girder_z)
        if second is not None:
            w = modes.angular_frequencies_rad_per_s
            return float(w[first]), float(w[second])
        if n_modes == n:
            break
    f = modes.frequencies_Hz
    searched = (
        f"the lowest {n_modes} modes ({f[0]:.3g}–{f[-1]:.3g} Hz) of the {n_spans}-span structure"
    )
    vertical = (
        f"vertical girder mode (≥ {_VERTICAL_MODE_FRACTION:.0%} of its kinetic energy in girder "
        "u_z)"
    )
    if first is None:
        raise RuntimeError(f"Rayleigh damping: no {vertical} among {searched}")
    raise RuntimeError(
        f"Rayleigh damping: the lowest {vertical} is at {f[first]:.4g} Hz, but none is at or "
        f"above {_SECOND_ORDER_RATIO:g} × {f[first]:.4g} Hz among {searched}"
    )


def build_structure(scenario: Scenario, bearings: BearingSet | None = None) -> Structure:
    """Assemble the reduced, damped track–bridge system of ``scenario``.

    ``bearings``: the bearing set of the run (:func:`railbridge.solver.setup.resolve`);
    default: the scenario's own, at its train's loading frequency.

    The girders and piers get Rayleigh damping α M + β K with ζ = ``bridge.damping_ratio``
    at f₁ and f₂, the lowest vertical girder modes of the first and second bending order
    (:func:`_rayleigh_modes`; for the default span 5.23 and 18.57 Hz).
    """
    if bearings is None:
        train = scenario.train
        bearings = bearing_set(
            scenario.bearings,
            scenario.bridge,
            scenario.damage,
            train.speed_m_per_s,
            train.car_length_m,
        )
    full = assemble_full_model(
        scenario.track, scenario.bridge, bearings.elements, scenario.track_offsets_m
    )
    red = full.reduction
    k = red.matrix(full.stiffness)
    m = red.matrix(full.mass)
    f2r = -np.ones(red.n_full, dtype=np.int64)
    f2r[red.retained] = np.arange(red.n_reduced)
    mid_v, mid_l = _midspan_dofs(full, f2r)
    c_b = np.asarray(full.bearings.springs.damping_N_s_per_m, dtype=float)
    partial = Structure(
        full, m, sp.csr_array(m.shape), k, f2r, 0.0, 0.0, (0.0, 0.0), mid_v, mid_l, c_b
    )
    # Rayleigh damping of the bridge at its first and second vertical bending orders
    girder_z = partial.group_dofs(NodeKind.GIRDER, Dof.UZ)
    w1, w2 = _rayleigh_modes(k, m, girder_z, scenario.bridge.n_spans)
    zeta = scenario.bridge.damping_ratio
    alpha, beta = rayleigh_coefficients(w1, w2, zeta) if zeta > 0.0 else (0.0, 0.0)
    return replace(
        partial,
        damping=_damping_matrix(full, c_b, alpha, beta),
        rayleigh_alpha_per_s=float(alpha),
        rayleigh_beta_s=float(beta),
        rayleigh_modes_Hz=(float(w1 / (2 * np.pi)), float(w2 / (2 * np.pi))),
    )


def _describe(fr: dict[str, float]) -> str:
    """Text of a mode from its kinetic-energy shares (module docstring)."""
    groups = {k: v for k, v in fr.items() if not k.startswith("girder_")}
    top = max(groups, key=groups.get)
    if top != "girder":
        return f"{top} mode ({groups[top]:.0%} of kinetic energy)"
    parts = {
        "vertical bending": fr["girder_uz"],
        "lateral": fr["girder_uy"],
        "torsion": fr["girder_rx"],
        "longitudinal": fr["girder_ux"],
    }
    total = sum(parts.values()) or 1.0
    ranked = sorted(parts, key=parts.get, reverse=True)
    text = "girder " + ranked[0]
    if parts[ranked[1]] > 0.25 * total:
        text += " + " + ranked[1]
    return text


def structure_modes(structure: Structure, n_modes: int = 12) -> xr.Dataset:
    """Lowest natural modes (undamped) with descriptions and energy shares.

    Returns
    -------
    xarray.Dataset
        ``frequency_Hz`` and ``description`` over ``mode``; ``energy_share`` over (mode,
        group) for the node groups rail, slab, girder, pier.
    """
    modes = lowest_modes(structure.stiffness, structure.mass, n_modes)
    groups = {name: structure.group_dofs(code) for code, name in enumerate(NodeKind.NAMES)}
    shares = {
        name: energy_fractions(modes.shapes, structure.mass, dofs)
        if dofs.size
        else np.zeros(n_modes)
        for name, dofs in groups.items()
        if name != "bearing"
    }
    comps = {
        f"girder_{c.name.lower()}": energy_fractions(
            modes.shapes, structure.mass, structure.group_dofs(NodeKind.GIRDER, c)
        )
        for c in (Dof.UX, Dof.UY, Dof.UZ, Dof.RX)
    }
    descriptions = []
    for i in range(n_modes):
        fr = {k: float(v[i]) for k, v in {**shares, **comps}.items()}
        descriptions.append(_describe(fr))
    names = list(shares)
    ds = xr.Dataset(
        coords={
            "mode": ("mode", np.arange(1, n_modes + 1), {"units": "1", "long_name": "mode"}),
            "group": ("group", names, {"units": "1", "long_name": "node group"}),
        },
    )
    ds["frequency_Hz"] = (
        "mode",
        modes.frequencies_Hz,
        {"units": "Hz", "long_name": "natural frequency"},
    )
    ds["description"] = (
        "mode",
        np.array(descriptions, dtype=str),
        {"units": "1", "long_name": "mode description"},
    )
    ds["energy_share"] = (
        ("mode", "group"),
        np.column_stack([shares[n] for n in names]),
        {"units": "1", "long_name": "share of kinetic energy"},
    )
    ds.attrs.update(
        n_dofs=structure.n_dofs,
        rayleigh_alpha_per_s=structure.rayleigh_alpha_per_s,
        rayleigh_beta_s=structure.rayleigh_beta_s,
    )
    return ds
