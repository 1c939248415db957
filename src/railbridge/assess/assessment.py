"""A whole design assessment: trains × speeds on one structure, cached, checked.

:func:`run_assessment` is what ``railbridge assess`` calls:

1. the scenario's structure with the EN 1991-2 Table 6.6 damping for its span and material
   (:func:`assessment_scenario`) unless the user gave one;
2. one task per train (:func:`compute_train`): prepare the engine (once per process), sweep
   the speeds (:func:`railbridge.assess.sweep.sweep_train`); the tasks run in this process
   or on Dask workers (:func:`railbridge.cluster.dask_client`), and each train's
   result is cached in ``OUT/cases/<hash>.nc`` under the hash of the package version, the
   code fingerprint, the structure's scenario, the train and the options (a rerun computes
   only what is missing);
3. the stacked envelopes, the EN checks (:mod:`railbridge.assess.checks`) and the list of
   resonance speeds.
"""

from __future__ import annotations

import functools
import hashlib
import json
import tomllib
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import scipy
import xarray as xr
from scipy.integrate import trapezoid

from railbridge import __version__
from railbridge.assess import en_rules
from railbridge.assess.checks import AssessBasis, assessment_checks, resonance_table
from railbridge.assess.engine import CUTOFF_FACTOR, Engine, prepare, train_case
from railbridge.assess.sweep import SweepOptions, stack_trains, sweep_train
from railbridge.cluster import dask_client
from railbridge.errors import InputError
from railbridge.fingerprint import code_fingerprint
from railbridge.outputs import atomic_path, prepare_out_dir
from railbridge.params import scenario_from_dict, scenario_to_toml
from railbridge.params.scenario import Scenario, TrainModel
from railbridge.params.units import m_per_s
from railbridge.params.vehicle_schema import VehicleKind
from railbridge.solver.setup import refuse_several_trains, resolve
from railbridge.solver.trains import TRAIN_MODELS
from railbridge.structure.build import TRACK_BUILDERS
from railbridge.vehicle.catalog import LIBRARY_NAMES, vehicle_kind
from railbridge.vehicle.simple import HSLM_A

__all__ = [
    "DEFAULT_TRAINS",
    "AssessOptions",
    "Assessment",
    "assess_fingerprint",
    "assessment_scenario",
    "compare_checks",
    "compute_train",
    "intact",
    "lm71_midspan_deflection",
    "run_assessment",
    "train_scenario",
]

#: The trains of an EN 1991-2 §6.4.6.1.1 dynamic analysis for interoperable lines.
DEFAULT_TRAINS: tuple[str, ...] = tuple(f"hslm_a{i}" for i in range(1, 11))
#: Coach length D of the library's HSLM-A trains (EN 1991-2 Table E.4, one home: HSLM_A).
_HSLM_COACH_M = {f"hslm_a{i}": HSLM_A[i][1] for i in HSLM_A}


@dataclass(frozen=True)
class AssessOptions:
    """Choices of an assessment (defaults: ``railbridge assess --help``)."""

    trains: tuple[str, ...] = DEFAULT_TRAINS
    line_speed_km_per_h: float | None = None  # None: the scenario's train speed
    min_speed_km_per_h: float = 144.0  # 40 m/s, EN 1991-2 6.4.6.2(1)
    speed_step_km_per_h: float = 10.0
    refine_step_km_per_h: float = 2.0
    material: en_rules.BridgeMaterial = en_rules.BridgeMaterial.PRESTRESSED_CONCRETE
    damping_ratio: float | None = None  # None: EN Table 6.6 (unless the scenario file sets it)
    interaction_damping: bool = False  # add Δζ of EN 1991-2 eq. (6.13) for spans < 30 m
    maintenance: en_rules.TrackMaintenance = en_rules.TrackMaintenance.CAREFUL  # Φ₂, φ''/2''
    alpha: float = 1.0  # LM71 classification factor
    ballasted: bool | None = None  # None: from track.model
    cutoff_factor: float = CUTOFF_FACTOR
    time_step_s: float | None = None

    def line_speed(self, scenario: Scenario) -> float:
        """Line speed in km/h (the scenario's train speed by default)."""
        v = self.line_speed_km_per_h
        return scenario.train.speed_km_per_h if v is None else v

    def sweep(self, scenario: Scenario) -> SweepOptions:
        """The speed range: min speed to 1.2 × the line speed (EN 1991-2 6.4.6.2(1))."""
        return SweepOptions(
            m_per_s(self.min_speed_km_per_h),
            m_per_s(1.2 * self.line_speed(scenario)),
            m_per_s(self.speed_step_km_per_h),
            m_per_s(self.refine_step_km_per_h),
        )


def assessment_scenario(
    scenario: Scenario, opts: AssessOptions, *, damping_given: bool = False
) -> tuple[Scenario, str]:
    """``scenario`` with the structural damping of the assessment, and where it came from.

    ``opts.damping_ratio`` wins; else the scenario's own if ``damping_given`` (its file
    sets ``bridge.damping_ratio``); else EN 1991-2 Table 6.6 for the span and material,
    plus Δζ of eq. (6.13) with ``interaction_damping``.
    """
    span = scenario.bridge.span_length_m
    if opts.damping_ratio is not None:
        zeta, source = opts.damping_ratio, "given (--damping-ratio)"
    elif damping_given:
        zeta, source = scenario.bridge.damping_ratio, "the scenario's bridge.damping_ratio"
    else:
        zeta = en_rules.en_damping_ratio(opts.material, span)
        source = f"EN 1991-2 Table 6.6, {opts.material.replace('_', ' ')}, L = {span:g} m"
        if opts.interaction_damping:
            dz = en_rules.additional_damping_ratio(span)
            zeta += dz
            source += f", + Δζ = {100 * dz:.3g} % (eq. 6.13)"
    bridge = scenario.bridge.model_copy(update={"damping_ratio": zeta})
    return scenario.model_copy(update={"bridge": bridge}), source


def train_scenario(base: Scenario, train: str) -> Scenario:
    """``base`` running ``train`` (a library name or a vehicle file) as moving forces."""
    data = base.model_dump(mode="json", exclude_none=True)
    data["train"].pop("cars", None)
    data["train"].update(model="moving_force", vehicle=train)
    return scenario_from_dict(data, source=f"--trains {train}", base_dir=Path.cwd())


def _coach_length(train: str, scenario: Scenario) -> float | None:
    """D of a library HSLM-A train (by its name, not a file's); a full vehicle's car
    length; None for a moving-force file (no regular coach length is known)."""
    if train in _HSLM_COACH_M:
        return _HSLM_COACH_M[train]
    kind = vehicle_kind(scenario.train.vehicle)
    return scenario.train.car_length_m if kind is VehicleKind.FULL else None


# one engine per process and structure: a Dask worker builds it for its first train only
@functools.lru_cache(maxsize=2)
def _engine(
    base_toml: str, cutoff_factor: float, time_step_s: float | None, min_speed: float
) -> Engine:
    base = scenario_from_dict(tomllib.loads(base_toml), source="assessment")
    return prepare(
        base,
        cutoff_factor=cutoff_factor,
        time_step_s=time_step_s,
        min_speed_m_per_s=min_speed,
    )


def _engine_for(base_toml: str, opts: AssessOptions) -> Engine:
    return _engine(
        base_toml, opts.cutoff_factor, opts.time_step_s, m_per_s(opts.min_speed_km_per_h)
    )


def compute_train(
    base_toml: str, train_toml: str, label: str, coach: float | None, opts: AssessOptions
) -> xr.Dataset:
    """One train's sweep on the base structure (a Dask task; the engine is built once per
    process). The loop law's reference frequency follows the train: ω = 2π v / D, and the
    speeds v = f₁ D / i are refined; ``coach`` None: the scenario's car length for ω."""
    engine = _engine_for(base_toml, opts)
    sc = scenario_from_dict(tomllib.loads(train_toml), source=f"train {label}")
    setup = resolve(sc)
    car_length = coach if coach is not None else sc.train.car_length_m
    case = train_case(engine, setup.passage, setup.plan, car_length)
    resonances = (
        en_rules.resonance_speeds_m_per_s(engine.band.f1_Hz, coach) if coach is not None else ()
    )
    ds = sweep_train(engine, case, opts.sweep(engine.scenario), resonances=resonances)
    ds.attrs.update(train=label, coach_length_m=np.nan if coach is None else coach)
    return ds


def lm71_midspan_deflection(engine: Engine, alpha: float) -> np.ndarray:
    """α × LM71 static deflection of the deck at mid-span, per span, placed for the largest
    one (:func:`railbridge.assess.en_rules.lm71_midspan_layout`, between the bearings)."""
    model, obs = engine.modal, engine.observations
    geo = engine.structure.full.geometry
    grid = model.grid_x0_m + model.grid_step_m * np.arange(model.static_lines.shape[0])
    deck = model.static_lines[:, obs.blocks["deck"]]
    out = []
    for s, row in enumerate(obs.midspan_deck_row):
        line = -deck[:, row]  # downward positive
        layout = en_rules.lm71_midspan_layout(
            float(geo.entry_bearing_m[s]), float(geo.exit_bearing_m[s]), alpha=alpha
        )
        # linear between grid points, as the trains' loads are spread; 0 off the FE track
        at = functools.partial(np.interp, xp=grid, fp=line, left=0.0, right=0.0)
        w = float(at(layout.axle_positions_m) @ layout.axle_loads_N)
        for seg in layout.udl_segments:
            x = np.linspace(seg.start_m, seg.end_m, 2001)
            w += seg.load_N_per_m * float(trapezoid(at(x), x))
        out.append(w)
    return np.asarray(out)


@dataclass(frozen=True)
class Assessment:
    """Envelopes, checks and the basis of an assessment, with its scenario."""

    scenario: Scenario
    damping_source: str
    envelopes: xr.Dataset
    checks: xr.Dataset
    basis: AssessBasis
    resonances: list[dict]
    engine: Engine


#: Files of ``assess`` that cannot change a sweep's numbers (left out of its fingerprint):
#: the command, the report, the figures and the comparison with coupled runs.
_PRESENTATION = ("cli.py", "report.py", "figures.py", "coupled.py")


@functools.cache
def assess_fingerprint() -> str:
    """sha256 over the run code (:func:`railbridge.fingerprint.code_fingerprint`) and the
    computing files of ``assess``: what a cached train sweep depends on."""
    digest = hashlib.sha256(code_fingerprint().encode())
    for path in sorted(Path(__file__).parent.glob("*.py")):
        if path.name not in _PRESENTATION:
            digest.update(path.name.encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()


#: The options a train's sweep depends on (the others only change the checks).
_SWEEP_OPTIONS = (
    "line_speed_km_per_h",
    "min_speed_km_per_h",
    "speed_step_km_per_h",
    "refine_step_km_per_h",
    "cutoff_factor",
    "time_step_s",
)


def _train_hash(
    base_toml: str, train_toml: str, label: str, coach: float | None, opts: AssessOptions
) -> str:
    """What a train's cached sweep stands for: the versions (the eigen-solvers' libraries
    too), the code, the structure's scenario (damping included), the train and its coach
    length, and the sweep's options."""
    options = asdict(opts)
    text = json.dumps(
        {
            "railbridge": __version__,
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "code": assess_fingerprint(),
            "base": base_toml,
            "train": train_toml,
            "label": label,
            "coach_length_m": coach,
            "options": {k: options[k] for k in _SWEEP_OPTIONS},
        },
        sort_keys=True,
    )
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _cached(path: Path, digest: str) -> xr.Dataset | None:
    if not path.exists():
        return None
    try:
        with xr.open_dataset(path, engine="h5netcdf") as ds:
            if ds.attrs.get("assess_case_hash") == digest:
                return ds.load()
    except (OSError, ValueError, KeyError):  # an unreadable or foreign file: recompute it
        pass
    path.replace(path.with_name(path.name + ".bad"))
    return None


def _run_tasks(tasks: dict, workers: int, scheduler: str | None, done: Callable) -> None:
    """Run ``tasks`` (digest → args of :func:`compute_train`) here or on Dask workers."""
    if workers <= 1 and scheduler is None:
        for digest, args in tasks.items():
            done(digest, compute_train(*args))
        return
    from distributed import as_completed

    with dask_client(workers, scheduler) as client:
        futures = {
            client.submit(compute_train, *args, key=f"railbridge-assess-{d}", pure=False): d
            for d, args in tasks.items()
        }
        for future in as_completed(futures):
            done(futures.pop(future), future.result())
            future.release()


def _basis(engine: Engine, opts: AssessOptions, coach: dict) -> AssessBasis:
    sc = engine.scenario
    spans = np.full(sc.bridge.n_spans, sc.bridge.span_length_m)
    rule = en_rules.maintenance_rule(opts.maintenance)
    f1 = engine.band.f1_Hz
    v_max = m_per_s(1.2 * opts.line_speed(sc))
    ballasted = (
        opts.ballasted if opts.ballasted is not None else TRACK_BUILDERS[sc.track.model].BALLASTED
    )
    return AssessBasis(
        f1_Hz=f1,
        f3_Hz=engine.band.f3_Hz,
        band_max_Hz=engine.band.max_Hz,
        span_length_m=spans,
        ballasted=ballasted,
        line_speed_m_per_s=m_per_s(opts.line_speed(sc)),
        lm71_midspan_deflection_m=lm71_midspan_deflection(engine, opts.alpha),
        dynamic_factor=np.array([rule.dynamic_factor(float(s)) for s in spans]),
        dynamic_factor_name=rule.dynamic_factor_name,
        irregularity_share=np.array(
            [
                en_rules.phi_irregularity(float(s), f1, v_max, maintenance=opts.maintenance)
                for s in spans
            ]
        ),
        irregularity_label=rule.irregularity_label,
        alpha=opts.alpha,
        coach_length_m=coach,
    )


def run_assessment(
    scenario: Scenario,
    opts: AssessOptions,
    out_dir: str | Path,
    *,
    damping_given: bool = False,
    workers: int = 1,
    scheduler: str | None = None,
    on_start: Callable[[int, int], None] | None = None,
    on_done: Callable[[str], None] | None = None,
) -> Assessment:
    """Run (or read from the cache) every train of ``opts`` and check the envelopes.

    ``on_start(n_trains, n_cached)`` is called once, ``on_done(label)`` per train computed.

    Raises
    ------
    InputError
        A train that is not a moving-force or full vehicle, or a bad option.
    """
    refuse_several_trains(scenario, "railbridge assess")
    base, source = assessment_scenario(scenario, opts, damping_given=damping_given)
    base_toml = scenario_to_toml(base)
    trains = {}
    for label in opts.trains:
        sc = train_scenario(base, label)
        kind = vehicle_kind(sc.train.vehicle)
        runs = TRAIN_MODELS[TrainModel.MOVING_FORCE].vehicle_kinds
        if kind is None:
            names = [n for n, k in LIBRARY_NAMES.items() if k in runs]
            raise InputError(
                f"--trains {label}: no such train; allowed: {', '.join(names)}, or a vehicle "
                "file (.toml)"
            )
        if kind not in runs:
            raise InputError(
                f"--trains {label}: a sprung mass is not a train of axle loads; allowed: "
                "HSLM-A names, full vehicles, moving-force vehicle files"
            )
        name = Path(label).stem if label.endswith(".toml") else label
        if name in trains:
            raise InputError(
                f"--trains {label}: a second train named {name!r}; allowed: distinct names "
                "(rename the file)"
            )
        trains[name] = (scenario_to_toml(sc), _coach_length(label, sc))
    out = Path(out_dir)
    folder = out / "cases"
    for path in (out, folder):
        prepare_out_dir(path)
    per_train: dict[str, xr.Dataset] = {}
    tasks, digests = {}, {}
    for label, (text, coach) in trains.items():
        digest = _train_hash(base_toml, text, label, coach, opts)
        digests[digest] = label
        cached = _cached(folder / f"{digest}.nc", digest)
        if cached is not None:
            per_train[label] = cached
        else:
            tasks[digest] = (base_toml, text, label, coach, opts)
    if on_start is not None:
        on_start(len(trains), len(trains) - len(tasks))

    def done(digest: str, ds: xr.Dataset) -> None:
        ds.attrs["assess_case_hash"] = digest
        with atomic_path(folder / f"{digest}.nc") as tmp:
            ds.to_netcdf(tmp, engine="h5netcdf")
        per_train[digests[digest]] = ds
        if on_done is not None:
            on_done(digests[digest])

    _run_tasks(tasks, workers, scheduler, done)
    ordered = {label: per_train[label] for label in trains}
    envelopes = stack_trains(ordered)
    coach = {label: c for label, (_, c) in trains.items()}
    engine = _engine_for(base_toml, opts)
    basis = _basis(engine, opts, coach)
    checks = assessment_checks(envelopes, basis)
    return Assessment(
        base, source, envelopes, checks, basis, resonance_table(envelopes, basis), engine
    )


def intact(scenario: Scenario) -> Scenario:
    """``scenario`` with every bearing damage removed (``--compare-intact``)."""
    return scenario.model_copy(update={"damage": ()})


def compare_checks(damaged: xr.Dataset, intact_checks: xr.Dataset) -> xr.Dataset:
    """The damaged checks with the intact value and margin beside them, and the changes."""
    out = damaged.copy()
    for name in ("value", "margin"):
        out[f"intact_{name}"] = intact_checks[name]
        out[f"{name}_change"] = damaged[name] - intact_checks[name]
        # in each row's check_units, as the check's own value and margin
        out[f"intact_{name}"].attrs.update(
            units="check_units", long_name=f"intact bridge: {damaged[name].attrs['long_name']}"
        )
        out[f"{name}_change"].attrs.update(
            units="check_units", long_name=f"damaged - intact: {damaged[name].attrs['long_name']}"
        )
    out["intact_verdict"] = intact_checks["verdict"]
    out["intact_verdict"].attrs.update(units="1", long_name="intact bridge: check verdict")
    return out
