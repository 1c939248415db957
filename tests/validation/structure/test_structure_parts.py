"""The structure's parts and contracts (issue 10): bearing springs, bearing damping as a
parameter, what the track builders tell the solver."""

from __future__ import annotations

import numpy as np
import pytest

from railbridge.params import scenario_from_dict
from railbridge.structure.model import build_structure
from railbridge.track.builder import RailSupportSpec

_GIRDER = {"track": {"model": "none"}}


def _structure(**train):
    return build_structure(scenario_from_dict({**_GIRDER, "train": train}))


@pytest.fixture(scope="module")
def at_350():
    return _structure(speed_km_per_h=350.0)


def test_bearing_damping_as_a_parameter_equals_a_rebuild_at_another_speed(at_350):
    """Loop law: C = η K_d / ω with ω = 2π v / L_car, so only C depends on the speed."""
    at_250 = _structure(speed_km_per_h=250.0)
    # C ∝ 1/v: exact up to the round-off of η K_d / ω (1e-15 relative)
    np.testing.assert_allclose(
        at_250.bearing_damping_N_s_per_m, at_350.bearing_damping_N_s_per_m * 350 / 250, rtol=1e-12
    )
    adapted = at_350.with_bearing_damping(at_250.bearing_damping_N_s_per_m)
    # the same sums in the same order: identical matrices, not merely close ones
    assert (adapted.damping != at_250.damping).nnz == 0
    assert (adapted.stiffness != at_250.stiffness).nnz == 0
    assert adapted.rayleigh_modes_Hz == at_250.rayleigh_modes_Hz
    with pytest.raises(ValueError, match="bearing damping needs"):
        at_350.with_bearing_damping(np.ones(3))


def test_bearing_forces_are_the_springs_forces_of_the_full_state(at_350):
    """Structure.bearing_forces (reduced state) = PointSprings.forces of u_full = T u."""
    rng = np.random.default_rng(7)
    u = rng.standard_normal(at_350.n_dofs) * 1e-3
    v = rng.standard_normal(at_350.n_dofs) * 1e-2
    t = at_350.full.reduction.transformation
    springs = at_350.full.bearings.springs
    expected = springs.forces(t @ u, t @ v)
    # the relative rows sum the two sides' T rows first: round-off of K·1e-3 m only
    np.testing.assert_allclose(at_350.bearing_forces(u, v), expected, rtol=1e-9, atol=1e-3)
    # histories (n_t, n) give one row per time
    both = at_350.bearing_forces(np.vstack([u, 2 * u]), np.vstack([v, 2 * v]))
    np.testing.assert_allclose(both[1], 2 * both[0], rtol=1e-12)
    labels = at_350.bearing_labels
    assert len(labels) == springs.dof_i.size == 8  # fixed 3 + x-sliding 2 + y-sliding 2 + xy 1
    assert sum(lab.endswith(".z") for lab in labels) == 4


def test_track_builders_report_their_rail_supports():
    """Slab track: the fasteners; ballasted: the pads at the sleeper spacing; none: none."""
    sc = scenario_from_dict({"train": {"n_cars": 1}})
    t = sc.track
    assert build_structure(sc).full.rail_support == RailSupportSpec(
        t.fastener_spacing_m,
        t.fastener_vertical_stiffness_N_per_m,
        t.fastener_vertical_damping_N_s_per_m,
        t.fastener_lateral_stiffness_N_per_m,
        t.fastener_lateral_damping_N_s_per_m,
    )
    sc = scenario_from_dict({"train": {"n_cars": 1}, "track": {"model": "ballasted"}})
    b = sc.track.ballast
    assert build_structure(sc).full.rail_support == RailSupportSpec(
        b.sleeper_spacing_m,
        b.pad_vertical_stiffness_N_per_m,
        b.pad_vertical_damping_N_s_per_m,
        b.pad_lateral_stiffness_N_per_m,
        b.pad_lateral_damping_N_s_per_m,
    )
    assert build_structure(scenario_from_dict(_GIRDER)).full.rail_support is None
