"""Validation and memory estimates of the bearing-study setups (issue 12 items 6 and 10)."""

from __future__ import annotations

import dataclasses

import pytest

from railbridge.bearing.studies import compare, impact, loop
from railbridge.errors import InputError

SETUPS = (loop.LoopSetup, impact.ImpactSetup, compare.CompareSetup)
FLOAT_FIELDS = [
    (cls, f.name)
    for cls in SETUPS
    for f in dataclasses.fields(cls)
    if isinstance(getattr(cls(), f.name), float)
]


@pytest.mark.parametrize("value", [float("nan"), float("inf"), float("-inf")])
@pytest.mark.parametrize(
    ("cls", "name"), FLOAT_FIELDS, ids=[f"{c.__name__}.{n}" for c, n in FLOAT_FIELDS]
)
def test_every_float_field_must_be_finite(cls, name, value):
    # the message starts with the field name: the CLI turns it into the option's name
    with pytest.raises(ValueError, match=rf"^{name} = "):
        cls(**{name: value})


@pytest.mark.parametrize("cls", SETUPS)
@pytest.mark.parametrize("angle", [0.0, 45.0, 90.0, 120.0])
def test_slope_angle_outside_the_law_is_refused(cls, angle):
    allowed = "0 < angle < 90, not 45" if cls is loop.LoopSetup else "45 < angle < 90"
    with pytest.raises(ValueError, match=rf"^slope_angle_deg = .*{allowed}"):
        cls(slope_angle_deg=angle)


@pytest.mark.parametrize("cls", [impact.ImpactSetup, compare.CompareSetup])
def test_slope_angle_below_45_degrees_is_refused_for_time_integration(cls):
    """C = (1 + K tan α)/(tan² α − 1) < 0 below 45°: a time integration would grow."""
    with pytest.raises(ValueError, match="negative damping"):
        cls(slope_angle_deg=30.0)
    cls(slope_angle_deg=60.0)  # the documented reading is accepted


@pytest.mark.parametrize(
    ("cls", "changes", "start"),
    [
        (loop.LoopSetup, {"n_points": 7}, "n_points = 7"),
        (impact.ImpactSetup, {"n_cycles": 3}, "n_cycles = 3"),
        (impact.ImpactSetup, {"steps_per_period": 49}, "steps_per_period = 49"),
        (compare.CompareSetup, {"n_elements": 1}, "n_elements = 1"),
        (compare.CompareSetup, {"output_interval_s": 1e-4}, "output_interval_s = 0.0001"),
    ],
)
def test_integer_and_relative_limits_name_the_field(cls, changes, start):
    with pytest.raises(ValueError, match=rf"^{start}; allowed: >= "):
        cls(**changes)


@pytest.mark.parametrize("module", [loop, impact, compare])
def test_defaults_are_cheap(module):
    setup = SETUPS[[loop, impact, compare].index(module)]()
    assert 1e4 < module.estimated_bytes(setup) < 1e8


@pytest.mark.parametrize(
    ("run", "setup", "needle"),
    [
        (loop.run_loops, loop.LoopSetup(n_points=10**12), "lower n_points"),
        (impact.run_impact, impact.ImpactSetup(steps_per_period=10**12), "steps_per_period"),
        (compare.run_compare, compare.CompareSetup(n_elements=10**7), "lower n_elements"),
        (compare.run_compare, compare.CompareSetup(time_step_s=1e-12), "raise time_step_s"),
        (compare.run_compare, compare.CompareSetup(frequency_rad_per_s=1e-308), "inf B"),
    ],
)
def test_too_large_a_study_is_refused_before_allocating(run, setup, needle):
    # these sizes would take hours to even allocate; the refusal is immediate
    with pytest.raises(InputError, match="would store") as info:
        run(setup)
    assert needle in str(info.value)


def test_the_limit_can_be_given():
    with pytest.raises(InputError, match="the limit is 1000 B; lower n_points"):
        loop.run_loops(loop.LoopSetup(), max_memory_bytes=1000)
