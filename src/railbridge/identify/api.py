"""``railbridge identify``: from a measurement file to a verdict on the bearings.

The steps (docs/identify.md): read the measurement (:mod:`.measurement`); identify the modes
of its free decay after the train's exit by ERA (:mod:`.oma`); build the hypotheses' modal
table of the identification scenario's bridge at the measured train speed (:mod:`.forward`,
:mod:`.table`); the posterior over case and rate and its verdict (:mod:`.inverse`); the
identifiability map of the measured channels (:mod:`.design`), which says what the missing
channels cost.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from railbridge.identify.design import Identifiability, identifiability, separating_channels
from railbridge.identify.forward import modal_basis, scenario_with_damage
from railbridge.identify.inverse import SHAPE_SHARE, Posterior, Verdict, posterior, verdict
from railbridge.identify.measurement import Measurement
from railbridge.identify.oma import IdentifiedMode, free_decay_modes
from railbridge.identify.pairs import PairTable, PairVerdict, pair_shapes, pair_table, pair_verdict
from railbridge.identify.quasistatic import (
    QuasiStaticEvidence,
    estimate_noise_sd,
    measurement_passage,
    quasi_static_evidence,
)
from railbridge.identify.table import F_MAX_HZ, Channel, ModalTable, channel_shapes, modal_table
from railbridge.params.scenario import Scenario
from railbridge.solver.setup import refuse_several_trains

__all__ = [
    "F_MIN_HZ",
    "MIN_MODAL_SNR",
    "Identification",
    "channel_weights",
    "hypothesis_table",
    "identify",
    "modal_channels",
]

#: Lowest frequency of the modal analysis (below the lowest family, 3.9 Hz, by a wide margin).
F_MIN_HZ = 1.0
#: Least free-decay RMS over noise of a channel in the modal analysis.
MIN_MODAL_SNR = 3.0


@dataclass(frozen=True)
class Identification:
    """Everything an identification found, for the text, the report and the tests."""

    measurement: Measurement
    scenario: Scenario
    modes: tuple[IdentifiedMode, ...]
    table: ModalTable
    shapes: NDArray  # predicted channel signals (case, rate, family, channel)
    posterior: Posterior
    verdict: Verdict
    design: Identifiability | None
    noise_ratio: float
    separating: tuple[Channel, ...] = ()  # channels that would split the verdict's case set
    pairs: PairVerdict | None = None  # with pairs=True: one damage against two
    quasi_static: QuasiStaticEvidence | None = None  # the weight's response, if measured
    modal_channels: tuple[Channel, ...] = ()  # the channels of the modal analysis

    def best(self) -> tuple[int, int]:
        """(case, rate) index of the verdict's hypothesis: (0, 0) when intact or without
        evidence, else the most probable one."""
        if self.verdict.intact or self.verdict.no_evidence is not None:
            return 0, 0
        prob = self.posterior.probability
        ci, ri = np.unravel_index(int(np.argmax(prob)), prob.shape)
        return int(ci), int(ri)

    def matched_families(self) -> tuple[str | None, ...]:
        """Family of each measured mode at the most probable hypothesis (None: spurious)."""
        ci, ri = self.best()
        fam = self.posterior.assignment[ci, ri]
        return tuple(self.table.families[j] if j >= 0 else None for j in fam)


def hypothesis_table(scenario: Scenario, speed_km_per_h: float | None) -> ModalTable:
    """The modal table of ``scenario``'s intact bridge with the train at the given speed
    (≈ 13 s; kept for the process, keyed by the resolved scenario)."""
    base = scenario_with_damage(scenario, (), speed_km_per_h=speed_km_per_h)
    return _table_of(base.model_dump_json())


@lru_cache(maxsize=4)
def _table_of(scenario_json: str) -> ModalTable:
    return modal_table(modal_basis(Scenario.model_validate_json(scenario_json)))


def channel_weights(measurement: Measurement, free: NDArray) -> NDArray:
    """1 / noise of each channel where given, else 1 / RMS of its free decay."""
    rms = np.sqrt(np.mean((free - free.mean(axis=1, keepdims=True)) ** 2, axis=1))
    level = np.where(np.isfinite(measurement.noise_sd), measurement.noise_sd, rms)
    return 1.0 / np.where(level > 0.0, level, 1.0)


def modal_channels(measurement: Measurement) -> Measurement:
    """The channels of the modal analysis: the accelerations and forces whose free decay
    stands above their noise (RMS ≥ :data:`MIN_MODAL_SNR` × the noise, as given or
    estimated from second differences); displacement channels only where there is none of
    those. A displacement transducer is sized for the train's weight: its free decay is weak
    at the higher modes (∝ a/ω²), it carries the quasi-static features, and in the blind
    test the four z bearing deformations in the modal analysis cost the y damage its
    detection (docs/identify.md)."""
    _, free = measurement.free_decay()
    rms = np.sqrt(np.mean((free - free.mean(axis=1, keepdims=True)) ** 2, axis=1))
    noise = np.where(
        np.isfinite(measurement.noise_sd), measurement.noise_sd, estimate_noise_sd(free)
    )
    above = rms >= MIN_MODAL_SNR * noise
    dynamic = np.array([ch.kind != "displacement" for ch in measurement.channels])
    keep = above & dynamic if np.any(above & dynamic) else above
    if not np.any(keep):
        keep = rms >= np.max(rms)  # the best of them rather than none
    labels = tuple(ch.label for ch, k in zip(measurement.channels, keep, strict=True) if k)
    return measurement.select(labels)


def _noise_ratio(measurement: Measurement, free: NDArray) -> float:
    """Noise over the free decay's RMS (the map's ν); 5 % where no noise is given."""
    if not np.any(np.isfinite(measurement.noise_sd)):
        return 0.05
    rms = np.sqrt(np.mean(free**2, axis=1))
    ratio = measurement.noise_sd / np.where(rms > 0, rms, 1.0)
    return float(np.nanmax(ratio))


def identify(
    measurement: Measurement,
    scenario: Scenario,
    *,
    table: ModalTable | None = None,
    pairs: bool = False,
    quasi_static: bool = True,
    pairs_table: PairTable | None = None,
) -> Identification:
    """Identify the bearing damage of ``scenario``'s bridge from ``measurement``; with
    ``pairs``, weigh two damaged bearings against one (:mod:`.pairs`, ≈ 1 min more);
    ``quasi_static`` False leaves out the displacement and force channels' response to the
    train's weight (:mod:`.quasistatic`; the modal features alone); ``pairs_table``: a
    pair table already built from ``table`` (default: built once per process)."""
    refuse_several_trains(scenario, "railbridge identify")
    modal = modal_channels(measurement)
    t, y = modal.free_decay()
    weights = channel_weights(modal, y)
    tab = table or hypothesis_table(scenario, measurement.speed_km_per_h)
    modes = free_decay_modes(
        t,
        y,
        f_min_Hz=F_MIN_HZ,
        f_max_Hz=F_MAX_HZ,
        max_modes=len(tab.families) + 2,
        channel_scale=1.0 / weights,
    )
    shapes = channel_shapes(tab, modal.channels)
    qs = quasi_static_evidence(measurement, tab) if quasi_static else None
    used = qs if qs is not None and qs.used else None  # evidence the posterior takes
    extra = None if used is None else used.cost
    post = posterior(tab, modes, shapes, weights=weights, extra_cost=extra)
    nu = _noise_ratio(modal, y)
    result = Identification(
        measurement,
        scenario,
        tuple(modes),
        tab,
        shapes,
        post,
        verdict(post),
        None,
        nu,
        quasi_static=qs,
        modal_channels=modal.channels,
    )
    # the map of what this measurement showed: the families its modes were matched to
    matched = result.matched_families()
    if result.verdict.intact and not any(matched) and (modes or used is None):
        # "intact" with no mode matched at the intact bridge: either nothing was extracted
        # (no mode, no weight's response: the posterior is the prior) or the free decay's
        # modes fit no family of the bridge (a wrong scale, unit or bridge) - no finding
        why = _why_no_evidence(t, len(modes), qs, quasi_static)
        result = replace(result, verdict=Verdict.without_evidence(why))
        matched = result.matched_families()
    shown = tuple(f for f in matched if f is not None)
    strong = tuple(
        f for f, m in zip(matched, modes, strict=True) if f and m.energy_share >= SHAPE_SHARE
    )
    design = identifiability(
        tab,
        shapes,
        weights=weights,
        noise_ratio=nu,
        families=shown,
        shape_families=strong,
        quasi_static=None if used is None else used.as_map(),
    )
    v = result.verdict
    if v.no_evidence is not None:
        return replace(result, design=design)
    split = ()
    if len(v.cases) > 1:
        passage = measurement_passage(measurement, tab.basis.scenario)
        split = tuple(
            separating_channels(tab, measurement.channels, v.cases, v.rate_map, passage=passage)
        )
    two = None
    if pairs and not v.intact:
        pt = pairs_table or _pairs_of(tab)
        extra = None if used is None else used.costs_for(pt.spring_stiffness, (1, 2))[0]
        two = pair_verdict(
            post,
            pt,
            modes,
            pair_shapes(pt, modal.channels),
            weights=weights,
            extra_cost=extra,
        )
    return replace(result, design=design, separating=split, pairs=two)


def _why_no_evidence(t: NDArray, n_modes: int, qs: QuasiStaticEvidence | None, asked: bool) -> str:
    """One sentence on what could not be extracted (no matched mode, no quasi-static)."""
    span = f"the free decay ({t[0]:.3f}-{t[-1]:.3f} s)"
    modal = (
        f"no stable mode in {span}"
        if n_modes == 0
        else f"none of the {n_modes} stable modes of {span} matches a mode family of the bridge"
    )
    if not asked:
        return f"{modal}, and the quasi-static features were not asked for (--modal-only)"
    if n_modes:
        return f"{modal} (check the channels' scale and units, and the bridge's scenario)"
    if qs is None:
        return f"{modal}, and no displacement or force channel covers the passage"
    return f"{modal}, and the quasi-static features were dropped ({qs.rejected})"


_PAIRS: dict[int, tuple[ModalTable, PairTable]] = {}


def _pairs_of(table: ModalTable) -> PairTable:
    """The pair table of ``table``, kept for the process (one table at a time; keyed by
    identity: a table holds arrays and sparse matrices, which do not hash)."""
    hit = _PAIRS.get(id(table))
    if hit is None or hit[0] is not table:
        _PAIRS.clear()
        hit = (table, pair_table(table))
        _PAIRS[id(table)] = hit
    return hit[1]


def design_channels(names: list[str]) -> tuple[Channel, ...]:
    """Channels from ``variable[index]`` strings (``bearing_force[span1.fixed.x]``)."""
    out = []
    for name in names:
        var, _, rest = name.partition("[")
        index = rest.rstrip("]") or "1"
        out.append(Channel(var, int(index) if index.isdigit() else index))
    return tuple(out)
