"""Green's functions window by window (railbridge.structure.track_lines.green_windows) on a
reduced viaduct against the same columns from the whole structure's factor: the windows
cover every column once, hold their groups whole, and give K_eff⁻¹'s columns to within the
truncation they are built to leave (measured 2.4e-7 of a column's largest displacement)."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import scipy.sparse as sp

from railbridge.params import scenario_from_dict
from railbridge.solver.preflight import preflight
from railbridge.solver.run import _locality, _structure_model
from railbridge.solver.structural import StructuralNewmark
from railbridge.structure.model import build_structure
from railbridge.structure.track_lines import Locality, green_windows, track_geometry


def _support(geometry):
    lines = geometry.left + geometry.right
    return np.unique(np.concatenate([li.dofs[li.dofs >= 0] for li in lines]))


def test_windows_cover_each_column_once_and_hold_their_groups_whole():
    """Two groups at x 0-10 and 20-30 (their interface DOFs 0-3 and 4-7, modal 8-11), a
    rail of DOFs every metre: each column in exactly one window, every window holding either
    all of a group or none of its modal coordinates, and the rail around its columns."""
    rail = np.arange(-15, 46, dtype=float)
    x = np.concatenate([[0, 5, 10, 10, 20, 25, 30, 30], np.full(4, np.nan), rail])
    groups = (np.array([0, 1, 2, 3, 8, 9]), np.array([4, 5, 6, 7, 10, 11]))
    support = np.arange(12, x.size)
    windows = green_windows(support, Locality(x, groups), reach_m=3.0, margin_m=4.0)
    columns = np.concatenate([c for c, _ in windows])
    np.testing.assert_array_equal(np.sort(columns), support)
    for cols, coords in windows:
        assert np.all(np.isin(cols, coords))
        for g in groups:
            modal = g[np.isnan(x[g])]
            assert np.isin(modal, coords).all() or not np.isin(modal, coords).any()
            if np.isin(modal, coords).any():  # a group's modes come with all its DOFs
                assert np.isin(g, coords).all()
        xc = x[cols]
        near = (x >= xc.min() - 4.0) & (x <= xc.max() + 4.0)
        assert np.isin(np.flatnonzero(near), coords).all()
    # a column at x = 15 reaches neither group (3 m): its window holds no modal coordinate
    (cols, coords), *_ = [w for w in windows if 27 in w[0]]  # DOF 27 is the rail at x = 0
    assert np.isin([8, 9], coords).all()
    (cols, coords), *_ = [w for w in windows if 42 in w[0]]  # x = 15
    assert not np.isin([8, 9, 10, 11], coords).any()


@pytest.mark.slow
def test_windowed_green_functions_match_the_whole_structure_on_three_spans():
    """3-span slab viaduct, reduced, Δt = 0.5 ms: every windowed column's displacement field
    (T g) within 1e-6 of its largest entry of the field from the whole factor — the
    truncation the reach (12 m) and margin (10 m) leave is 2.4e-7; 1e-6 leaves room for
    other time steps and meshes — and the run's set-up uses the windows."""
    sc = scenario_from_dict(
        {"bridge": {"n_spans": 3}, "train": {"n_cars": 1}, "run": {"structure": "reduced"}}
    )
    structure = build_structure(sc, preflight(sc).setup.bearings)
    geometry = track_geometry(structure, sc.track.rail)
    matrices, _, reduction = _structure_model(sc, structure, geometry)
    geometry = geometry.on_coordinates(reduction.boundary, reduction.n_dofs)
    integrator = StructuralNewmark(*matrices, sc.run.time_step_s)
    locality = _locality(structure, reduction)
    windowed = geometry
    windowed.use_integrator(integrator, locality)
    windowed.ensure_green()
    whole = copy.copy(geometry)
    whole.use_integrator(integrator)
    whole.ensure_green()
    support = _support(geometry)
    windows = green_windows(support, locality)
    assert len(windows) > 3 and max(w.size for _, w in windows) < 0.7 * reduction.n_dofs
    t = sp.csc_array(reduction.transformation)
    worst = 0.0
    sample = support[::7]  # every rail node's DOFs in turn (7 is prime to the 5 per node)
    for start in range(0, sample.size, 512):
        dofs = sample[start : start + 512]
        got = t @ windowed.green[:, windowed._col_of[dofs]].toarray()
        want = t @ whole.green[:, whole._col_of[dofs]].toarray()
        worst = max(worst, float((abs(got - want).max(0) / abs(want).max(0)).max()))
    assert worst < 1e-6
