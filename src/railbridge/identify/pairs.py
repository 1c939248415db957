"""Two damaged bearings at once: the option ``railbridge identify --pairs``.

The hypotheses are every pair of seed Table 3's cases (a < b) on a coarse grid of both rates
(:data:`PAIR_RATE_STEP` up to :data:`PAIR_MAX_RATE`, both above zero: a pair with one rate 0
is a single damage, already in :class:`railbridge.identify.table.ModalTable`). Families are
followed as in the single table: along a's rate from the single table's tracked shapes,
then along b's rate in sub-steps of :data:`TRACK_STEP`. Two cases never act on the same
spring (each is one bearing in one direction).

The posterior compares one-damage and two-damage explanations with the prior
P(intact) = 0.5, P(one damage) = 0.5 (1 − :data:`PRIOR_PAIR`), P(two) = 0.5 :data:`PRIOR_PAIR`,
each spread evenly over its hypotheses: two damages are less likely a priori than one, and a
two-damage hypothesis must explain the data better to win (Occam's factor is the spread of
its prior over 28 × 64 hypotheses against 8 × 45). The grid is coarse, so each prediction
carries the grid's own error (:func:`railbridge.identify.table.rate_grid_sd`): a truth
between grid points is not penalised as a miss.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np
from numpy.typing import NDArray

from railbridge.identify.forward import (
    PoleFeatures,
    damped_modes,
    scenario_with_damage,
    spring_coefficients,
)
from railbridge.identify.inverse import (
    PRIOR_INTACT,
    RATE_INTERVAL,
    Posterior,
    Uncertainty,
    _interval,
    hypothesis_costs,
)
from railbridge.identify.oma import IdentifiedMode
from railbridge.identify.table import (
    F_MAX_HZ,
    Channel,
    ModalTable,
    channel_shapes,
    rate_grid_sd,
    track,
)

__all__ = [
    "PAIR_MAX_RATE",
    "PAIR_RATE_STEP",
    "PRIOR_PAIR",
    "PairTable",
    "PairVerdict",
    "pair_shapes",
    "pair_table",
    "pair_verdict",
]

#: Grid of each rate of a pair.
PAIR_RATE_STEP = 0.1
PAIR_MAX_RATE = 0.8
#: Sub-step of the family tracking along the second rate.
TRACK_STEP = 0.05
#: Prior share of two damages among the damaged bridges.
PRIOR_PAIR = 0.2


@dataclass(frozen=True)
class PairTable(PoleFeatures):
    """Family modes of every pair hypothesis, arrays over (pair, rate a, rate b, family)."""

    single: ModalTable
    pairs: tuple[tuple[int, int], ...]
    rates: NDArray  # PAIR_RATE_STEP … PAIR_MAX_RATE
    poles: NDArray
    shapes: NDArray  # (pair, ra, rb, family, m)
    spring_stiffness: NDArray  # (pair, ra, rb, spring)
    spring_damping: NDArray


def _along_b(single: ModalTable, a: int, ra: float, b: int, rates: NDArray) -> tuple:
    """Poles, shapes and springs of (a at ra, b at each of ``rates``), tracked from (a, ra)."""
    basis, base = single.basis, single.basis.scenario
    ci, ri = single.cases.index(a), int(np.argmin(np.abs(single.rates - ra)))
    prev = single.shapes[ci, ri].T
    steps = np.round(np.arange(TRACK_STEP, rates[-1] + 1e-9, TRACK_STEP), 6)
    out = []
    for rb in steps:
        sc = scenario_with_damage(base, ((a, ra), (b, float(rb))))
        k, c = spring_coefficients(sc)
        modes = damped_modes(basis, k, c, f_max_Hz=2.0 * F_MAX_HZ)
        j = track(prev, modes)
        prev = modes.shapes[:, j]
        if np.any(np.isclose(rates, rb)):
            out.append((modes.poles[j], prev.T, k, c))
    return out


def pair_table(single: ModalTable) -> PairTable:
    """Every pair of cases on the coarse grid (≈ 28 × 8 × 16 eigen-solutions, ≈ 1 min)."""
    rates = np.round(np.arange(PAIR_RATE_STEP, PAIR_MAX_RATE + 1e-9, PAIR_RATE_STEP), 6)
    pairs = tuple(combinations(single.cases, 2))
    n_p, n_r, n_f = len(pairs), rates.size, len(single.families)
    m, n_s = single.basis.n_basis, single.spring_stiffness.shape[-1]
    poles = np.empty((n_p, n_r, n_r, n_f), complex)
    shapes = np.empty((n_p, n_r, n_r, n_f, m), complex)
    k_all, c_all = np.empty((n_p, n_r, n_r, n_s)), np.empty((n_p, n_r, n_r, n_s))
    for pi, (a, b) in enumerate(pairs):
        for ia, ra in enumerate(rates):
            for ib, (p, v, k, c) in enumerate(_along_b(single, a, float(ra), b, rates)):
                poles[pi, ia, ib], shapes[pi, ia, ib] = p, v
                k_all[pi, ia, ib], c_all[pi, ia, ib] = k, c
    return PairTable(single, pairs, rates, poles, shapes, k_all, c_all)


def pair_shapes(table: PairTable, channels: tuple[Channel, ...]) -> NDArray:
    """Predicted channel signals (pair, ra, rb, family, channel), as
    :func:`railbridge.identify.table.channel_shapes` for the single table."""
    n_p, n_r = len(table.pairs), table.rates.size
    flat = ModalTable(
        table.single.basis,
        table.single.families,
        tuple(range(n_p)),
        np.zeros(n_r * n_r),
        table.poles.reshape(n_p, n_r * n_r, -1),
        table.shapes.reshape(n_p, n_r * n_r, *table.shapes.shape[-2:]),
        table.spring_stiffness.reshape(n_p, n_r * n_r, -1),
        table.spring_damping.reshape(n_p, n_r * n_r, -1),
    )
    out = channel_shapes(flat, channels)
    return out.reshape(n_p, n_r, n_r, *out.shape[-2:])


@dataclass(frozen=True)
class PairVerdict:
    """One or two damaged bearings: P(two | damaged), the best pair and each rate's 90 %
    interval from that pair's marginals."""

    p_two: float
    pair: tuple[int, int]
    pair_probability: float  # of the two-damage mass
    rate_map: tuple[float, float]
    rate_interval: tuple[tuple[float, float], tuple[float, float]]


def pair_verdict(
    single: Posterior,
    table: PairTable,
    measured: list[IdentifiedMode],
    shapes: NDArray | None,
    *,
    weights: NDArray | None = None,
    uncertainty: Uncertainty | None = None,
    extra_cost: NDArray | None = None,
) -> PairVerdict:
    """Compare the two-damage hypotheses with ``single``'s (module docstring);
    ``extra_cost`` (pair, ra, rb): independent evidence (the quasi-static features)."""
    unc = uncertainty or Uncertainty()
    f, z = table.frequency_Hz, table.damping_ratio
    grid_error = (rate_grid_sd(f, (1, 2)), rate_grid_sd(z, (1, 2)))
    cost, _ = hypothesis_costs(f, z, shapes, measured, weights, unc, grid_error)
    if extra_cost is not None:
        cost = cost + np.asarray(extra_cost, float)
    n_single = single.cost.shape[0] * (single.cost.shape[1] - 1)
    log_single = np.log((1 - PRIOR_INTACT) * (1 - PRIOR_PAIR) / n_single) - single.cost[:, 1:]
    log_pair = np.log((1 - PRIOR_INTACT) * PRIOR_PAIR / cost.size) - cost
    top = max(float(log_single.max()), float(log_pair.max()))
    p_single, p_pair = np.exp(log_single - top), np.exp(log_pair - top)
    p_two = float(p_pair.sum() / (p_pair.sum() + p_single.sum()))
    by_pair = p_pair.sum(axis=(1, 2))
    pi = int(np.argmax(by_pair))
    grid = p_pair[pi]
    ia, ib = np.unravel_index(int(np.argmax(grid)), grid.shape)
    return PairVerdict(
        p_two=p_two,
        pair=table.pairs[pi],
        pair_probability=float(by_pair[pi] / by_pair.sum()),
        rate_map=(float(table.rates[ia]), float(table.rates[ib])),
        rate_interval=(
            _interval(table.rates, grid.sum(axis=1), RATE_INTERVAL),
            _interval(table.rates, grid.sum(axis=0), RATE_INTERVAL),
        ),
    )
