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

from collections.abc import Callable

import numpy as np
import xarray as xr

from railbridge.irregularity import generate_sample
from railbridge.irregularity.samples import IrregularitySample
from railbridge.params.scenario import IrregularitySpectrum, Scenario
from railbridge.results import assemble_result
from railbridge.solver.preflight import RunPlan, plan_run, preflight
from railbridge.solver.structural import StructuralNewmark
from railbridge.solver.track_lines import track_geometry
from railbridge.solver.trains import TRAIN_MODELS, RunContext
from railbridge.structure.model import Structure, build_structure

__all__ = ["run_scenario"]

_PROGRESS_EVERY = 500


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
    max_memory_bytes: float | None = None,
) -> xr.Dataset:
    """Run ``scenario`` and return the labelled result (DESIGN §5 schema).

    ``progress(step, n_steps)`` is called now and then. ``structure`` may be given to reuse
    one built from the same track, bridge, bearings and damage (for instance one adapted to
    a new speed by :meth:`~railbridge.structure.model.Structure.with_bearing_damping`);
    by default it is built from ``scenario``. ``max_memory_bytes`` caps the estimated peak
    memory (default: :func:`railbridge.cost.memory_limit_bytes`).

    Raises
    ------
    InputError
        For a scenario the solver cannot run (:func:`railbridge.solver.preflight.preflight`:
        unknown vehicle, time step too large, bad layout, too much memory), before anything
        is built.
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
    preflight(scenario, max_memory_bytes=max_memory_bytes)
    if structure is None:
        structure = build_structure(scenario)
    model = TRAIN_MODELS[scenario.train.model]
    train = model.build(scenario, structure)
    plan = plan_run(scenario, train.axle_offsets_m)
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
