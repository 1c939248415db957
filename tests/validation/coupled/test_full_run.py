"""The full coupled run (35-DOF cars, Hertz + creep contact) through ``run_scenario``."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from railbridge.errors import InputError
from railbridge.fem import Dof
from railbridge.params import scenario_from_dict
from railbridge.results import check_schema
from railbridge.solver.run import run_scenario
from railbridge.solver.setup import resolve
from railbridge.structure.model import build_structure
from railbridge.structure.track_lines import track_geometry

# One car on the girder's track line; stiff bearings so that the girder ends do not step
# down under load (with no rail to bridge them, a wheel arriving on a sunken bearing line
# would take an impact).
TINY = {
    "train": {"n_cars": 1},
    "track": {"model": "none"},
    "bearings": {
        "law": "linear",
        "vertical_stiffness_N_per_m": 1e13,
        "lateral_stiffness_N_per_m": 1e13,
        "longitudinal_stiffness_N_per_m": 1e13,
    },
    "irregularity": {"spectrum": "none"},
    "run": {"lead_in_length_m": 2.0, "run_out_time_s": 0.0},
}


@pytest.fixture(scope="module")
def tiny():
    sc = scenario_from_dict(TINY)
    return sc, run_scenario(sc)


def test_schema_and_static_balance(tiny):
    _, ds = tiny
    check_schema(ds)
    total = ds.wheel_rail_vertical_force.sum("wheel")
    weight = float(ds.static_wheel_load.sum())
    # no irregularity: the train's vertical momentum stays bounded, so the time-mean of the
    # contact forces is its weight; the residual is the small start/end transient
    assert float(total.mean()) == pytest.approx(weight, rel=1e-3)
    # the dynamic part stays bounded: the largest swings (≈ 10 %) come from the kink of the
    # wheel path at the bearing lines (girder slope under load, no rail to smooth it)
    assert float(np.abs(total - weight).max()) < 0.25 * weight


def test_reproducible(tiny):
    sc, ds = tiny
    again = run_scenario(sc)
    np.testing.assert_array_equal(
        again.wheel_rail_vertical_force.values, ds.wheel_rail_vertical_force.values
    )
    assert again.attrs["scenario"] == ds.attrs["scenario"]


@pytest.mark.slow
def test_crawling_train_gives_the_static_deflection():
    sc = scenario_from_dict(
        {
            "train": {"model": "moving_force", "n_cars": 1, "speed_km_per_h": 1.0},
            "track": {"model": "none"},
            "irregularity": {"spectrum": "none"},
            "run": {
                "lead_in_length_m": 0.5,
                "run_out_time_s": 0.0,
                # 10 steps per period of the deck-acceleration band's top, f3 ≈ 9 f1 = 46 Hz
                "time_step_s": 2e-3,
                "output_interval_s": 2e-3,
            },
        }
    )
    ds = run_scenario(sc)
    structure = build_structure(sc)
    geometry = track_geometry(structure)
    lu = spla.splu(structure.stiffness.tocsc())
    from railbridge.vehicle import moving_forces_from_train, train_from_config

    mf = moving_forces_from_train(train_from_config(sc.train))
    offsets, loads = np.asarray(mf.axle_offsets_m), np.asarray(mf.axle_loads_N)
    static = []
    for lead in np.linspace(22.0, 30.0, 321):  # car centred on mid-span ± 4 m, 25 mm apart
        rows = geometry.rows(lead + offsets)
        f = rows.scatter(
            -0.5 * np.column_stack([loads, loads]), np.zeros((loads.size, 2)), structure.n_dofs
        )
        static.append(-lu.solve(f)[structure.midspan_vertical_dof[0]])
    # crawling at 1 km/h (α = v / (2 f1 L) ≈ 8e-4): the dynamic peak equals the static
    # influence-line maximum; 1e-3 covers the residual amplification and the 25 mm grid
    assert float(ds.max_midspan_vertical_displacement) == pytest.approx(max(static), rel=1e-3)


@pytest.mark.slow
def test_a_larger_time_step_gives_the_same_answer_on_slab_track():
    """Issue 27: the reduced track's vertical supports are implicit (Newmark), as the
    lateral ones, so Δt is bounded by the explicit wheel on its Hertz spring (0.81 ms), not
    by the support's stiffness (0.26 ms before). One car on the default bridge, where the
    wheels start on the supports and blend onto the FE rails: at 5e-4 s every summary is
    within 0.5 % of 2e-4 s (the issue's bar for the same answer; seen: ≤ 0.32 %)."""
    runs = {}
    for dt in (2e-4, 5e-4):
        sc = scenario_from_dict(
            {"train": {"n_cars": 1}, "run": {"time_step_s": dt, "output_interval_s": 1e-3}}
        )
        runs[dt] = run_scenario(sc)
    fine, coarse = runs[2e-4], runs[5e-4]
    for name in (str(v) for v in fine.data_vars if str(v).startswith("max_")):
        assert float(coarse[name]) == pytest.approx(float(fine[name]), rel=5e-3), name


def test_too_large_time_step_is_refused():
    sc = scenario_from_dict(
        {**TINY, "run": {**TINY["run"], "time_step_s": 5e-3, "output_interval_s": 5e-3}}
    )
    with pytest.raises(InputError, match="time_step_s"):
        run_scenario(sc)


def test_dof_map_of_midspan_is_the_girder_axis():
    st = build_structure(scenario_from_dict(TINY))
    dm = st.full.dofmap
    node = st.full.girder_nodes[0][
        np.argmin(np.abs(st.full.girder_x_m[0] - st.full.geometry.midspan_m[0]))
    ]
    assert st.midspan_vertical_dof[0] == st.reduced(dm.dofs(np.array([node]), Dof.UZ))[0]


def test_bearing_forces_are_reported_per_restrained_direction(tiny):
    _, ds = tiny
    labels = [str(b) for b in ds.bearing.values]
    # 3 + 2 + 2 + 1 restrained directions (seed Fig 13)
    assert len(labels) == 8 and "span1.fixed.z" in labels and "span1.xy_sliding.z" in labels
    # the loaded-side fixed bearing is compressed by the train
    assert float(ds.bearing_force.sel(bearing="span1.fixed.z").min()) < -100e3


def test_bearing_deformations_are_reported_and_carry_the_springs_forces(tiny):
    """bearing_deformation d = girder − pier per spring (what a displacement transducer across
    the bearing reads, for the identification's quasi-static features): at the largest
    compression d is at its extremum, ḋ = 0, so the force there is k d."""
    sc, ds = tiny
    d = ds.bearing_deformation.sel(bearing="span1.fixed.z")
    assert d.dims == ("time",) and ds.bearing_deformation.attrs["units"] == "m"
    i = int(np.argmin(d.values))
    k = build_structure(sc).full.bearings.springs.stiffness_N_per_m
    s = list(ds.bearing.values).index("span1.fixed.z")
    f = float(ds.bearing_force.sel(bearing="span1.fixed.z")[i])
    # the damping force c ḋ vanishes at the extremum up to one output step
    assert f == pytest.approx(k[s] * float(d[i]), rel=1e-2)


def test_bearing_forces_balance_the_wheel_loads_on_the_girder(tiny):
    """Impulse balance of the girder: the vertical bearing forces carry the wheel loads.

    Over the run, ∫ Σ F_bearing,z dt = −∫ Σ_(wheels on the girder) P dt, and about the
    girder axis ∫ Σ y_b F_b dt = −∫ Σ y_w P dt (bearings at y = ±2.2 m, wheels at
    2.5 ± 0.7465 m), up to the girder's momentum and angular momentum at the end of the run.
    """
    sc, ds = tiny
    t = ds.time.values
    structure = build_structure(sc)
    setup = resolve(sc)
    offsets, train, plan = setup.passage.axle_offsets_m, setup.passage.vehicle, setup.plan
    geo = structure.full.geometry
    x = plan.leading_axle_start_m + offsets[:, None] + sc.train.speed_m_per_s * t[None, :]
    x = np.repeat(x, 2, axis=0)  # wheels: axle1.left, axle1.right, ...
    on = (x >= geo.girder_start_m[0]) & (x <= geo.girder_end_m[0])
    half_gauge = train.vehicle.geometry.rolling_circle_half_distance_m
    y_wheel = np.array(
        [
            sc.bridge.track_offset_m + (half_gauge if str(w).endswith("left") else -half_gauge)
            for w in ds.wheel.values
        ]
    )
    p = ds.wheel_rail_vertical_force.values * on
    z = [str(b) for b in ds.bearing.values if str(b).endswith(".z")]
    y_bearing = np.array(
        [sc.bridge.bearing_half_spacing_m * (-1.0 if "y_sliding" in b else 1.0) for b in z]
    )
    f = ds.bearing_force.sel(bearing=z).values
    load = np.trapezoid(p.sum(0), t)
    # residual 0.4 %: the girder's vertical momentum when the last axle leaves
    assert -np.trapezoid(f.sum(0), t) == pytest.approx(load, rel=1e-2)
    # residual 2.8 %: the girder still twists (torsion mode 10.5 Hz) at the end of the run
    moment = np.trapezoid((p * y_wheel[:, None]).sum(0), t)
    assert -np.trapezoid((f * y_bearing[:, None]).sum(0), t) == pytest.approx(moment, rel=5e-2)
    # the load acts 2.5 m off the axis: the loaded-side bearings carry more than the train
    assert moment / load == pytest.approx(sc.bridge.track_offset_m, rel=1e-3)


@pytest.mark.slow
def test_reduced_track_blend_keeps_the_static_wheel_load():
    """Slab track, no irregularity: the wheels go from the reduced track onto the FE rails
    (blend over 5 m) and back without a jump — the wheel loads stay near their static value
    along the whole run (docs/solver.md, reduced track)."""
    sc = scenario_from_dict(
        {
            "train": {"n_cars": 1},
            "irregularity": {"spectrum": "none"},
            "run": {"run_out_time_s": 0.0, "time_step_s": 2e-4},
        }
    )
    ds = run_scenario(sc)
    p = ds.wheel_rail_vertical_force.values
    p0 = ds.static_wheel_load.values[:, None]
    # ±4 %: bridge deflection and the car's own bounce and pitch, no blend transient
    assert float(np.max(np.abs(p / p0 - 1.0))) < 0.04
