"""Run a scenario end to end: build, check, integrate, compute indicators, label the result.

:func:`run_scenario` is what ``railbridge run`` calls and what a notebook uses::

    from railbridge.params import load_scenario
    from railbridge.solver.run import run_scenario
    ds = run_scenario(load_scenario("my.toml"))

It reads as a pipeline: build the structure → build the train (its model's entry in
:data:`railbridge.solver.trains.TRAIN_MODELS`) → plan the run → simulate → assemble the
labelled result and its indicators (:func:`railbridge.results.assemble_result`, which
states its filters in the result's attrs).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import xarray as xr

from railbridge.errors import InputError
from railbridge.irregularity import generate_sample
from railbridge.irregularity.samples import IrregularitySample
from railbridge.params.scenario import IrregularitySpectrum, Scenario, TrackModel
from railbridge.results import assemble_result
from railbridge.solver.structural import StructuralNewmark
from railbridge.solver.track_lines import track_geometry
from railbridge.solver.trains import TRAIN_MODELS, RunContext
from railbridge.structure.model import Structure, build_structure

__all__ = ["RunPlan", "plan_run", "run_scenario"]

_PROGRESS_EVERY = 500


@dataclass(frozen=True)
class RunPlan:
    """Times and positions of a run."""

    leading_axle_start_m: float
    end_time_s: float
    n_steps: int
    decimate: int


def plan_run(scenario: Scenario, structure: Structure, axle_offsets: np.ndarray) -> RunPlan:
    """Start position, duration and step count; the train starts clear of the FE window."""
    full = structure.full
    bridge_start = float(full.geometry.girder_start_m[0])
    bridge_end = float(full.geometry.girder_end_m[-1])
    v = scenario.train.speed_m_per_s
    run = scenario.run
    start = bridge_start - run.lead_in_length_m
    if scenario.track.model is not TrackModel.NONE:
        start = min(start, full.wheel_range_m[0])
    train_length = -float(np.min(axle_offsets))
    end = (bridge_end + train_length - start) / v + run.run_out_time_s
    n_steps = math.ceil(end / run.time_step_s)
    decimate = max(1, round(run.output_interval_s / run.time_step_s))
    return RunPlan(start, n_steps * run.time_step_s, n_steps, decimate)


def _check_layout(scenario: Scenario) -> None:
    track = scenario.track
    if track.model is TrackModel.NONE:
        return
    if track.fe_blend_length_m > track.fe_approach_length_m:
        raise InputError(
            f"[track] fe_blend_length_m = {track.fe_blend_length_m} exceeds fe_approach_length_m"
            f" = {track.fe_approach_length_m}; allowed: fe_blend_length_m <= fe_approach_length_m"
        )


def _irregularity(
    scenario: Scenario, plan: RunPlan, axle_offsets: np.ndarray
) -> IrregularitySample | None:
    """The seeded irregularity sample under the whole train's path (None: no spectrum)."""
    if scenario.irregularity.spectrum is IrregularitySpectrum.NONE:
        return None
    x0 = plan.leading_axle_start_m + float(np.min(axle_offsets)) - 5.0
    length = plan.end_time_s * scenario.train.speed_m_per_s - float(np.min(axle_offsets)) + 20.0
    return generate_sample(
        scenario.irregularity.spectrum.value,
        length_m=length,
        seed=scenario.run.seed,
        min_wavelength_m=scenario.irregularity.min_wavelength_m,
        max_wavelength_m=scenario.irregularity.max_wavelength_m,
        x0_m=x0,
    )


def run_scenario(
    scenario: Scenario,
    progress: Callable[[int, int], None] | None = None,
    *,
    structure: Structure | None = None,
) -> xr.Dataset:
    """Run ``scenario`` and return the labelled result (DESIGN §5 schema).

    ``progress(step, n_steps)`` is called now and then. ``structure`` may be given to reuse
    one built from the same track, bridge, bearings and damage (for instance one adapted to
    a new speed by :meth:`~railbridge.structure.model.Structure.with_bearing_damping`);
    by default it is built from ``scenario``.

    Raises
    ------
    InputError
        For a scenario the solver cannot run (time step too large, bad layout).
    NumericalError
        If the integration produces non-finite values (time, step and cause named).

    Examples
    --------
    >>> from railbridge.params import scenario_from_dict
    >>> sc = scenario_from_dict({"train": {"model": "moving_force", "vehicle": "hslm_a1"},
    ...     "track": {"model": "none"}, "irregularity": {"spectrum": "none"},
    ...     "run": {"time_step_s": 2e-3, "output_interval_s": 2e-3}})
    >>> ds = run_scenario(sc)
    >>> round(float(ds.max_midspan_vertical_displacement) * 1e3, 1)  # mm
    1.9
    """
    _check_layout(scenario)
    if structure is None:
        structure = build_structure(scenario)
    model = TRAIN_MODELS[scenario.train.model]
    train = model.build(scenario, structure)
    plan = plan_run(scenario, structure, train.axle_offsets_m)
    integrator = StructuralNewmark(
        structure.mass, structure.damping, structure.stiffness, scenario.run.time_step_s
    )
    geometry = track_geometry(structure, scenario.track.rail)
    geometry.use_integrator(integrator)
    if model.needs_compliance:
        geometry.ensure_green()

    def report(step: int) -> None:
        if progress is not None and step % _PROGRESS_EVERY == 0:
            progress(step, plan.n_steps)

    context = RunContext(
        scenario=scenario,
        integrator=integrator,
        geometry=geometry,
        observe=structure.observation_rows,
        fe_range_m=structure.full.wheel_range_m,
        leading_axle_start_m=plan.leading_axle_start_m,
        n_steps=plan.n_steps,
        irregularity=_irregularity(scenario, plan, train.axle_offsets_m),
        progress=report,
    )
    report(0)  # set-up done
    history = model.simulate(train, context)
    return assemble_result(history, structure, scenario, plan.decimate)
