r"""Ballasted track after Zhai: sleepers, ballast blocks, pads, and their spring layout.

The model is Zhai's three-layer discrete support (Zhai, Wang & Lin 2004, *J. Sound Vib.*
270, 673–683; Zhai 2020, *Vehicle–Track Coupled Dynamics*, Springer, ch. 2), in 3D:

* the two rails are the CHN60 beams of :mod:`railbridge.track.rail`, with a node at every
  sleeper;
* **rail pads**: spring–dampers rail ↔ sleeper rail seat in x, y, z, plus a roll spring of
  the rail relative to the sleeper (the slab fasteners' roll spring, here to the sleeper);
* **sleepers**: rigid bodies with bounce u_z, sway u_y, roll θ_x (Zhai) and longitudinal u_x
  (kept so that rail–deck longitudinal forces reach the girder); pitch and yaw are not
  modelled. Mass m_s, roll inertia I_s. The rail seats are points on the sleeper top at
  y = ±(half gauge), rigidly linked to the sleeper centroid, so a seat moves as
  u_z,seat = u_z + y θ_x and u_y,seat = u_y − h_s/2 θ_x;
* **ballast**: under each rail seat one block of mass m_b moving vertically only, on a
  ballast spring–damper k_b, c_b from the seat; adjacent blocks on the same rail line are
  coupled by shear spring–dampers k_w, c_w (Zhai 2004 §2); below each block a subgrade
  spring–damper k_f, c_f to rigid ground;
* **sleeper–ballast resistance**: lateral (Zhai) and longitudinal spring–dampers from the
  sleeper centroid to the foundation (half to each rail-seat foundation point).

On a girder the foundation points are on the deck (z = 0), rigidly linked to the girder axis
by the coupling layer, and the block-to-deck spring takes the ``deck_*`` values instead of
the subgrade's: the concrete deck replaces the subgrade, so by default the interface is
nearly rigid (1e10 N/m, an assumption) and the ballast layer's own k_b carries the
compliance. A ballast mat is modelled by setting ``deck_stiffness_N_per_m`` to its value.

Static closed forms used for verification and for the reduced off-bridge track: the series
stiffness of one rail seat, the Winkler modulus k = k_series / s, the beam on elastic
foundation (Hetényi 1946) and the same with the shear-coupled ballast layer
(:func:`two_layer_deflection`).

All functions are pure: geometry in, arrays out. Node sets are ordered side-major: index
``side * n + i`` is rail seat / ballast block / foundation point ``i`` (by x) under the left
(side 0, +y) or right (side 1) rail.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.integrate as si
from numpy.typing import ArrayLike, NDArray

from railbridge.fem.dofmap import Dof
from railbridge.params.scenario import BallastConfig

__all__ = [
    "BallastedLayout",
    "SpringGroup",
    "approach_sleeper_positions",
    "ballasted_layout",
    "ballasted_springs",
    "beam_on_elastic_foundation_deflection",
    "series_stiffness",
    "sleeper_positions_on_girders",
    "two_layer_deflection",
]


def sleeper_positions_on_girders(
    girder_start_m: ArrayLike, girder_length_m: float, spacing_m: float
) -> tuple[NDArray, NDArray]:
    """Sleeper x on every girder and the girder (span) index of each.

    n = ⌊L_g / s⌋ sleepers at spacing s, centred on the girder, so that each is at least s/2
    from a girder end (54 sleepers 0.4 m from the ends for L_g = 32.6 m, s = 0.6 m).
    """
    starts = np.atleast_1d(np.asarray(girder_start_m, dtype=float))
    n = int(np.floor(girder_length_m / spacing_m + 1e-9))
    if n < 1:
        raise ValueError(f"sleeper_spacing_m = {spacing_m} exceeds the girder length")
    local = 0.5 * girder_length_m + spacing_m * (np.arange(n) - 0.5 * (n - 1))
    x = (starts[:, None] + local[None, :]).ravel()
    span = np.repeat(np.arange(starts.size), n)
    return x, span


def approach_sleeper_positions(
    bridge_sleeper_x_m: NDArray,
    spacing_m: float,
    lo_m: float,
    hi_m: float,
    bridge_start_m: float,
    bridge_end_m: float,
) -> NDArray:
    """Sleepers on the ground: the bridge's sleeper grid continued outward down to ``lo_m``
    and up to ``hi_m`` (the FE rail ends), keeping only those off the girders."""
    first, last = float(np.min(bridge_sleeper_x_m)), float(np.max(bridge_sleeper_x_m))
    before = first - spacing_m * np.arange(1, int((first - lo_m) / spacing_m + 1e-9) + 1)
    after = last + spacing_m * np.arange(1, int((hi_m - last) / spacing_m + 1e-9) + 1)
    return np.sort(np.concatenate([before[before < bridge_start_m], after[after > bridge_end_m]]))


@dataclass(frozen=True)
class BallastedLayout:
    """Node coordinates of the ballasted track (side-major order, module docstring).

    Attributes
    ----------
    sleeper_x_m : (n,) sleeper positions, increasing
    span : (n,) girder index of each sleeper, −1 on the ground
    sleeper_xyz_m : (n, 3) sleeper centroids
    seat_xyz_m : (2n, 3) rail seats on the sleeper tops
    ballast_xyz_m : (2n, 3) ballast block centres
    base_xyz_m : (2n, 3) foundation points under the blocks (deck top on a girder)
    rail_axis_z_m : height of the rail beam axis
    """

    sleeper_x_m: NDArray
    span: NDArray
    sleeper_xyz_m: NDArray
    seat_xyz_m: NDArray
    ballast_xyz_m: NDArray
    base_xyz_m: NDArray
    rail_axis_z_m: float

    @property
    def n_sleepers(self) -> int:
        """Number of sleepers n."""
        return int(self.sleeper_x_m.size)

    @property
    def seat_span(self) -> NDArray:
        """(2n,) girder index of each rail seat / block / foundation point (−1: ground)."""
        return np.tile(self.span, 2)


def ballasted_layout(
    sleeper_x_m: ArrayLike,
    span: ArrayLike,
    *,
    track_y_m: float,
    rail_half_gauge_m: float,
    deck_z_m: float,
    ballast_depth_m: float,
    sleeper_height_m: float,
    rail_centroid_above_foot_m: float,
) -> BallastedLayout:
    """Coordinates of sleepers, seats, blocks and foundation points (sorted by x).

    Heights: foundation at ``deck_z_m`` (deck top on the girders; the same level on the
    ground), blocks at mid-depth of the ballast, sleeper centroid at mid-height of the
    sleeper, seats and rail foot on the sleeper top (pad thickness neglected), rail axis
    ``rail_centroid_above_foot_m`` higher.
    """
    x = np.asarray(sleeper_x_m, dtype=float)
    sp = np.asarray(span, dtype=np.int64)
    order = np.argsort(x, kind="stable")
    x, sp = x[order], sp[order]
    if np.any(np.diff(x) <= 0.0):
        raise ValueError("ballasted_layout: sleeper positions must be distinct")
    z_top = deck_z_m + ballast_depth_m + sleeper_height_m
    n = x.size
    ys = track_y_m + np.array([rail_half_gauge_m, -rail_half_gauge_m])  # left, right rail

    def points(z: float) -> NDArray:
        return np.column_stack([np.tile(x, 2), np.repeat(ys, n), np.full(2 * n, z)])

    return BallastedLayout(
        sleeper_x_m=x,
        span=sp,
        sleeper_xyz_m=np.column_stack(
            [x, np.full(n, track_y_m), np.full(n, z_top - 0.5 * sleeper_height_m)]
        ),
        seat_xyz_m=points(z_top),
        ballast_xyz_m=points(deck_z_m + 0.5 * ballast_depth_m),
        base_xyz_m=points(deck_z_m),
        rail_axis_z_m=z_top + rail_centroid_above_foot_m,
    )


@dataclass(frozen=True)
class SpringGroup:
    """Parallel spring–dampers between one DOF component of two node sets.

    End i is component ``component_i`` of node ``index_i`` of set ``set_i``; end j likewise.
    Sets: ``"rail"`` (the rail node over seat k, side-major like the seats), ``"sleeper"``,
    ``"seat"``, ``"ballast"``, ``"base"``. Stiffness (N/m or N m/rad) and damping per spring.
    """

    name: str
    set_i: str
    index_i: NDArray
    component_i: Dof
    set_j: str
    index_j: NDArray
    component_j: Dof
    stiffness: NDArray
    damping: NDArray


def _shear_pairs(layout: BallastedLayout) -> NDArray:
    """(m, 2) consecutive ballast blocks along each rail line, across girder joints too
    (the ballast bed is continuous over the abutments and joints)."""
    n = layout.n_sleepers
    i = np.arange(n - 1)
    return np.concatenate([np.column_stack([i, i + 1]), np.column_stack([i + n, i + n + 1])])


def ballasted_springs(layout: BallastedLayout, b: BallastConfig) -> tuple[SpringGroup, ...]:
    """All spring–damper groups of the ballasted track (module docstring), in this order:
    pads (x, y, z, roll), ballast, ballast shear, foundation, sleeper resistance (y, x)."""
    n = layout.n_sleepers
    seats = np.arange(2 * n)
    sleeper_of_seat = seats % n
    on_girder = layout.seat_span >= 0
    pairs = _shear_pairs(layout)

    def full(value: float, size: int = 2 * n) -> NDArray:
        return np.full(size, float(value))

    pad = [
        (Dof.UX, b.pad_longitudinal_stiffness_N_per_m, b.pad_longitudinal_damping_N_s_per_m),
        (Dof.UY, b.pad_lateral_stiffness_N_per_m, b.pad_lateral_damping_N_s_per_m),
        (Dof.UZ, b.pad_vertical_stiffness_N_per_m, b.pad_vertical_damping_N_s_per_m),
    ]
    groups = [
        SpringGroup(f"pad_{name}", "rail", seats, comp, "seat", seats, comp, full(k), full(c))
        for name, (comp, k, c) in zip(("longitudinal", "lateral", "vertical"), pad, strict=True)
    ]
    groups += [
        SpringGroup(
            "pad_roll",
            "rail",
            seats,
            Dof.RX,
            "sleeper",
            sleeper_of_seat,
            Dof.RX,
            full(b.pad_roll_stiffness_N_m_per_rad),
            np.zeros(2 * n),
        ),
        SpringGroup(
            "ballast",
            "seat",
            seats,
            Dof.UZ,
            "ballast",
            seats,
            Dof.UZ,
            full(b.ballast_vertical_stiffness_N_per_m),
            full(b.ballast_vertical_damping_N_s_per_m),
        ),
        SpringGroup(
            "ballast_shear",
            "ballast",
            pairs[:, 0],
            Dof.UZ,
            "ballast",
            pairs[:, 1],
            Dof.UZ,
            full(b.ballast_shear_stiffness_N_per_m, pairs.shape[0]),
            full(b.ballast_shear_damping_N_s_per_m, pairs.shape[0]),
        ),
        # subgrade on the ground, deck interface on a girder (module docstring)
        SpringGroup(
            "foundation",
            "ballast",
            seats,
            Dof.UZ,
            "base",
            seats,
            Dof.UZ,
            np.where(on_girder, b.deck_stiffness_N_per_m, b.subgrade_stiffness_N_per_m),
            np.where(on_girder, b.deck_damping_N_s_per_m, b.subgrade_damping_N_s_per_m),
        ),
    ]
    # sleeper–ballast resistance, split between the two foundation points of the sleeper so
    # that on a girder it reaches the deck at the track (the pair acts at the track centre)
    resistance = [
        (
            "lateral",
            Dof.UY,
            b.sleeper_lateral_stiffness_N_per_m,
            b.sleeper_lateral_damping_N_s_per_m,
        ),
        (
            "longitudinal",
            Dof.UX,
            b.sleeper_longitudinal_stiffness_N_per_m,
            b.sleeper_longitudinal_damping_N_s_per_m,
        ),
    ]
    groups += [
        SpringGroup(
            f"sleeper_{name}",
            "sleeper",
            sleeper_of_seat,
            comp,
            "base",
            seats,
            comp,
            full(0.5 * k),
            full(0.5 * c),
        )
        for name, comp, k, c in resistance
    ]
    return tuple(groups)


def series_stiffness(*stiffness_N_per_m: float) -> float:
    r"""Stiffness of springs in series, :math:`k = (\sum_i 1/k_i)^{-1}`.

    For one rail seat of Zhai's track with the shear springs ignored (statics: the sleeper
    and ballast masses carry no load) :math:`k_{seat} = (1/k_p + 1/k_b + 1/k_f)^{-1}`.
    """
    k = np.asarray(stiffness_N_per_m, dtype=float)
    if np.any(k <= 0.0):
        raise ValueError("series_stiffness: stiffnesses must be > 0")
    return float(1.0 / np.sum(1.0 / k))


def beam_on_elastic_foundation_deflection(
    load_N: float, bending_stiffness_N_m2: float, modulus_N_per_m2: float, x_m: ArrayLike
) -> NDArray:
    r"""Deflection of an infinite Euler–Bernoulli beam on a Winkler foundation under a point load.

    .. math:: w(x) = \frac{P β}{2k} e^{-β|x|}\,(\cos β|x| + \sin β|x|),
              \qquad β = \left(\frac{k}{4EI}\right)^{1/4}

    (Hetényi 1946, *Beams on Elastic Foundation*, ch. 2). For discrete supports of stiffness
    k_seat at spacing s, k = k_seat / s; the error of this smearing at the load is below a
    few per cent for βs < 1 (Knothe & Grassie 1993, *Veh. Syst. Dyn.* 22, 209–262).
    """
    beta = (modulus_N_per_m2 / (4.0 * bending_stiffness_N_m2)) ** 0.25
    xi = beta * np.abs(np.asarray(x_m, dtype=float))
    return load_N * beta / (2.0 * modulus_N_per_m2) * np.exp(-xi) * (np.cos(xi) + np.sin(xi))


def two_layer_deflection(
    load_N: float,
    bending_stiffness_N_m2: float,
    upper_stiffness_N_per_m: float,
    lower_stiffness_N_per_m: float,
    shear_stiffness_N_per_m: float,
    spacing_m: float,
    x_m: ArrayLike,
) -> NDArray:
    r"""Rail deflection on smeared supports with a shear-coupled ballast layer (statics).

    Rail w and ballast w_b per unit length, supports smeared over the spacing s:
    k₁ = k_upper / s (pad and ballast in series, the sleeper carries no static load), k₂ =
    k_lower / s (subgrade), and the shear springs k_w between neighbouring blocks, whose
    lattice operator k_w (2w_i − w_{i−1} − w_{i+1}) has the Fourier symbol
    S(ξ) = 2 k_w (1 − cos ξs) / s per unit length (→ k_w s ξ² for long waves):

    .. math::
        EI w'''' + k_1 (w - w_b) = P δ(x),\qquad
        \mathcal{S}[w_b] + k_2 w_b + k_1 (w_b - w) = 0,

    .. math::
        w(x) = \frac{1}{π}\int_0^∞ \frac{P \cos ξx\, dξ}
               {EIξ^4 + k_1 - k_1^2 / (S(ξ) + k_2 + k_1)}.

    With k_w = 0 this is :func:`beam_on_elastic_foundation_deflection` with the series
    modulus. The ballast shear coupling follows Zhai, Wang & Lin (2004) §2; the transform
    solution is the standard one for beams on two-parameter foundations (Kerr 1964,
    *J. Appl. Mech.* 31, 491–498).
    """
    ei = bending_stiffness_N_m2
    k1 = upper_stiffness_N_per_m / spacing_m
    k2 = lower_stiffness_N_per_m / spacing_m
    kw = shear_stiffness_N_per_m
    s = spacing_m

    def transfer(xi: float) -> float:
        shear = 2.0 * kw * (1.0 - np.cos(xi * s)) / s
        return 1.0 / (ei * xi**4 + k1 - k1**2 / (shear + k2 + k1))

    beta = ((k1 * k2 / (k1 + k2)) / (4.0 * ei)) ** 0.25
    out = []
    for x in np.atleast_1d(np.asarray(x_m, dtype=float)):
        # the integrand decays as ξ⁻⁴: the tail beyond 40 β is < 2e-5 of the total
        val, _ = si.quad(lambda xi, x=x: transfer(xi) * np.cos(xi * x), 0.0, 40.0 * beta, limit=400)
        out.append(load_N * val / np.pi)
    return np.asarray(out).reshape(np.shape(x_m))
