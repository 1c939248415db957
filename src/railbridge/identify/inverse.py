r"""The inverse step: a posterior over damage case and rate from identified modes.

Each hypothesis h = (case, rate) of a :class:`railbridge.identify.table.ModalTable`
predicts its families' frequency f, damping ratio ζ and complex shape φ at the channels. The
measured modes are assigned to the predicted families one-to-one (Hungarian method,
:func:`scipy.optimize.linear_sum_assignment`), a measured mode left without a family being
*spurious* at a fixed cost; the cost of a pairing is the Gaussian negative log-likelihood

.. math:: \tfrac12 \Big(\frac{f_i - f_h}{σ_{f,i}}\Big)^2
        + \tfrac12 \Big(\frac{ζ_i - ζ_h}{σ_{ζ,i}}\Big)^2
        + \tfrac12 \Big(\frac{1 - \mathrm{MAC}(φ_i, φ_h)}{σ_\mathrm{MAC}}\Big)^2,

the shape term only with two or more channels (the MAC of one channel is 1) and for modes
carrying at least :data:`SHAPE_SHARE` of the free decay's energy: the fitted shape of a weak,
heavily damped mode next to another is not reliable (on the default bridge, lateral 2 and
torsion 1 at 9.3 and 9.8 Hz, ζ ≈ 18 %, 0.1 % of the energy, MAC 0.2-0.7 against the model
in a noise-free coupled run whose strong modes match to MAC 0.9999). The variances
add the identification's own scatter (:class:`railbridge.identify.oma.IdentifiedMode`) and a
floor for what the model does not know (:class:`Uncertainty`): σ_f² = sd_f² + (r_f f)²,
σ_ζ² = sd_ζ² + (r_ζ ζ + a_ζ)². Families no measured mode is assigned to cost nothing: a
mode the passage did not excite, or the channels do not see, is no evidence. With
p(h | data) ∝ exp(−cost(h)) p(h) and the prior P(intact) = :data:`PRIOR_INTACT`, the rest
spread evenly over the cases and the rates above zero, the verdict (:func:`verdict`) is

* *intact* when the posterior mass below :data:`INTACT_BELOW` is at least one half;
* else the smallest set of cases holding :data:`CASE_MASS` of the damaged mass: one case is
  an identification, several are "not identifiable from these channels" between them;
* the rate's central 90 % interval from the rate marginal of that set.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linear_sum_assignment

from railbridge.identify.oma import IdentifiedMode
from railbridge.identify.table import ModalTable

__all__ = [
    "CASE_MASS",
    "INTACT_BELOW",
    "PRIOR_INTACT",
    "SHAPE_SHARE",
    "Posterior",
    "Uncertainty",
    "Verdict",
    "hypothesis_costs",
    "posterior",
    "verdict",
]

#: Prior probability of the intact bridge (an owner who asks does not know; even odds).
PRIOR_INTACT = 0.5
#: A rate below this is reported as intact (the grid's 0.02 steps resolve it).
INTACT_BELOW = 0.1
#: Posterior share of the damaged mass the reported case set holds.
CASE_MASS = 0.9
#: Least energy share of a measured mode for its shape to count (module docstring).
SHAPE_SHARE = 0.01
#: Central interval of the reported rate.
RATE_INTERVAL = 0.9


@dataclass(frozen=True)
class Uncertainty:
    """Model floor of the feature variances (module docstring).

    ``frequency_rel`` 0.2 %: what separates the model's frequency from a measured one at
    unchanged bearings (the train's mass on the approach track, the time step); damping is
    known far worse (5 % of ζ plus 0.001). ``mac_sd`` 0.03: the strong modes of a coupled
    free decay match the model to 1 − MAC ≤ 1e-4 without noise and ≈ 1e-3 at 2 % noise
    (docs/identify.md); the floor leaves an order of magnitude and more for sensor placement
    and model error. ``spurious_cost``: a measured mode no family explains
    costs as much as a 3-σ frequency miss.
    """

    frequency_rel: float = 0.002
    damping_rel: float = 0.05
    damping_abs: float = 0.001
    mac_sd: float = 0.03
    spurious_cost: float = 4.5


@dataclass(frozen=True)
class Posterior:
    """p(case, rate | data) over the table's grid; column 0 (rate 0) is the one intact
    hypothesis, counted once (its mass sits in ``intact``)."""

    cases: tuple[int, ...]
    rates: NDArray
    cost: NDArray  # (case, rate) negative log-likelihood
    probability: NDArray  # (case, rate), rate 0 column zero; sums with intact to 1
    intact: float  # posterior of the intact hypothesis
    assignment: NDArray  # (case, rate, measured) family index, −1 spurious

    def damaged_below(self, rate: float) -> float:
        """Posterior of a damage below ``rate`` (the intact hypothesis included)."""
        return self.intact + float(self.probability[:, self.rates < rate].sum())


@dataclass(frozen=True)
class Verdict:
    """What the measurement says (module docstring)."""

    intact: bool
    p_intact: float
    cases: tuple[int, ...]  # the reported case set (empty when intact)
    case_probability: dict[int, float] = field(default_factory=dict)  # of the damaged mass
    rate_map: float = 0.0
    rate_interval: tuple[float, float] = (0.0, 0.0)
    #: Why the measurement says nothing (no stable mode and no usable response to the
    #: train's weight); None when it carries evidence. Such a verdict is neither intact nor
    #: damaged: the posterior is the prior, and "intact" would mislead an owner.
    no_evidence: str | None = None

    @property
    def identified(self) -> bool:
        return not self.intact and len(self.cases) == 1

    @classmethod
    def without_evidence(cls, reason: str) -> Verdict:
        """The verdict of a measurement from which no feature could be extracted."""
        return cls(intact=False, p_intact=float("nan"), cases=(), no_evidence=reason)


def _pair_cost(
    measured: list[IdentifiedMode],
    f: NDArray,
    zeta: NDArray,
    shapes: NDArray | None,
    weights: NDArray | None,
    unc: Uncertainty,
    model_sd: tuple[NDArray, NDArray] | None = None,
) -> NDArray:
    """Cost (n_meas, n_fam) of pairing each measured mode with each predicted family;
    ``model_sd`` (sd_f, sd_ζ) per family adds the prediction's own error (a coarse grid)."""
    fm = np.array([m.frequency_Hz for m in measured])[:, None]
    zm = np.array([m.damping_ratio for m in measured])[:, None]
    var_f = np.array([m.frequency_sd_Hz for m in measured])[:, None] ** 2
    var_f = var_f + (unc.frequency_rel * fm) ** 2
    var_z = np.array([m.damping_sd for m in measured])[:, None] ** 2
    var_z = var_z + (unc.damping_rel * zm + unc.damping_abs) ** 2
    if model_sd is not None:
        var_f, var_z = var_f + model_sd[0][None, :] ** 2, var_z + model_sd[1][None, :] ** 2
    cost = 0.5 * (fm - f[None, :]) ** 2 / var_f + 0.5 * (zm - zeta[None, :]) ** 2 / var_z
    if shapes is not None and shapes.shape[1] > 1:
        a = np.array([m.shape for m in measured]) * weights[None, :]  # (n_meas, n_ch)
        b = shapes * weights[None, :]  # (n_fam, n_ch)
        num = np.abs(a.conj() @ b.T) ** 2
        den = np.outer(np.sum(np.abs(a) ** 2, 1), np.sum(np.abs(b) ** 2, 1))
        mac = num / np.where(den > 0.0, den, 1.0)
        strong = np.array([m.energy_share >= SHAPE_SHARE for m in measured])
        cost += np.where(strong[:, None], 0.5 * ((1.0 - mac) / unc.mac_sd) ** 2, 0.0)
    return cost


def _assign(cost: NDArray, spurious: float) -> tuple[float, NDArray]:
    """Least total cost of explaining every measured mode by a family or as spurious."""
    n_meas, n_fam = cost.shape
    dummy = np.full((n_meas, n_meas), np.inf)
    np.fill_diagonal(dummy, spurious)
    full = np.hstack([cost, dummy])
    rows, cols = linear_sum_assignment(full)
    out = np.where(cols < n_fam, cols, -1)
    return float(full[rows, cols].sum()), out[np.argsort(rows)]


def hypothesis_costs(
    f: NDArray,
    zeta: NDArray,
    channel_shapes: NDArray | None,
    measured: list[IdentifiedMode],
    weights: NDArray | None,
    unc: Uncertainty,
    model_sd: tuple[NDArray, NDArray] | None = None,
) -> tuple[NDArray, NDArray]:
    """Cost and assignment of every hypothesis: ``f``, ``zeta`` (…, family) over any
    leading dims, ``channel_shapes`` (…, family, channel) or None, ``model_sd`` a pair of
    (…, family) arrays of the predictions' own standard deviations (or None)."""
    lead = f.shape[:-1]
    n_ch = 0 if channel_shapes is None else channel_shapes.shape[-1]
    w = np.ones(n_ch) if weights is None else np.asarray(weights, float)
    cost = np.zeros(lead)
    assignment = np.full((*lead, len(measured)), -1)
    if measured:
        for idx in np.ndindex(*lead):
            sh = None if channel_shapes is None else channel_shapes[idx]
            sd = None if model_sd is None else (model_sd[0][idx], model_sd[1][idx])
            pc = _pair_cost(measured, f[idx], zeta[idx], sh, w, unc, sd)
            cost[idx], assignment[idx] = _assign(pc, unc.spurious_cost)
    return cost, assignment


def posterior(
    table: ModalTable,
    measured: list[IdentifiedMode],
    channel_shapes: NDArray | None = None,
    *,
    weights: NDArray | None = None,
    uncertainty: Uncertainty | None = None,
    extra_cost: NDArray | None = None,
) -> Posterior:
    """Posterior over the table's hypotheses given the measured modes (module docstring).

    ``channel_shapes`` (case, rate, family, channel): the predicted complex signal of every
    family at the measured channels (:func:`railbridge.identify.table.channel_shapes`), in
    the channels' units like the measured shapes; ``weights`` (channel,): 1 / noise level
    of each channel, so that channels of other units weigh alike in the MAC;
    ``extra_cost`` (case, rate): the negative log-likelihood of independent evidence (the
    quasi-static features, :mod:`railbridge.identify.quasistatic`), added to the modal one.
    """
    unc = uncertainty or Uncertainty()
    cost, assignment = hypothesis_costs(
        table.frequency_Hz, table.damping_ratio, channel_shapes, measured, weights, unc
    )
    if extra_cost is not None:
        # the intact column holds one hypothesis; every rate-0 cell is the same bridge
        cost = cost + np.asarray(extra_cost, float)
    n_c, n_r = cost.shape
    log_prior = np.full((n_c, n_r), np.log((1.0 - PRIOR_INTACT) / (n_c * (n_r - 1))))
    log_prior[:, 0] = -np.inf
    log_p = log_prior - cost
    log_intact = np.log(PRIOR_INTACT) - cost[0, 0]
    top = max(float(np.max(log_p)), log_intact)
    p = np.exp(log_p - top)
    p_int = float(np.exp(log_intact - top))
    total = p.sum() + p_int
    return Posterior(table.cases, table.rates, cost, p / total, p_int / total, assignment)


def _interval(rates: NDArray, weights: NDArray, level: float) -> tuple[float, float]:
    """Central ``level`` interval of a distribution on the rate grid (cell edges halfway)."""
    cdf = np.cumsum(weights) / weights.sum()
    lo = rates[int(np.searchsorted(cdf, 0.5 * (1.0 - level)))]
    hi = rates[min(int(np.searchsorted(cdf, 0.5 * (1.0 + level))), rates.size - 1)]
    return float(lo), float(hi)


def verdict(post: Posterior) -> Verdict:
    """Intact or not, the case set and the rate's interval (module docstring)."""
    p_low = post.damaged_below(INTACT_BELOW)
    damaged = post.probability.sum()
    if p_low >= 0.5 or damaged <= 0.0:
        return Verdict(True, p_low, ())
    by_case = post.probability.sum(axis=1) / damaged
    order = np.argsort(-by_case)
    n = int(np.searchsorted(np.cumsum(by_case[order]), CASE_MASS) + 1)
    chosen = order[:n]
    rate_w = post.probability[chosen].sum(axis=0)
    rate_w[0] = 0.0
    _ci, ri = np.unravel_index(int(np.argmax(post.probability)), post.probability.shape)
    return Verdict(
        intact=False,
        p_intact=p_low,
        cases=tuple(sorted(int(post.cases[i]) for i in chosen)),
        case_probability={int(post.cases[i]): float(by_case[i]) for i in order},
        rate_map=float(post.rates[ri]),
        rate_interval=_interval(post.rates, rate_w, RATE_INTERVAL),
    )
