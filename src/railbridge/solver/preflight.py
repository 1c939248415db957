"""Checks and estimates of a run that need no structure and no time stepping.

:func:`preflight` is called by ``railbridge scenario check``, by ``railbridge run`` and by
:func:`railbridge.solver.run.run_scenario` before anything is built, so that a scenario
the solver cannot run is refused in a fraction of a second and not after the set-up. It
resolves the scenario (:func:`railbridge.solver.setup.resolve`: the vehicle's kind suits
the train model, the vehicle objects build) and then asks each table entry what it alone
knows, without branching on a model:

* the track builder (:class:`railbridge.track.builder.TrackBuilder`): its layout
  (``check``), its size (``estimate_dofs``);
* the train model (:data:`railbridge.solver.trains.TRAIN_MODELS`): its time-step limit
  (``check_time_step``), whether it follows profiles and defects, how many records it
  keeps and whether it needs the track's Green's functions (memory);
* the cost: steps, structural DOFs and peak memory (:func:`estimate_run`), refused beyond
  a memory limit (:func:`railbridge.cost.check_memory`).

The start position, duration and step count come from the resolved passage, so the run
uses the very plan its check estimated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from railbridge.bridge.builder import pier_node_count
from railbridge.cost import check_memory
from railbridge.errors import InputError
from railbridge.irregularity.profiles import read_profile
from railbridge.params.scenario import IrregularitySpectrum, Scenario
from railbridge.solver.setup import RunPlan, Setup, deck_line, resolve
from railbridge.structure.build import TRACK_BUILDERS

__all__ = [
    "RunEstimate",
    "check_irregularity",
    "check_structure_size",
    "estimate_run",
    "irregularity_path",
    "preflight",
]

# Memory model of a run, measured on the default run (12,012 DOF, 2026-12-16): ≈ 250 MB
# for the interpreter, NumPy, SciPy and the compiled kernels, ≈ 40 kB per structural DOF
# for the factor and the Green's columns (none for moving forces), and three copies of the
# per-step history (record, filter, output). It is a guard against orders of magnitude,
# not a forecast to the megabyte.
_BASE_BYTES = 250e6
_GREEN_BYTES_PER_DOF = 40e3
_MATRIX_BYTES_PER_DOF = 3e3
_HISTORY_COPIES = 3
# The eigen-solve for the Rayleigh modes holds ≈ 6 vectors per mode searched (50 slab spans:
# 7.0 GB measured for the build, 7.4 GB estimated).
_EIGEN_VECTORS_PER_MODE = 6


@dataclass(frozen=True)
class RunEstimate:
    """What a run will cost, estimated before anything is built; the resolved set-up."""

    setup: Setup
    n_dofs: int  # structural DOFs (estimate)
    n_recorded: int  # numbers recorded per integration step
    memory_bytes: float  # peak memory (estimate)

    @property
    def plan(self) -> RunPlan:
        """The run's plan (:class:`railbridge.solver.setup.RunPlan`)."""
        return self.setup.plan


def irregularity_path(
    plan: RunPlan, axle_offsets_m: NDArray, speed_m_per_s: float
) -> tuple[float, float]:
    """(x0, length) of the track the wheels travel, with 5 m before and 15 m after."""
    x0 = plan.leading_axle_start_m + float(np.min(axle_offsets_m)) - 5.0
    length = plan.end_time_s * speed_m_per_s - float(np.min(axle_offsets_m)) + 20.0
    return x0, length


def check_irregularity(setup: Setup) -> None:
    """Refuse a profile file or defects the run cannot use (one line, exit status 2).

    A profile file must read (:func:`railbridge.irregularity.profiles.read_profile`), cover
    every wheel's path (from the last axle's start to the leading axle's end) and be sampled
    at least 4 times per ``min_wavelength_m``, the shortest wave the run is meant to carry.
    Profiles and defects need a train model with wheel–rail contact.
    """
    scenario, plan = setup.scenario, setup.plan
    irr = scenario.irregularity
    file = irr.spectrum is IrregularitySpectrum.FILE
    if not (file or irr.defect):
        return
    if not setup.train_model.wheel_rail_contact:
        raise InputError(
            f"[irregularity] a profile file or defects need train.model = 'full' (the "
            f"{scenario.train.model.value!r} model has no wheel-rail contact to follow them)"
        )
    if irr.defect and not any(p.track == 1 for p in setup.passages):
        raise InputError(
            "[[irregularity.defect]] lie on track 1, but no train runs on it; allowed: "
            "defects with a train on track 1 (train.track = 1 or a [[trains]] entry)"
        )
    if not file:
        return
    passages = setup.passages
    files = [(1, irr.file)]
    if scenario.second_track is not None:
        files.append((2, scenario.second_track.irregularity_file))
    for track, file in files:
        on = [p for p in passages if p.track == track]
        if not on:
            continue
        profile = read_profile(file)
        ends = [p.path_m(plan.end_time_s) for p in on]
        lo, hi = min(e[0] for e in ends), max(e[1] for e in ends)
        if profile.x_m[0] > lo or profile.x_m[-1] < hi:
            raise InputError(
                f"{file}: the profile covers x = {profile.x_m[0]:g} … {profile.x_m[-1]:g} m; "
                f"allowed: at least {lo:.6g} … {hi:.6g} m, the wheels' path in this run"
            )
        if profile.max_spacing_m > irr.min_wavelength_m / 4.0:
            raise InputError(
                f"{file}: rows up to {profile.max_spacing_m:g} m apart; allowed: at most "
                f"{irr.min_wavelength_m / 4.0:g} m, a quarter of irregularity.min_wavelength_m"
                f" = {irr.min_wavelength_m:g} m (the shortest wave the run is to carry)"
            )


def _estimated_dofs(scenario: Scenario) -> int:
    """Structural DOFs from the scenario's geometry (the track builder's estimate)."""
    builder = TRACK_BUILDERS[scenario.track.model]
    bridge = scenario.bridge
    one = builder.estimate_dofs(
        scenario.track, bridge, deck_line(scenario), pier_node_count(bridge)
    )
    # a second track repeats the track's share; the girders' and piers' (a few hundred DOFs)
    # are counted twice, on the safe side
    return one * len(scenario.track_offsets_m)


def _structure_bytes(scenario: Scenario, n_dofs: int) -> float:
    """Memory of the build: the matrices and the Rayleigh-mode eigen-solve (6N + 10 modes)."""
    n_modes = 6 * scenario.bridge.n_spans + 10
    return _MATRIX_BYTES_PER_DOF * n_dofs + 8.0 * _EIGEN_VECTORS_PER_MODE * n_modes * n_dofs


def estimate_run(setup: Setup) -> RunEstimate:
    """Steps, structural DOFs, numbers recorded per step and peak memory of a run."""
    scenario, entry = setup.scenario, setup.train_model
    n_dofs = _estimated_dofs(scenario)
    n_observed = 10 * scenario.bridge.n_spans  # 2 mid-span rows and 8 bearing rows a span
    passages = setup.passages
    n_wheels = sum(2 * p.axle_offsets_m.size for p in passages)
    n_cars = sum(p.n_cars if entry.records_cars else 1 for p in passages)
    n_recorded = 1 + 3 * n_observed + 2 * n_wheels + 4 * n_cars
    per_dof = _MATRIX_BYTES_PER_DOF + (_GREEN_BYTES_PER_DOF if entry.needs_compliance else 0.0)
    memory = (
        _BASE_BYTES
        + per_dof * n_dofs
        + _HISTORY_COPIES * 8.0 * float(setup.plan.n_steps) * n_recorded
    )
    return RunEstimate(setup, n_dofs, n_recorded, memory)


def preflight(scenario: Scenario, *, max_memory_bytes: float | None = None) -> RunEstimate:
    """Every check of a run that needs no structure (module docstring); its estimate.

    Raises
    ------
    InputError
        A vehicle the model does not know, a bad layout, a time step too large, or a run
        that would need more memory than ``max_memory_bytes`` (default:
        :func:`railbridge.cost.memory_limit_bytes`).
    """
    setup = resolve(scenario)
    setup.track_builder.check(scenario.track)
    for passage in setup.passages:  # each train's vehicle and speed
        setup.train_model.check_time_step(scenario, passage, setup.track_builder)
    estimate = estimate_run(setup)
    check_irregularity(setup)
    check_memory(
        f"this run ({setup.plan.n_steps:,} steps of {scenario.run.time_step_s:g} s, "
        f"≈ {estimate.n_dofs:,} structural DOFs)",
        estimate.memory_bytes,
        max_memory_bytes,
        advice="lower the run's duration or raise time_step_s, or raise the limit "
        "(railbridge run --max-memory)",
    )
    return estimate


def check_structure_size(scenario: Scenario, *, max_memory_bytes: float | None = None) -> int:
    """Refuse a structure too large to build (``railbridge modes``); its estimated DOFs."""
    n_dofs = _estimated_dofs(scenario)
    check_memory(
        f"this structure (≈ {n_dofs:,} DOFs)",
        _BASE_BYTES + _structure_bytes(scenario, n_dofs),
        max_memory_bytes,
        advice="raise track.rail_element_length_m or lower bridge.n_spans",
    )
    return n_dofs
