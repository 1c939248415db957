"""Track-bridge FE model against closed forms (issue 3): beam, rail on fasteners, modes."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from railbridge.fem import Dof, energy_fractions, lowest_modes
from railbridge.fem.factor import factor_spd
from railbridge.fem.parts import NodeKind
from railbridge.params import default_scenario, scenario_from_dict
from railbridge.structure.model import build_structure, structure_modes


@pytest.fixture(scope="module")
def default_structure():
    return build_structure(default_scenario())


@pytest.fixture(scope="module")
def simple_beam(simple_beam_scenario):
    return simple_beam_scenario, build_structure(simple_beam_scenario)


def test_simple_beam_static_midspan_deflection(simple_beam):
    sc, st = simple_beam
    p = 100e3
    f = np.zeros(st.n_dofs)
    f[st.midspan_vertical_dof[0]] = -p
    u = spla.spsolve(st.stiffness.tocsc(), f)
    b = sc.bridge
    ei = b.youngs_modulus_Pa * b.vertical_second_moment_m4
    expected = p * b.span_length_m**3 / (48 * ei)
    # Hermite beams are nodally exact; bearings of 1e14 N/m add ~1e-6 relative flexibility
    assert -u[st.midspan_vertical_dof[0]] == pytest.approx(expected, rel=1e-4)


def test_simple_beam_first_three_vertical_frequencies(simple_beam):
    sc, st = simple_beam
    modes = lowest_modes(st.stiffness, st.mass, 12)
    frac = energy_fractions(modes.shapes, st.mass, st.group_dofs(NodeKind.GIRDER, Dof.UZ))
    vertical = modes.frequencies_Hz[frac > 0.9][:3]
    b = sc.bridge
    ei = b.youngs_modulus_Pa * b.vertical_second_moment_m4
    exact = [
        (j * math.pi / b.span_length_m) ** 2
        * math.sqrt(ei / b.mass_per_length_kg_per_m)
        / (2 * math.pi)
        for j in (1, 2, 3)
    ]
    # ≤ 1 m Hermite elements: frequency error ~ (h/L)^4, far below 1e-3
    np.testing.assert_allclose(vertical, exact, rtol=1e-3)


def test_default_first_vertical_frequency_in_published_range(default_structure):
    ds = structure_modes(default_structure, 12)
    vertical = ds.frequency_Hz.values[
        [d == "girder vertical bending" for d in ds.description.values]
    ]
    assert 5.0 <= vertical[0] <= 5.3  # parameters.md §4: 5.0-5.3 Hz for 32 m box girders


def _first_vertical(st):
    modes = lowest_modes(st.stiffness, st.mass, 12)
    frac = energy_fractions(modes.shapes, st.mass, st.group_dofs(NodeKind.GIRDER, Dof.UZ))
    return float(modes.frequencies_Hz[np.argmax(frac > 0.5)])


def test_vertical_bearing_damage_lowers_first_vertical_frequency(default_structure):
    f0 = _first_vertical(default_structure)
    f3 = _first_vertical(
        build_structure(scenario_from_dict({"damage": [{"case": 3, "rate": 0.99}]}))
    )
    f7 = _first_vertical(
        build_structure(scenario_from_dict({"damage": [{"case": 7, "rate": 0.99}]}))
    )
    # a (nearly) removed vertical bearing lowers the first vertical bending frequency
    assert f3 < 0.995 * f0 and f7 < 0.995 * f0
    # and the eccentric track mass makes the loaded-side (#3) and far-side (#7) cases differ
    assert abs(f3 - f7) > 0.005 * f0


def _loaded_track_deflection(damage):
    st = build_structure(scenario_from_dict({"damage": damage}))
    full = st.full
    f = np.zeros(st.n_dofs)
    xm = full.geometry.midspan_m[0]
    for ids in full.rail_nodes:  # 100 kN on each rail at mid-span
        node = ids[int(np.argmin(np.abs(full.rail_x_m - xm)))]
        f[st.reduced(full.dofmap.dofs(np.array([node]), Dof.UZ))[0]] = -100e3
    u = spla.spsolve(st.stiffness.tocsc(), f)
    return -u[st.midspan_vertical_dof[0]]


def test_eccentric_track_makes_damage_3_and_7_act_oppositely():
    """Seed §5.2: z damage of the loaded-side fixed bearing (#3) increases the mid-span
    deflection, of the far-side y-sliding bearing (#7) decreases it (track 2.5 m off axis,
    bearings at ±2.2 m: the far bearings are pulled up by a load on the track)."""
    d0 = _loaded_track_deflection([])
    d3 = _loaded_track_deflection([{"case": 3, "rate": 0.8}])
    d7 = _loaded_track_deflection([{"case": 7, "rate": 0.8}])
    assert d3 > d0 > d7 > 0.0


def test_rail_on_discrete_fasteners_vs_beam_on_elastic_foundation(default_structure):
    st = default_structure
    full = st.full
    sc = default_scenario()
    rail_ei = 2.059e11 * 3.217e-5
    k = sc.track.fastener_vertical_stiffness_N_per_m / sc.track.fastener_spacing_m
    beta = (k / (4 * rail_ei)) ** 0.25
    p = 70e3
    x_rail = full.rail_x_m
    left = full.rail_nodes[0]
    uz = st.reduced(full.dofmap.dofs(left, Dof.UZ))
    x0 = full.geometry.girder_start_m[0] - 5.0  # on the rigid-base approach, far from the ends
    spacing = sc.track.fastener_spacing_m
    fasteners = x_rail[np.argmin(np.abs(x_rail - x0))]
    for x_load in (fasteners, fasteners + 0.5 * spacing):  # over a fastener, mid-bay
        i = int(np.argmin(np.abs(x_rail - x_load)))
        f = np.zeros(st.n_dofs)
        f[uz[i]] = -p
        u = spla.spsolve(st.stiffness.tocsc(), f)
        w = -u[uz]
        xi = np.abs(x_rail - x_rail[i])
        boef = p * beta / (2 * k) * np.exp(-beta * xi) * (np.cos(beta * xi) + np.sin(beta * xi))
        # discrete supports at βs = 0.89 change the deflection under the load by < 3 %
        w0 = p * beta / (2 * k)
        assert w[i] == pytest.approx(w0, rel=0.03)
        near = xi < 1.5
        np.testing.assert_allclose(w[near], boef[near], atol=0.03 * w0)


def test_assembled_matrices_symmetric_and_definite(default_structure):
    st = default_structure
    for a in (st.mass, st.stiffness, st.damping):
        assert abs(a - a.T).max() <= 1e-9 * abs(a).max()
    # a sparse Cholesky (CHOLMOD) raises if M is not positive definite, as the dense one
    # does, without a 12,012² dense copy
    factor_spd(st.mass, method="cholmod")
    with pytest.raises(ValueError, match="not positive definite"):  # the check can fail
        factor_spd(-st.mass, method="cholmod")
    modes = lowest_modes(st.stiffness, st.mass, 3)
    assert modes.frequencies_Hz[0] > 1.0  # grounded structure: no rigid-body or mechanism mode


def _midspan_lateral(data, direction):
    """Girder-axis lateral mid-span displacement under 2 x 100 kN vertical ("z") or
    2 x 10 kN lateral ("y") static load on the rails at mid-span."""
    st = build_structure(scenario_from_dict(data))
    full = st.full
    f = np.zeros(st.n_dofs)
    xm = full.geometry.midspan_m[0]
    comp, value = (Dof.UZ, -100e3) if direction == "z" else (Dof.UY, 10e3)
    for ids in full.rail_nodes:
        node = ids[int(np.argmin(np.abs(full.rail_x_m - xm)))]
        f[st.reduced(full.dofmap.dofs(np.array([node]), comp))[0]] = value
    u = spla.spsolve(st.stiffness.tocsc(), f)
    return u[st.midspan_lateral_dof[0]]


def test_lateral_midspan_response_to_the_eccentric_train_weight_is_roll_sway_coupling():
    """Why y and z damage act on the lateral mid-span displacement as they do (docs/findings.md).

    The train's weight on the track 2.5 m off the girder axis moves the girder sideways: it
    rolls on its vertical bearings about the bearing plane 1.91 m below the centroid, and the
    unequal bearing reactions bend the piers sideways. Softening a loaded-side vertical
    bearing (#3) increases the roll, hence the lateral displacement; softening a lateral
    bearing (#2) barely changes it (no net lateral force to carry), whereas it nearly doubles
    the response to a true lateral load. Model hierarchy: with the bearings at the centroid
    and rigid piers most of the coupling disappears.
    """
    z0 = _midspan_lateral({}, "z")
    assert z0 > 0.01e-3  # 0.028 mm under 200 kN: the same order as under a 20 kN lateral load
    assert _midspan_lateral({"damage": [{"case": 3, "rate": 0.8}]}, "z") > 1.2 * z0  # found 1.42
    y_damaged = _midspan_lateral({"damage": [{"case": 2, "rate": 0.8}]}, "z")
    assert abs(y_damaged / z0 - 1.0) < 0.15  # found -7 %: quasi-statically insensitive
    l0 = _midspan_lateral({}, "y")
    assert _midspan_lateral({"damage": [{"case": 2, "rate": 0.8}]}, "y") > 1.5 * l0  # found 1.91
    decoupled = {"bridge": {"centroid_to_bearing_m": 0.0, "piers": "rigid"}}
    assert _midspan_lateral(decoupled, "z") < 0.3 * z0  # found 0.24
