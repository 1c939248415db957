r"""Quasi-static features: the bridge's response to the train's *weight*, low-passed.

While the train is on the bridge, each displacement or force channel carries the static
response to the axle loads, plus the dynamic response and the irregularity's wheel-force
variations. Low-passed well below the lowest structural mode
(:data:`railbridge.identify.influence.LOWPASS_HZ`), what is left is mostly the weight's
signal, predicted for every damage by :mod:`railbridge.identify.influence`.

**Features.** The amplitude of each channel against the intact prediction g_c (both
low-passed the same way, over the passage window W),

.. math:: a_c = \frac{\langle \tilde y_c, g_c\rangle_W}{\langle g_c, g_c\rangle_W},
          \qquad p_c(h) = \frac{\langle \hat y_c(h), g_c\rangle_W}{\langle g_c, g_c\rangle_W},

is 1 on the intact bridge and, for the deformation of a bearing whose vertical stiffness is
cut to (1 − r), about 1/(1 − r). The train's weight is known only roughly, so one common
scale s (prior N(1, :attr:`QuasiStaticUncertainty.scale_sd`²)) multiplies every prediction
and is profiled out. With σ_c² = σ_{noise,c}² + (ε_c p_c)², the cost of a hypothesis is

.. math:: J(h) = \min_s \tfrac12\Big[\sum_c \frac{(a_c - s\,p_c(h))^2}{σ_c^2}
          + \frac{(s-1)^2}{σ_s^2}\Big] + \tfrac12 \sum_c \ln σ_c^2 .

σ_noise of a_c is the white sensor noise projected on g_c (σ_n² |L g_c|² / |g_c|⁴, L the
zero-phase filter). ε_c, the relative model error of the static prediction against coupled
runs over track samples (the dynamic part that passes the filter, and the irregularity's
wheel forces), is :attr:`QuasiStaticUncertainty.model_rel`, measured by
``docs/identify/quasi_static_spread.py``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import NDArray

from railbridge.identify.influence import (
    LOWPASS_HZ,
    QuasiStaticModel,
    RecordedPassage,
    bearing_terms,
    components,
    force_factor,
    force_stiffness,
    passage_of,
    quasi_static_model,
    signals,
)
from railbridge.identify.measurement import Measurement
from railbridge.identify.table import Channel, ModalTable, rate_grid_sd
from railbridge.indices.filters import lowpass
from railbridge.params.scenario import Scenario

__all__ = [
    "LOWPASS_HZ",
    "QuasiStaticEvidence",
    "QuasiStaticFeatures",
    "QuasiStaticMap",
    "QuasiStaticModel",
    "QuasiStaticUncertainty",
    "RecordedPassage",
    "design_features",
    "design_map",
    "measured_features",
    "measurement_passage",
    "passage_of",
    "predicted_amplitudes",
    "quasi_static_channels",
    "quasi_static_costs",
    "quasi_static_evidence",
    "quasi_static_model",
    "signals",
    "waveform_misfit",
]

#: Largest median over the channels of the waveform misfit (:func:`waveform_misfit`, at the
#: least-cost hypothesis) of a passage whose quasi-static features are used: a wrong train
#: or timing misfits every channel (calibration in docs/identify.md).
MAX_WAVEFORM_MISFIT = 0.075
#: Kinds of channel whose low-passed signal carries the weight (an acceleration carries
#: only its second derivative, below the noise).
QUASI_STATIC_KINDS = ("displacement", "force")


@dataclass(frozen=True)
class QuasiStaticUncertainty:
    """What the static prediction does not know.

    ``model_rel`` ε: relative error of a channel's amplitude a_c about p_c over track
    samples (coupled runs, ``docs/identify/quasi_static_spread.py``, one and eight cars at
    350 km/h: RMS 0.3-1.2 % on the mid-span and the loaded bearings, at most 2.4 %); twice
    the largest RMS. ``light_model_rel``: the same for a bearing that carries less than
    ``light_share`` of the most loaded bearing's deformation in its direction (the far-side
    bearings of an eccentric track carry 1/15: their reaction is the small difference the
    left-right wheel load variations of the irregularity move most, RMS 2.3-6.3 %, up to
    15 % next to a damaged bearing); twice the largest RMS. ``scale_sd`` σ_s: how well the
    train's weight is known (a passenger train's load varies by ±10 %).
    """

    model_rel: float = 0.025
    light_model_rel: float = 0.12
    light_share: float = 0.2
    scale_sd: float = 0.1

    def channel_rel(self, model: QuasiStaticModel) -> NDArray:
        """ε of each of ``model``'s channels (n_ch,)."""
        amp = np.max(np.abs(model.bearing_lines), axis=0)  # (n_s,)
        out = np.full(len(model.channels), self.model_rel)
        for i, s in enumerate(model.spring):
            if s < 0:
                continue
            same = [
                j
                for j, lab in enumerate(model.spring_labels)
                if lab[-1] == model.spring_labels[s][-1]
            ]
            if amp[s] < self.light_share * np.max(amp[same]):
                out[i] = self.light_model_rel
        return out


def quasi_static_channels(channels: tuple[Channel, ...]) -> NDArray:
    """Indices of the channels that carry the weight (displacement and force kinds)."""
    return np.flatnonzero([ch.kind in QUASI_STATIC_KINDS for ch in channels])


@dataclass(frozen=True)
class QuasiStaticFeatures:
    """Measured amplitudes a_c (n_ch,) and their noise sd; over the passage window
    (``time_s``): ``template`` (n_ch, n_w) the intact predictions g_c in the channels' units,
    ``measured`` the low-passed measured signals; ``p1``, ``p2`` (n_s, n_ch) the projections
    on the templates (displacement units, divided by |g_c|²) of the bearing terms
    −YS_s + D²YT_s and D²YS_s (:func:`predicted_amplitudes`)."""

    amplitude: NDArray
    noise_sd: NDArray
    template: NDArray
    measured: NDArray
    time_s: NDArray
    p1: NDArray
    p2: NDArray


def estimate_noise_sd(y: NDArray) -> NDArray:
    """White-noise sd of each row from its second differences (a smooth signal's are
    negligible at the output rate): MAD / 0.6745 / √6."""
    d2 = np.diff(y, n=2, axis=-1)
    mad = np.median(np.abs(d2 - np.median(d2, axis=-1, keepdims=True)), axis=-1)
    return mad / 0.6745 / np.sqrt(6.0)


def measured_features(
    model: QuasiStaticModel,
    passage: RecordedPassage,
    time_s: NDArray,
    data: NDArray,
    noise_sd: NDArray,
    *,
    prefiltered: bool = False,
) -> QuasiStaticFeatures:
    """Amplitudes of the measured channels (rows of ``data`` in the model's channel order)
    against the intact prediction (module docstring). ``noise_sd`` NaN: estimated.
    ``prefiltered``: ``data`` is already low-passed (a prediction of :func:`signals`)."""
    time_s = np.asarray(time_s, float)
    comp = components(model, passage, time_s)
    dt = float(np.median(np.diff(time_s)))
    w = passage.window(time_s)
    if not np.any(w):
        raise ValueError("the record does not cover the train's passage")
    before = time_s < time_s[w][0]
    raw = np.asarray(data, float)
    if np.count_nonzero(before) >= 10:  # a sensor's zero: its reading before the train
        raw = raw - raw[:, before].mean(axis=1, keepdims=True)
    meas = (raw if prefiltered else lowpass(raw, dt, LOWPASS_HZ))[:, w]
    gd = comp.base[:, w]
    gg = np.sum(gd * gd, axis=1)
    gg = np.where(gg > 0.0, gg, 1.0)
    scale = force_stiffness(model)
    sd = np.where(np.isfinite(noise_sd), noise_sd, estimate_noise_sd(raw))
    # var of ⟨L n, g⟩/|g|²: σ_n² |Lᵀ g|²/|g|⁴, Lᵀ ≈ L for the zero-phase filter
    full = np.zeros_like(comp.base)
    full[:, w] = gd
    lg = lowpass(full, dt, LOWPASS_HZ)
    return QuasiStaticFeatures(
        amplitude=np.sum(meas * gd, axis=1) / (gg * scale),
        noise_sd=sd * np.sqrt(np.sum(lg * lg, axis=1)) / (gg * scale),
        template=gd * scale[:, None],
        measured=meas,
        time_s=time_s[w],
        p1=(comp.term1[:, w] @ gd.T) / gg[None, :],
        p2=(comp.term2[:, w] @ gd.T) / gg[None, :],
    )


def predicted_amplitudes(
    model: QuasiStaticModel, features: QuasiStaticFeatures, k: NDArray
) -> NDArray:
    """p_c(h) (…, n_ch) of hypotheses with bearing spring stiffness ``k`` (…, n_s).

    ŷ_c = g_c + Σ_s (−YS_s + D²YT_s) B₁,sc + Σ_s D²YS_s E_sc (module docstring), so
    p_c = 1 + Σ_s P1_sc B₁,sc + Σ_s P2_sc E_sc, times k_s(h)/k_s⁰ for a force channel."""
    k = np.asarray(k, float)
    b1, e = bearing_terms(model, k)
    p = 1.0 + np.sum(features.p1 * b1, axis=-2) + np.sum(features.p2 * e, axis=-2)
    return p * force_factor(model, k)


def _profiled_chi2(
    a: NDArray, p: NDArray, var: NDArray, scale_sd: float
) -> tuple[NDArray, NDArray]:
    """min over s of Σ_c (a_c − s p_c)²/σ_c² + (s − 1)²/σ_s², and the s (…): the train's
    weight profiled out (module docstring)."""
    ws = 1.0 / scale_sd**2
    s = (np.sum(a * p / var, -1) + ws) / (np.sum(p * p / var, -1) + ws)
    r = a - s[..., None] * p
    return np.sum(r * r / var, -1) + ws * (s - 1.0) ** 2, s


def quasi_static_costs(
    features: QuasiStaticFeatures,
    predicted: NDArray,
    unc: QuasiStaticUncertainty | None = None,
    *,
    model_sd: NDArray | None = None,
    model_rel: NDArray | None = None,
) -> tuple[NDArray, NDArray]:
    """Cost J(h) (…) with the train's scale profiled out, and the scale s (…);
    ``model_sd`` (…, n_ch) adds the predictions' own error (a grid's); ``model_rel``
    (n_ch,) the channels' ε (default: ``unc.model_rel`` for every channel)."""
    unc = unc or QuasiStaticUncertainty()
    a = features.amplitude
    eps = unc.model_rel if model_rel is None else model_rel
    var = features.noise_sd**2 + (eps * predicted) ** 2
    if model_sd is not None:
        var = var + model_sd**2
    chi2, s = _profiled_chi2(a, predicted, var, unc.scale_sd)
    return 0.5 * chi2 + 0.5 * np.sum(np.log(var), -1), s


def waveform_misfit(features: QuasiStaticFeatures, fitted: NDArray) -> NDArray:
    """RMS of the measured low-passed signal minus the ``fitted`` one (n_ch, n_w), over the
    larger RMS of the fit and of the intact template, per channel: whether the assumed
    passage explains the record's waveform at all (not only its projection on the
    template)."""
    g, r = features.template, features.measured - fitted
    ref = np.maximum(np.mean(g * g, axis=1), np.mean(fitted * fitted, axis=1))
    return np.sqrt(np.mean(r * r, axis=1) / np.maximum(ref, 1e-300))


@dataclass(frozen=True)
class QuasiStaticEvidence:
    """What the quasi-static channels of a measurement say of every hypothesis."""

    channels: tuple[Channel, ...]
    index: NDArray  # the channels' rows in the measurement
    passage: RecordedPassage
    features: QuasiStaticFeatures
    model: QuasiStaticModel
    uncertainty: QuasiStaticUncertainty
    predicted: NDArray  # p (case, rate, n_qs)
    model_rel: NDArray  # ε of each channel
    cost: NDArray  # (case, rate)
    scale: NDArray  # s (case, rate)
    misfit: NDArray  # waveform misfit at the least-cost hypothesis (n_qs,)
    rejected: str | None = None  # why the features are not used (None: they are)

    @property
    def used(self) -> bool:
        return self.rejected is None

    def fitted(self, hypothesis: tuple[int, int]) -> NDArray:
        """s p (n_qs,) of one (case, rate) hypothesis: its amplitudes with its weight."""
        return self.scale[hypothesis] * self.predicted[hypothesis]

    def costs_for(self, k: NDArray, rate_axes: tuple[int, ...]) -> tuple[NDArray, NDArray]:
        """Cost and p of other hypotheses: spring stiffness ``k`` (…, n_s) on a grid whose
        rate axes are ``rate_axes`` (the pairs' (pair, ra, rb): (1, 2))."""
        p = predicted_amplitudes(self.model, self.features, k)
        cost, _ = quasi_static_costs(
            self.features,
            p,
            self.uncertainty,
            model_sd=rate_grid_sd(p, rate_axes),
            model_rel=self.model_rel,
        )
        return cost, p

    def as_map(self) -> QuasiStaticMap:
        """The identifiability map's quasi-static part with this measurement's noise."""
        return QuasiStaticMap(self.features, self.predicted, self.uncertainty, self.model_rel)


def measurement_passage(measurement: Measurement, scenario: Scenario) -> RecordedPassage:
    """The passage a measurement records: ``scenario``'s train with the measured car count
    and speed, timed by the measured exit."""
    return passage_of(
        scenario, measurement.exit_time_s, measurement.speed_km_per_h, measurement.n_cars
    )


def quasi_static_evidence(
    measurement: Measurement,
    table: ModalTable,
    unc: QuasiStaticUncertainty | None = None,
) -> QuasiStaticEvidence | None:
    """The quasi-static cost of the table's hypotheses, or None when the measurement has
    no displacement or force channel, or does not cover the train's time on the bridge. A
    record whose waveform the assumed passage does not explain is returned ``rejected``."""
    idx = quasi_static_channels(measurement.channels)
    if idx.size == 0:
        return None
    channels = tuple(measurement.channels[i] for i in idx)
    passage = measurement_passage(measurement, table.basis.scenario)
    t = measurement.time_s
    if not np.any(passage.window(t)):
        return None
    unc = unc or QuasiStaticUncertainty()
    model = quasi_static_model(table.basis, channels)
    feat = measured_features(model, passage, t, measurement.data[idx], measurement.noise_sd[idx])
    p = predicted_amplitudes(model, feat, table.spring_stiffness)
    eps = unc.channel_rel(model)
    cost, scale = quasi_static_costs(feat, p, unc, model_sd=rate_grid_sd(p, (1,)), model_rel=eps)
    best = np.unravel_index(int(np.argmin(cost)), cost.shape)
    fitted = scale[best] * signals(model, passage, t, table.spring_stiffness[best])
    misfit = waveform_misfit(feat, fitted[:, passage.window(t)])
    rejected = None
    if np.median(misfit) > MAX_WAVEFORM_MISFIT:  # not the train (or timing) assumed
        rejected = (
            f"the record's low-passed waveform does not follow the assumed passage (median "
            f"misfit {np.median(misfit):.2f} > {MAX_WAVEFORM_MISFIT:g}): check train_n_cars, "
            "train_speed_km_per_h and train_exit_time_s"
        )
    return QuasiStaticEvidence(
        channels, idx, passage, feat, model, unc, p, eps, cost, scale, misfit, rejected
    )


def design_features(
    model: QuasiStaticModel, passage: RecordedPassage, noise_ratio: float
) -> QuasiStaticFeatures:
    """The features an intact passage would give with sensor noise ``noise_ratio`` × each
    channel's RMS over the passage window (for a map made before any measurement)."""
    duration = passage.duration_s
    t = np.arange(0.0, duration + 3.0 / LOWPASS_HZ, 1e-3)
    shifted = replace(passage, exit_time_s=duration + 1.0 / LOWPASS_HZ)
    y = signals(model, shifted, t)
    w = shifted.window(t)
    rms = np.sqrt(np.mean(y[:, w] ** 2, axis=1))
    return measured_features(model, shifted, t, y, noise_ratio * rms, prefiltered=True)


@dataclass(frozen=True)
class QuasiStaticMap:
    """What the identifiability map needs of the quasi-static channels: the features'
    noise (``features.noise_sd``) and every hypothesis's predicted amplitudes p (case,
    rate, n_qs) on the modal table's grid."""

    features: QuasiStaticFeatures
    predicted: NDArray
    uncertainty: QuasiStaticUncertainty
    model_rel: NDArray  # ε of each channel

    def d2(self, a: tuple[int, int]) -> NDArray:
        """χ² (case, rate) of every hypothesis h against data p(a), the scale profiled out:
        min_s Σ_c (p_c(a) − s p_c(h))²/σ_c² + (s − 1)²/σ_s², σ_c² = σ_noise,c² + (ε p_c(a))²."""
        pa = self.predicted[a]
        var = self.features.noise_sd**2 + (self.model_rel * pa) ** 2
        return _profiled_chi2(pa, self.predicted, var, self.uncertainty.scale_sd)[0]

    def subset(self, index: list[int]) -> QuasiStaticMap:
        """The map of some of its channels: a channel's amplitudes, noise and ε do not depend
        on the others."""
        idx = np.asarray(index, dtype=np.int64)
        feat = self.features
        sub = replace(
            feat,
            amplitude=feat.amplitude[idx],
            noise_sd=feat.noise_sd[idx],
            template=feat.template[idx],
            measured=feat.measured[idx],
            p1=feat.p1[:, idx],
            p2=feat.p2[:, idx],
        )
        return QuasiStaticMap(sub, self.predicted[..., idx], self.uncertainty, self.model_rel[idx])


def design_map(
    model: QuasiStaticModel,
    passage: RecordedPassage,
    spring_stiffness_N_per_m: NDArray,
    noise_ratio: float,
    unc: QuasiStaticUncertainty | None = None,
) -> QuasiStaticMap:
    """The map's quasi-static part before any measurement: an intact passage with noise
    ``noise_ratio`` × each channel's RMS (:func:`design_features`)."""
    unc = unc or QuasiStaticUncertainty()
    feat = design_features(model, passage, noise_ratio)
    p = predicted_amplitudes(model, feat, spring_stiffness_N_per_m)
    return QuasiStaticMap(feat, p, unc, unc.channel_rel(model))
