r"""Identifiability map: which damage cases a sensor set can tell apart, at which rate.

For a true hypothesis a = (case, rate) the families a channel set *sees* are those whose
predicted signal at some channel is at least :data:`VISIBLE` of the largest family signal
at that channel (unit-norm shapes in the M-orthonormal basis: equal modal energy) and, as
a passage leaves them in the free decay, below :data:`SEEN_F_MAX_HZ`; their shapes count
when they are damped at most :data:`SHAPED_ZETA_MAX` (a measurement's map uses the families
its modes were matched to instead). Another
hypothesis h is told apart from a when the separation of the seen families' features

.. math:: d^2(a, h) = \sum_j \Big(\frac{f_{aj} - f_{hj}}{σ_{f,j}}\Big)^2
        + \Big(\frac{ζ_{aj} - ζ_{hj}}{σ_{ζ,j}}\Big)^2
        + \Big(\frac{1 - \mathrm{MAC}(φ_{aj}, φ_{hj})}{σ_\mathrm{MAC}}\Big)^2

exceeds :data:`SEPARATION` (3 σ) for *every* rate of h's case: no rate of that case explains
the data. The MAC of a family runs over the channels where a's signal of it is at least
:data:`VISIBLE` of the channel's largest (a smaller component is noise in ERA), and needs
two of them. The quasi-static channels add the χ² of their amplitudes
(:class:`railbridge.identify.quasistatic.QuasiStaticMap`). The variances are the inverse
step's floor (:class:`railbridge.identify.inverse.Uncertainty`) plus an identification error
that grows with the noise-to-signal ratio ν and the damping (a heavily damped mode decays
into the noise sooner): sd_f/f = νζ/2, sd_ζ = νζ — a rule of thumb that bounds what ERA gave
on the synthetic decays of ``tests/validation/identify/test_identify_oma.py`` (5 % noise:
0.2 % and 0.001 for ζ = 0.11).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.identify.inverse import Uncertainty
from railbridge.identify.quasistatic import (
    QuasiStaticMap,
    RecordedPassage,
    design_map,
    quasi_static_channels,
    quasi_static_model,
)
from railbridge.identify.table import Channel, ModalTable, channel_shapes

__all__ = [
    "DESIGN_RATES",
    "SEPARATION",
    "VISIBLE",
    "Identifiability",
    "equal_noise_weights",
    "identifiability",
    "sensor_map",
    "separating_channels",
]

#: A family is seen by a channel at this share of the channel's largest family signal.
VISIBLE = 0.1
#: What a passage leaves in the free decay, for a map made without a measurement: families
#: up to this frequency count …
SEEN_F_MAX_HZ = 12.0
#: … and their shapes count if they are damped at most this much. In the coupled free decay
#: of ``tests/data/identify/case3_rate80.nc`` (1 car, 350 km/h) ERA finds the longitudinal,
#: lateral and vertical modes (5-75 % of the energy) and lateral 2 / torsion 1 (9.3-9.8 Hz,
#: ζ ≈ 18 %, 0.1-0.3 %), nothing above 10 Hz.
SHAPED_ZETA_MAX = 0.12
#: d² above which two hypotheses are told apart (3 σ).
SEPARATION = 9.0
#: True rates of the map.
DESIGN_RATES = (0.2, 0.4, 0.6, 0.8)


@dataclass(frozen=True)
class Identifiability:
    """The map over true (case, rate): whether the damage is told from the intact bridge,
    which cases it is confused with, and the families the channels see."""

    cases: tuple[int, ...]
    rates: tuple[float, ...]
    detected: NDArray  # (case, rate) bool: d²(a, intact) > SEPARATION
    confused: tuple[tuple[tuple[int, ...], ...], ...]  # [case][rate] other cases not told apart
    seen: tuple[str, ...]  # families seen at the intact bridge
    noise_ratio: float

    def identifiable(self, case: int, rate: float) -> bool:
        ci, ri = self.cases.index(case), self.rates.index(rate)
        return bool(self.detected[ci, ri]) and not self.confused[ci][ri]


def equal_noise_weights(shapes: NDArray) -> NDArray:
    """Channel weights for a map made before any measurement: 1 / each channel's largest
    intact family signal, i.e. the same signal-to-noise ratio on every channel."""
    return 1.0 / np.max(np.abs(shapes[0, 0]), axis=0)


def _seen(shapes: NDArray) -> NDArray:
    """Families (rows of ``shapes`` (family, channel)) seen by some channel."""
    mag = np.abs(shapes)
    top = np.max(mag, axis=0, keepdims=True)
    return np.any(mag >= VISIBLE * np.where(top > 0.0, top, 1.0), axis=1)


def _sigmas(f: NDArray, zeta: NDArray, unc: Uncertainty, nu: float) -> tuple[NDArray, NDArray]:
    sf = f * np.hypot(unc.frequency_rel, 0.5 * nu * zeta)
    sz = np.hypot(unc.damping_rel * zeta + unc.damping_abs, nu * zeta)
    return sf, sz


def _d2(
    table: ModalTable, shapes: NDArray, a: tuple[int, int], seen: NDArray, shaped: NDArray, unc, nu
) -> NDArray:
    """d²(a, h) for every hypothesis h (case, rate) of the table; the shape term over the
    families ``shaped``."""
    ci, ri = a
    f, z = table.frequency_Hz, table.damping_ratio
    fa, za = f[ci, ri, seen], z[ci, ri, seen]
    sf, sz = _sigmas(fa, za, unc, nu)
    d2 = np.sum(((f[..., seen] - fa) / sf) ** 2 + ((z[..., seen] - za) / sz) ** 2, axis=-1)
    shaped = seen & shaped
    if shapes.shape[-1] > 1 and np.any(shaped):
        pa = shapes[ci, ri][shaped]  # (fam, ch)
        # a family's shape counts at the channels that see it (VISIBLE of the channel's
        # largest family): a component below that is the noise's, not the mode's, in ERA
        top = np.max(np.abs(shapes[ci, ri]), axis=0)
        at = np.abs(pa) >= VISIBLE * np.where(top > 0.0, top, 1.0)
        pa = np.where(at, pa, 0.0)
        ph = np.where(at, shapes[..., shaped, :], 0.0)
        num = np.abs(np.einsum("fk,crfk->crf", pa.conj(), ph)) ** 2
        den = np.sum(np.abs(pa) ** 2, -1) * np.sum(np.abs(ph) ** 2, -1)
        mac = np.where(den > 0, num / np.where(den > 0, den, 1.0), 1.0)
        mac = np.where(np.sum(at, axis=-1) >= 2, mac, 1.0)  # one channel: no shape
        d2 += np.sum(((1.0 - mac) / unc.mac_sd) ** 2, axis=-1)
    return d2


def identifiability(
    table: ModalTable,
    shapes: NDArray,
    *,
    weights: NDArray | None = None,
    noise_ratio: float = 0.05,
    rates: tuple[float, ...] = DESIGN_RATES,
    uncertainty: Uncertainty | None = None,
    families: tuple[str, ...] | None = None,
    shape_families: tuple[str, ...] | None = None,
    quasi_static: QuasiStaticMap | None = None,
) -> Identifiability:
    """The map for the channels whose predicted signals are ``shapes`` (case, rate, family,
    channel) (:func:`railbridge.identify.table.channel_shapes`), weighed by ``weights``
    (1/noise of each channel), at the noise-to-signal ratio ``noise_ratio``.

    ``families``: the families a measurement has shown (those its modes were matched to);
    default: the families the channels see by :data:`VISIBLE` up to :data:`SEEN_F_MAX_HZ`.
    ``shape_families``: those whose shapes count (the inverse step's rule,
    :data:`railbridge.identify.inverse.SHAPE_SHARE`); default: the seen ones damped at most
    :data:`SHAPED_ZETA_MAX`. ``quasi_static``: the displacement and force channels'
    response to the train's weight (:class:`railbridge.identify.quasistatic.QuasiStaticMap`),
    whose χ² adds to d²."""
    unc = uncertainty or Uncertainty()
    w = np.ones(shapes.shape[-1]) if weights is None else np.asarray(weights, float)
    s = shapes * w
    given = None if families is None else np.isin(table.families, families)
    intact_f, intact_z = table.frequency_Hz[0, 0], table.damping_ratio[0, 0]
    low = intact_f <= SEEN_F_MAX_HZ
    shaped = (
        low & (intact_z <= SHAPED_ZETA_MAX)
        if shape_families is None
        else np.isin(table.families, shape_families)
    )
    detected = np.zeros((len(table.cases), len(rates)), bool)
    confused = []
    for ci, _case in enumerate(table.cases):
        row = []
        for k, rate in enumerate(rates):
            ri = int(np.argmin(np.abs(table.rates - rate)))
            seen = _seen(s[ci, ri]) & low if given is None else given
            d2 = _d2(table, s, (ci, ri), seen, shaped, unc, noise_ratio)
            if quasi_static is not None:
                d2 = d2 + quasi_static.d2((ci, ri))
            detected[ci, k] = d2[ci, 0] > SEPARATION
            others = [
                table.cases[cj]
                for cj in range(len(table.cases))
                if cj != ci and np.min(d2[cj, 1:]) <= SEPARATION
            ]
            row.append(tuple(others))
        confused.append(tuple(row))
    seen0 = _seen(s[0, 0]) & low if given is None else given
    return Identifiability(
        cases=table.cases,
        rates=tuple(rates),
        detected=detected,
        confused=tuple(confused),
        seen=tuple(n for n, v in zip(table.families, seen0, strict=True) if v),
        noise_ratio=float(noise_ratio),
    )


def _quasi_static_map(
    table: ModalTable,
    channels: tuple[Channel, ...],
    passage: RecordedPassage | None,
    noise_ratio: float,
) -> tuple[QuasiStaticMap | None, list[int]]:
    """The quasi-static part of a map made before any measurement (None without a passage or
    a displacement or force channel) and the channels it covers."""
    rows = [int(i) for i in quasi_static_channels(channels)] if passage is not None else []
    if not rows:
        return None, rows
    model = quasi_static_model(table.basis, tuple(channels[i] for i in rows))
    return design_map(model, passage, table.spring_stiffness, noise_ratio), rows


def sensor_map(
    table: ModalTable,
    channels: tuple[Channel, ...],
    *,
    noise_ratio: float = 0.05,
    passage: RecordedPassage | None = None,
) -> Identifiability:
    """The map of a sensor set before any measurement: the modal part with the same
    signal-to-noise ratio on every channel (:func:`equal_noise_weights`), and with the
    train's ``passage`` the quasi-static part of its displacement and force channels."""
    shapes = channel_shapes(table, channels)
    qmap, _ = _quasi_static_map(table, channels, passage, noise_ratio)
    return identifiability(
        table,
        shapes,
        weights=equal_noise_weights(shapes),
        noise_ratio=noise_ratio,
        quasi_static=qmap,
    )


def separating_channels(
    table: ModalTable,
    channels: tuple[Channel, ...],
    cases: tuple[int, ...],
    rate: float,
    *,
    noise_ratio: float = 0.05,
    passage: RecordedPassage | None = None,
) -> list[Channel]:
    """Channels not in ``channels`` whose addition tells every pair of ``cases`` apart at
    ``rate`` (equal signal-to-noise on every channel; the map's default families): what a
    missing channel costs when a verdict is a set of cases. With the train's ``passage``
    the displacement and force channels count their quasi-static response too."""
    structure = table.basis.structure
    spans = range(1, structure.midspan_vertical_dof.size + 1)
    midspan = ("acceleration", "displacement") if passage is not None else ("acceleration",)
    candidates = [
        Channel(f"bridge_midspan_{d}_{kind}", s)
        for kind in midspan
        for d in ("vertical", "lateral")
        for s in spans
    ] + [
        Channel(v, label)
        for v in ("bearing_force", "bearing_deformation")
        for label in structure.bearing_labels
    ]
    have = {ch.label for ch in channels}
    k = int(np.argmin(np.abs(np.asarray(DESIGN_RATES) - rate)))
    everything = (*channels, *(c for c in candidates if c.label not in have))
    # one quasi-static map of every channel: a channel's part does not depend on the others
    full, qs_rows = _quasi_static_map(table, everything, passage, noise_ratio)
    out = []
    for j, cand in enumerate(everything[len(channels) :], start=len(channels)):
        trial = (*channels, cand)
        shapes = channel_shapes(table, trial)
        rows = [qs_rows.index(i) for i in (*range(len(channels)), j) if i in qs_rows]
        m = identifiability(
            table,
            shapes,
            weights=equal_noise_weights(shapes),
            noise_ratio=noise_ratio,
            quasi_static=full.subset(rows) if rows else None,
        )
        if all(not set(m.confused[table.cases.index(c)][k]) & set(cases) for c in cases):
            out.append(cand)
    return out
