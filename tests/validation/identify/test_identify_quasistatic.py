"""Quasi-static features of the identification (issue 17): the static response to the
train's weight against closed forms, a rebuilt damaged structure and a coupled run."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from railbridge.identify.forward import scenario_with_damage, spring_coefficients
from railbridge.identify.influence import structure_model
from railbridge.identify.measurement import read_measurement
from railbridge.identify.quasistatic import (
    QuasiStaticUncertainty,
    measured_features,
    passage_of,
    predicted_amplitudes,
    quasi_static_costs,
    quasi_static_model,
    signals,
    waveform_misfit,
)
from railbridge.identify.table import Channel
from railbridge.params import scenario_from_dict
from railbridge.structure.model import build_structure

BLIND = Path(__file__).resolve().parents[2] / "data" / "identify" / "blind"
Z_BEARINGS = ("span1.fixed.z", "span1.x_sliding.z", "span1.y_sliding.z", "span1.xy_sliding.z")
CHANNELS = (
    Channel("bridge_midspan_vertical_displacement", 1),
    Channel("bridge_midspan_lateral_displacement", 1),
    *(Channel("bearing_deformation", b) for b in Z_BEARINGS),
    Channel("bearing_deformation", "span1.fixed.x"),
    Channel("bearing_force", "span1.fixed.z"),
)


@pytest.fixture(scope="module")
def one_car():
    return scenario_from_dict({"train": {"n_cars": 1}})


@pytest.fixture(scope="module")
def intact_model(basis):
    return quasi_static_model(basis, CHANNELS)


@pytest.mark.parametrize(("case", "rate"), [(3, 0.8), (2, 0.8), (8, 0.5), (1, 0.6)])
def test_woodbury_damage_equals_a_rebuilt_damaged_structure(intact_model, one_car, case, rate):
    """K(d)⁻¹ from the intact factorisation (Woodbury) against the damaged structure's own
    K: every channel's low-passed response to a one-car passage."""
    damaged = scenario_with_damage(one_car, ((case, rate),))
    k, _ = spring_coefficients(damaged)
    rebuilt = structure_model(build_structure(damaged), damaged, CHANNELS)
    passage = passage_of(one_car, 1.0, None, None)
    t = np.arange(0.0, 1.5, 1e-3)
    fast, exact = signals(intact_model, passage, t, k), signals(rebuilt, passage, t)
    scale = np.max(np.abs(exact), axis=1, keepdims=True)
    # the identity is exact; what is left is the two sparse LU solves' round-off (≈ 1e-7)
    np.testing.assert_allclose(fast / scale, exact / scale, rtol=0, atol=1e-6)


def test_influence_lines_of_a_simply_supported_beam(simple_beam_scenario):
    """Wheels on the girder (no track), stiff bearings at the axis: the mid-span deflection
    under a unit load at a is a(3L² − 4a²)/(48 EI) (a ≤ L/2, symmetric), and the four
    vertical bearing forces carry the load and its moment about the girder axis."""
    sc = simple_beam_scenario
    st = build_structure(sc)
    chans = (
        Channel("bridge_midspan_vertical_displacement", 1),
        *(Channel("bearing_force", b) for b in Z_BEARINGS),
    )
    model = structure_model(st, sc, chans)
    geo = st.full.geometry
    b = sc.bridge
    a = model.x_m - geo.entry_bearing_m[0]
    span = b.span_length_m
    on = (a > 0.05 * span) & (a < 0.95 * span)
    line = model.lines[on]  # unit axle load, half on each rail
    ar = np.minimum(a[on], span - a[on])
    ei = b.youngs_modulus_Pa * b.vertical_second_moment_m4
    expected = -ar * (3 * span**2 - 4 * ar**2) / (48 * ei)
    # Hermite beams are nodally exact, linear interpolation between 0.1 m stations adds
    # < 1e-4 of the peak; the 1e14 N/m bearings add ~1e-6
    np.testing.assert_allclose(line[:, 0], expected, rtol=0, atol=2e-4 * np.abs(expected).max())
    k = model.spring_stiffness_N_per_m[model.force_spring[1:]]
    forces = line[:, 1:] * k  # force channels: the lines are deformations
    # a downward unit load: the bearings push up by 1 in all (z < 0 is compression)
    np.testing.assert_allclose(forces.sum(axis=1), -1.0, rtol=1e-6)
    y = np.array([b.bearing_half_spacing_m * (-1 if "y_sliding" in n else 1) for n in Z_BEARINGS])
    np.testing.assert_allclose(-(forces * y).sum(axis=1), b.track_offset_m, rtol=1e-6)


def test_damaged_bearing_deformation_grows_as_its_stiffness_falls(intact_model, one_car):
    """A vertical bearing at (1 − r) of its stiffness deforms by about 1/(1 − r) under
    the same load; the girder's twist sheds some of that load to the other bearings, so the
    growth is a little less (#3 at 80 %: 3.95 rather than 5)."""
    passage = passage_of(one_car, 1.0, None, None)
    t = np.arange(0.0, 1.5, 1e-3)
    y = signals(intact_model, passage, t)
    feat = measured_features(intact_model, passage, t, y, np.zeros(len(CHANNELS)), prefiltered=True)
    # the template itself (the window starts with the record: no sensor zero is taken)
    np.testing.assert_allclose(feat.amplitude, 1.0, rtol=1e-9)
    rates = np.array([0.2, 0.4, 0.6, 0.8])
    k = np.array([spring_coefficients(scenario_with_damage(one_car, ((3, r),)))[0] for r in rates])
    p = predicted_amplitudes(intact_model, feat, k)
    fixed_z = p[:, 2]
    assert np.all(np.diff(fixed_z) > 0.0)
    assert np.all(fixed_z < 1.0 / (1.0 - rates)) and np.all(fixed_z > 0.75 / (1.0 - rates))
    # and the force it carries falls, the statically indeterminate share (4 bearings)
    assert np.all(np.diff(p[:, 7]) < 0.0)


def test_a_coupled_run_matches_the_static_prediction(basis):
    """The intact blind measurement (one car, 350 km/h, irregular track, unknown noise):
    its low-passed amplitudes are within the spread over track samples of the static
    prediction's, and the passage's timing (from train_exit_time_s) is right."""
    m = read_measurement(BLIND / "m00.nc")
    idx = [i for i, ch in enumerate(m.channels) if ch.kind != "acceleration"]
    chans = tuple(m.channels[i] for i in idx)
    model = quasi_static_model(basis, chans)
    passage = passage_of(basis.scenario, m.exit_time_s, m.speed_km_per_h, m.n_cars)
    feat = measured_features(model, passage, m.time_s, m.data[idx], m.noise_sd[idx])
    # the spread over track samples (docs/identify.md): up to 8 % on the lightly loaded
    # far-side bearings, 3 % on the others
    np.testing.assert_allclose(feat.amplitude, 1.0, atol=0.08)
    # the scaled intact waveform explains the record (the spread runs: misfit ≤ 0.052 with
    # 5 % noise, docs/identify.md); a timing error of 0.1 s (10 m) leaves twice the misfit
    misfit = waveform_misfit(feat, feat.amplitude[:, None] * feat.template)
    assert np.all(misfit < 0.2)
    late = replace(passage, exit_time_s=passage.exit_time_s + 0.1)
    off = measured_features(model, late, m.time_s, m.data[idx], m.noise_sd[idx])
    off_misfit = waveform_misfit(off, off.amplitude[:, None] * off.template)
    assert np.all(off_misfit > 2 * misfit)


def test_cost_profiles_the_train_weight_out():
    """A train 10 % heavier than assumed, intact bridge: the scale takes it (s ≈ 1.1) and the
    intact hypothesis still costs least."""
    from railbridge.identify.quasistatic import QuasiStaticFeatures

    p = np.array([[1.0, 1.0, 1.0], [1.5, 1.0, 0.9], [1.1, 1.1, 1.1]])
    feat = QuasiStaticFeatures(
        amplitude=np.array([1.1, 1.1, 1.1]),
        noise_sd=np.full(3, 0.005),
        template=np.zeros((3, 1)),
        measured=np.zeros((3, 1)),
        time_s=np.zeros(1),
        p1=np.zeros((0, 3)),
        p2=np.zeros((0, 3)),
    )
    cost, s = quasi_static_costs(feat, p, QuasiStaticUncertainty(model_rel=0.02, scale_sd=0.1))
    assert s[0] == pytest.approx(1.1, rel=0.01)
    assert cost[0] < cost[1]
    # the third hypothesis predicts it with s = 1: the prior on s prefers it, but only a little
    assert cost[2] < cost[0] < cost[2] + 1.0


def test_inertia_correction_against_a_moving_force_run(basis):
    """Model hierarchy: the FE structure under the one car's moving axle loads (Newmark, no
    vehicle, no irregularity) at 350 km/h, low-passed. The quasi-static prediction with the
    first inertia term (u ≈ K⁻¹F − K⁻¹MK⁻¹F̈) explains its amplitudes; the static one alone
    is off by the dynamic amplification below the cut-off, (f/f₁)² ≈ 2-7 %."""
    import dataclasses

    from railbridge.solver.run import run_scenario

    sc = scenario_from_dict(
        {
            "train": {"n_cars": 1, "model": "moving_force"},
            "run": {"time_step_s": 1e-3, "run_out_time_s": 0.8, "output_interval_s": 1e-3},
        }
    )
    ds = run_scenario(sc)
    chans = CHANNELS[:-1]
    model = quasi_static_model(basis, chans)
    static = dataclasses.replace(
        model,
        inertia_lines=0.0 * model.inertia_lines,
        inertia_bearing_lines=0.0 * model.inertia_bearing_lines,
        smw=0.0 * model.smw,
        sms=0.0 * model.sms,
    )
    t = ds["time"].values
    passage = passage_of(sc, float(t[-1] - 0.8), None, None)
    data = np.array(
        [
            ds[ch.variable].sel({"span" if "midspan" in ch.variable else "bearing": ch.index})
            for ch in chans
        ]
    )
    a = measured_features(model, passage, t, data, np.zeros(len(chans))).amplitude
    a0 = measured_features(static, passage, t, data, np.zeros(len(chans))).amplitude
    loaded = [0, 1, 2, 3, 6]  # mid-span, loaded-side z bearings, fixed bearing x
    # measured 0.03-0.3 %: the next term of the expansion, (f/f₁)⁴, and Newmark's Δt
    np.testing.assert_allclose(a[loaded], 1.0, atol=5e-3)
    # the far-side bearings carry 1/15 of the loaded side's load: 1-3 %, also at 30 km/h,
    # so not inertia: the moving-force kernel departs from the direct static solve while an
    # axle is near the girder end (traced to the kernel, not to these lines, which equal
    # K⁻¹F to 1e-4 there; docs/identify.md)
    np.testing.assert_allclose(a[[4, 5]], 1.0, atol=0.03)
    assert np.max(np.abs(a0[loaded] - 1.0)) > 0.02


def test_a_wrong_train_is_refused_not_fitted(table):
    """The amplitudes mean nothing when the record is not the assumed passage: an 8-car
    train, or the exit time 0.1 s off, assumed for the one-car record is rejected by its
    waveform; the true passage is not (docs/identify.md: 0.052 at most against ≥ 0.111)."""
    from railbridge.identify.quasistatic import quasi_static_evidence

    m = read_measurement(BLIND / "m06.nc")  # damaged: the waveform is not the intact one
    right = quasi_static_evidence(m, table)
    assert right is not None and right.rejected is None
    for wrong in (replace(m, n_cars=8), replace(m, exit_time_s=m.exit_time_s + 0.1)):
        ev = quasi_static_evidence(wrong, table)
        assert ev is not None and ev.rejected and "train_n_cars" in ev.rejected
