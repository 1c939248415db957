"""Run a scenario end to end: build, check, integrate, compute indicators, label the result.

:func:`run_scenario` is what ``railbridge run`` calls and what a notebook uses::

    from railbridge.params import load_scenario
    from railbridge.solver.run import run_scenario
    ds = run_scenario(load_scenario("my.toml"))

It reads as a pipeline: check and resolve the scenario (:func:`railbridge.solver.preflight.
preflight`, which gives the :class:`~railbridge.solver.setup.Setup`: passage, bearings,
plan) → build the structure → put the train on it (its model's entry in
:data:`railbridge.solver.trains.TRAIN_MODELS`) → simulate → assemble the labelled result
and its indicators (:func:`railbridge.results.assemble_result`, which states its filters in
the result's attrs).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import scipy.sparse as sp
import xarray as xr

from railbridge.fem.parts import NodeKind
from railbridge.indicators import train_verdict_attrs, verdict_attrs, without_not_produced
from railbridge.irregularity.build import RANDOM_SPECTRA, track_irregularity
from railbridge.irregularity.samples import IrregularitySample
from railbridge.modal.craig_bampton import craig_bampton
from railbridge.params import scenario_from_dict
from railbridge.params.scenario import Scenario
from railbridge.results import assemble_result, validity_warnings
from railbridge.solver.multi_train import joined_history, train_span_times, with_trains
from railbridge.solver.passage import Passage
from railbridge.solver.preflight import irregularity_path, preflight
from railbridge.solver.setup import Setup
from railbridge.solver.structural import StructuralNewmark
from railbridge.solver.trains import RunContext
from railbridge.structure.model import Structure, build_structure
from railbridge.structure.track_lines import Locality, track_geometry
from railbridge.vehicle.definitions import vehicle_definition

__all__ = ["run_scenario", "with_vehicle"]

_PROGRESS_EVERY = 500


def _track_irregularity(setup: Setup, track: int) -> IrregularitySample | None:
    """Track ``track``'s irregularity under the paths of the trains that run on it (None:
    smooth, or no train on it): track 1's from ``[irregularity]`` and ``run.seed``, track
    2's with its own seed or profile file (:class:`~railbridge.params.scenario.
    SecondTrackConfig`).

    One train (towards +x): the sample covers its own path, 5 m before and 15 m after, as
    always. Several: it covers every path on the track; a random sample alone is then
    anchored where train 1's path would start on its own (its default start, not one a
    meeting point moved), so that moving a meeting point or another train draws the same
    realisation: the record is periodic and at least four longest wavelengths long
    (:func:`railbridge.irregularity.samples.generate_sample`), and it is made at least as
    long as the paths so that no stretch of track is seen twice.
    """
    scenario, plan, passages = setup.scenario, setup.plan, setup.passages
    on = [p for p in passages if p.track == track]
    if not on:
        return None
    config, seed = scenario.irregularity, scenario.run.seed
    if track == 2:
        second = scenario.second_track
        config = config.model_copy(
            update={
                "file": second.irregularity_file,
                "file_sha256": second.irregularity_file_sha256,
                "defect": (),  # the defects lie on track 1
            }
        )
        seed = scenario.second_track_seed
    if len(passages) == 1 and on[0].direction > 0:  # one train towards +x: its own path
        x0, length = irregularity_path(plan, on[0].axle_offsets_m, on[0].speed_m_per_s)
    else:
        ends = [p.path_m(plan.end_time_s) for p in on]
        lo, hi = min(e[0] for e in ends), max(e[1] for e in ends)
        x0, length = lo - 5.0, hi - lo + 20.0
        if config.spectrum in RANDOM_SPECTRA and not config.defect:
            first = setup.passage
            default = setup.deck.bridge_start_m - scenario.run.lead_in_length_m
            fe_start = setup.track_builder.wheel_start_m(scenario.track, setup.deck)
            if fe_start is not None:
                default = min(default, fe_start)
            x0 = default + float(np.min(first.axle_offsets_m)) - 5.0
            length = max(hi + 15.0 - x0, length)
    return track_irregularity(config, seed=seed, x0_m=x0, length_m=length)


def with_vehicle(scenario: Scenario, vehicle: Any) -> Scenario:
    """``scenario`` with ``[train] vehicle`` replaced by a vehicle object or definition.

    ``vehicle`` is a :class:`~railbridge.vehicle.records.Vehicle`, a
    :class:`~railbridge.vehicle.simple.SprungMass`, a
    :class:`~railbridge.vehicle.simple.MovingForceTrain`, a vehicle-file table (dict), a
    library name, or a formation: a list of (vehicle, count) or (vehicle, count, car length)
    from the front. Objects are stored as their definitions, so the result can re-run the
    case.

    Raises
    ------
    InputError
        A definition the vehicle-file schema refuses.
    """

    def definition(obj: Any) -> Any:
        return obj if isinstance(obj, str | dict) else vehicle_definition(obj)

    data = scenario.model_dump(mode="json", exclude_none=True)
    if isinstance(vehicle, list | tuple):  # a formation: (vehicle, count[, car length]) each
        data["train"]["cars"] = [
            {"vehicle": definition(entry[0]), "count": int(entry[1])}
            | ({"car_length_m": float(entry[2])} if len(entry) > 2 else {})
            for entry in vehicle
        ]
    else:
        data["train"].pop("cars", None)
        data["train"]["vehicle"] = definition(vehicle)
    return scenario_from_dict(data, source="with_vehicle")


def run_scenario(
    scenario: Scenario,
    progress: Callable[[int, int], None] | None = None,
    *,
    structure: Structure | None = None,
    max_memory_bytes: float | None = None,
    vehicle: Any = None,
) -> xr.Dataset:
    """Run ``scenario`` and return the labelled result (DESIGN §5 schema).

    ``progress(step, n_steps)`` is called now and then. ``structure`` may be given to reuse
    one built from the same track, bridge, bearings and damage (for instance one adapted to
    a new speed by :meth:`~railbridge.structure.model.Structure.with_bearing_damping`);
    by default it is built from ``scenario``. ``max_memory_bytes`` caps the estimated peak
    memory (default: :func:`railbridge.cost.memory_limit_bytes`). ``vehicle`` replaces the
    scenario's vehicle by an object built in a script (:func:`with_vehicle`), e.g.
    ``run_scenario(sc, vehicle=MovingForceTrain("one", (0.0,), (170e3,)))``.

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
    if vehicle is not None:
        scenario = with_vehicle(scenario, vehicle)
    setup = preflight(scenario, max_memory_bytes=max_memory_bytes).setup
    if structure is None:
        structure = build_structure(scenario, setup.bearings)
    model, plan = setup.train_model, setup.plan
    passages = setup.passages
    trains = [model.build(scenario, passage, structure) for passage in passages]
    used = {passage.track for passage in passages}
    geometries = [
        track_geometry(structure, scenario.track.rail, k)
        for k in range(1, len(scenario.track_offsets_m) + 1)
    ]
    matrices, observe, reduction = _structure_model(scenario, structure, geometries)
    if reduction is not None:
        geometries = [g.on_coordinates(reduction.boundary, reduction.n_dofs) for g in geometries]
    integrator = StructuralNewmark(
        *matrices,
        scenario.run.time_step_s,
        dense_blocks=reduction.dense_blocks if reduction is not None else (),
    )
    locality = _locality(structure, reduction) if reduction is not None else None
    for k, geometry in enumerate(geometries, start=1):
        geometry.use_integrator(integrator, locality)
        if model.needs_compliance and k in used:
            geometry.ensure_green()

    def report(step: int) -> None:
        if progress is not None and step % _PROGRESS_EVERY == 0:
            progress(step, plan.n_steps)

    context = RunContext(
        scenario=scenario,
        integrator=integrator,
        geometries=tuple(geometries),
        observe=observe,
        fe_range_m=structure.full.wheel_range_m,
        n_steps=plan.n_steps,
        irregularities=tuple(_track_irregularity(setup, k) for k in range(1, len(geometries) + 1)),
        progress=report,
    )
    report(0)  # set-up done
    histories = model.simulate(trains, context)
    result = assemble_result(joined_history(histories), structure, scenario, plan.decimate)
    result = _with_passage_times(result, structure, setup.passage)
    if len(passages) > 1:
        result = with_trains(result, passages, histories, structure)
    not_produced = model.not_produced
    result = without_not_produced(result, scenario.train.model.value, not_produced)
    result.attrs.update(verdict_attrs(result, setup.track_builder.BALLASTED, not_produced))
    result.attrs.update(train_verdict_attrs(result))  # several trains: each one's verdict
    # where the run leaves the model's validity, said in the result and by the command line
    result.attrs["validity_warnings"] = "\n".join(validity_warnings(result))
    if scenario.second_track is not None:  # the seed of track 2's sample, as `seed` is 1's
        result.attrs["second_track_seed"] = int(scenario.second_track_seed)
    result.attrs["structure_model"] = (
        reduction.describe() if reduction is not None else "full: every DOF of the structure"
    )
    return result


def _structure_model(scenario: Scenario, structure: Structure, geometries):
    """The matrices the run integrates, its observation rows and the reduction (None for
    ``[run] structure = "full"``): with ``"reduced"`` the rails (every DOF a contact line
    of ``geometries`` touches: one track's lines, or a list of every track's) stay, the
    rest goes into Craig–Bampton modes up to ``run.reduced_cutoff_frequency_Hz`` plus the
    bearing dampers' shapes (:func:`railbridge.modal.craig_bampton.craig_bampton`)."""
    full = (structure.mass, structure.damping, structure.stiffness)
    if not isinstance(geometries, list | tuple):  # one track's lines
        geometries = [geometries]
    choice = scenario.run.structure
    if choice == "auto":  # reduced on every bridge: each span is its own interior part
        choice = "reduced"
    if choice == "full":
        return full, structure.observation_rows, None
    # the ballasted track's sleepers and ballast blocks stay FE beside the rails: each block
    # on its pads is a local mode near 80–200 Hz, hundreds of them below any useful cut-off
    track_bodies = [structure.group_dofs(kind) for kind in (NodeKind.SLEEPER, NodeKind.BALLAST)]
    # every rail DOF stays (the axial ones too: the rails, continuous over the joints, would
    # otherwise tie all spans into one interior), and so do the piers: each carries the
    # bearings of two spans, which it would join likewise (one dense block growing with the
    # square of the viaduct's length)
    kept = [structure.group_dofs(kind) for kind in (NodeKind.RAIL, NodeKind.PIER)]
    reduction = craig_bampton(
        *full,
        boundary=np.unique(
            np.concatenate([*(g.contact_dofs() for g in geometries), *track_bodies, *kept])
        ),
        cutoff_Hz=scenario.run.reduced_cutoff_frequency_Hz,
        damper_rows=structure.bearing_relative,
    )
    observe = sp.csr_array(structure.observation_rows @ reduction.transformation)
    matrices = (reduction.mass, reduction.damping, reduction.stiffness)
    return matrices, observe, reduction


def _locality(structure: Structure, reduction) -> Locality:
    """Where the reduced coordinates lie along the track: a kept DOF at its node's x, a
    modal coordinate nowhere (NaN); the interior groups as the reduction made them."""
    full_dofs = structure.full.reduction.retained[reduction.boundary]
    dofmap = structure.full.dofmap
    nodes, _ = dofmap.labels(full_dofs)
    x = np.full(reduction.n_dofs, np.nan)
    x[: reduction.boundary.size] = dofmap.coordinates(nodes)[:, 0]
    return Locality(x, reduction.groups)


def _with_passage_times(ds: xr.Dataset, structure: Structure, passage: Passage) -> xr.Dataset:
    """Add when the leading axle enters and the last axle leaves each span (girder ends), so
    histories can be aligned with other tools or measurements."""
    geo = structure.full.geometry
    entry, leave = train_span_times(passage, geo.girder_start_m, geo.girder_end_m)
    ends = ("start", "end") if passage.direction > 0 else ("end", "start")
    ds["span_entry_time"] = xr.DataArray(
        entry,
        dims=("span",),
        attrs={"units": "s", "long_name": f"time the leading axle reaches the girder's {ends[0]}"},
    )
    ds["span_exit_time"] = xr.DataArray(
        leave,
        dims=("span",),
        attrs={"units": "s", "long_name": f"time the last axle leaves the girder's {ends[1]}"},
    )
    ds.attrs["leading_axle_start_m"] = passage.start_m
    return ds
