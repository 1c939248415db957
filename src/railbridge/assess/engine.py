"""One structure's assessment engine: set up once, then one train at one speed in ~0.1 s.

:func:`prepare` builds the scenario's structure (its bridge, track, bearings and damage), the
observation rows (:mod:`railbridge.assess.observe`), the EN deck-acceleration band and the
modal model (:mod:`railbridge.modal.response`). :func:`train_case` and :func:`case_peaks`
then give the peak responses of a moving-force train at a speed; :func:`moving_force_history`
gives the histories a ``railbridge run`` with ``train.model = "moving_force"`` records, for
verification against it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from railbridge.assess.observe import Observations, assessment_observations
from railbridge.bearing import bearing_set
from railbridge.indices.filters import lowpass
from railbridge.modal.response import (
    GRID_STEP_M,
    ModalModel,
    ModalResponse,
    TrainLines,
    modal_model,
)
from railbridge.modal.response import respond as modal_respond
from railbridge.modal.response import train_lines as modal_train_lines
from railbridge.params.scenario import Scenario
from railbridge.results import DECK_FILTER_ORDER, DeckBand, deck_acceleration_band
from railbridge.solver.passage import Passage
from railbridge.solver.setup import RunPlan, resolve
from railbridge.structure.model import Structure, build_structure
from railbridge.structure.track_lines import track_geometry

__all__ = [
    "CUTOFF_FACTOR",
    "DAMPING_KINDS",
    "MIN_SPEED_M_PER_S",
    "STEPS_PER_BAND_PERIOD",
    "Engine",
    "TrainCase",
    "bearing_damping_at",
    "case_for",
    "case_peaks",
    "moving_force_history",
    "prepare",
    "train_case",
]

#: Modes are kept up to CUTOFF_FACTOR × the upper end of the EN band max(30 Hz, 1.5 f₁, f₃):
#: above twice the band the 8th-order deck filter passes less than 0.4 % and the modes
#: answer quasi-statically (the static correction).
CUTOFF_FACTOR = 2.0
#: Time step: this many steps per period of the band's upper frequency (a sampled peak of a
#: sine is then within 1 − cos(π/40) = 0.3 % of the true one).
STEPS_PER_BAND_PERIOD = 40


@dataclass(frozen=True)
class Engine:
    """What one structure's assessment reuses for every train and speed."""

    scenario: Scenario
    structure: Structure
    observations: Observations
    band: DeckBand
    modal: ModalModel
    time_step_s: float
    # memo of bearing damping per reference frequency (a pure function of it; speeds repeat
    # across trains of equal coach length)
    _bearing_cache: dict = field(default_factory=dict, compare=False, repr=False)

    def acceleration_filter(self, qdd: NDArray, dt: float) -> NDArray:
        """The EN deck band's low-pass of ``railbridge run`` (results.assemble_result)."""
        return lowpass(qdd.T, dt, self.band.cutoff_Hz, order=DECK_FILTER_ORDER).T


#: Lowest speed an engine serves by default: EN 1991-2 6.4.6.2(1) starts the sweep at 40 m/s.
MIN_SPEED_M_PER_S = 40.0
#: How the structural damping enters the fast path (:func:`prepare`).
DAMPING_KINDS = ("modal", "rayleigh")


def prepare(
    scenario: Scenario,
    *,
    structure: Structure | None = None,
    cutoff_factor: float = CUTOFF_FACTOR,
    time_step_s: float | None = None,
    damping: str = "modal",
    min_speed_m_per_s: float = MIN_SPEED_M_PER_S,
) -> Engine:
    """Build the engine of ``scenario``'s structure (module docstring).

    Parameters
    ----------
    damping
        ``"modal"`` (the assessment's): ζ = ``bridge.damping_ratio`` on every mode, as EN
        1991-2 §6.4.6.3.1 means it; ``"rayleigh"``: the structure's own Rayleigh damping,
        as ``railbridge run`` integrates it (for comparisons with coupled runs).
    min_speed_m_per_s
        Lowest speed the engine must serve: the influence lines' grid step is made at most
        v_min Δt, so that every speed keeps Δt ≤ ``time_step_s``.

    Raises
    ------
    ValueError
        For an unknown ``damping``.
    """
    if damping not in DAMPING_KINDS:
        raise ValueError(f"damping = {damping!r}; allowed: {', '.join(DAMPING_KINDS)}")
    if structure is None:
        structure = build_structure(scenario)
    band = deck_acceleration_band(structure, "en1990")
    if band is None:  # only for deck_acceleration_filter = "none", which is not asked here
        raise RuntimeError("the EN deck-acceleration band is needed")
    geometry = track_geometry(structure, scenario.track.rail)
    observations = assessment_observations(structure, scenario.bridge.track_offset_m)
    dt = time_step_s if time_step_s is not None else 1.0 / (STEPS_PER_BAND_PERIOD * band.max_Hz)
    modal = modal_model(
        structure,
        geometry,
        observations,
        cutoff_factor * band.max_Hz,
        grid_step_m=min(GRID_STEP_M, min_speed_m_per_s * dt),
        modal_damping_ratio=scenario.bridge.damping_ratio if damping == "modal" else None,
    )
    return Engine(scenario, structure, observations, band, modal, dt)


def bearing_damping_at(engine: Engine, speed_m_per_s: float, car_length_m: float) -> NDArray:
    """Bearing damping per spring for a train of cars ``car_length_m`` long at a speed.

    The loop law's reference frequency ω = 2π v / L_car (``car_passage``) changes with the
    speed and the train; a ``fixed`` ω or another law gives the structure's own values.
    """
    sc = engine.scenario
    key = (float(speed_m_per_s), float(car_length_m))
    if key not in engine._bearing_cache:
        bearings = bearing_set(sc.bearings, sc.bridge, sc.damage, speed_m_per_s, car_length_m)
        engine._bearing_cache[key] = bearings.damping_N_s_per_m
    return engine._bearing_cache[key]


@dataclass(frozen=True)
class TrainCase:
    """A moving-force train prepared on an engine: its lines, the distance its front
    travels until the last axle has left the last girder, and its static peaks."""

    passage: Passage
    car_length_m: float
    lines: TrainLines
    travel_m: float
    static_peaks: dict[str, NDArray]

    def end_time_s(self, engine: Engine, speed_m_per_s: float) -> float:
        """The run's duration at a speed: the travel, then the scenario's run-out time."""
        return self.travel_m / speed_m_per_s + engine.scenario.run.run_out_time_s


def train_case(engine: Engine, passage: Passage, plan: RunPlan, car_length_m: float) -> TrainCase:
    """Correlate the passage's axles with the engine's lines; its static peaks come with it.

    Start and travel are those of the resolved run (:func:`railbridge.solver.setup.resolve`:
    start clear of the FE track; end when the last axle has left the bridge, on a whole
    step), planned once: the travel is the same at every speed.
    """
    travel = (plan.end_time_s - engine.scenario.run.run_out_time_s) * passage.speed_m_per_s
    start = passage.start_m
    lines = modal_train_lines(engine.modal, passage.axle_offsets_m, passage.axle_loads_N, start)
    obs = engine.observations
    mid = lines.static[:, obs.blocks["deck"]][:, obs.midspan_deck_row]
    static = {"midspan_deflection": np.max(-mid, axis=0)}  # downward positive, per span
    return TrainCase(passage, car_length_m, lines, travel, static)


def case_for(engine: Engine, scenario: Scenario, car_length_m: float | None = None) -> TrainCase:
    """The case of ``scenario``'s own train (resolved: :func:`railbridge.solver.setup.
    resolve`) on the engine; ``car_length_m`` for the loop law, default the scenario's."""
    setup = resolve(scenario)
    length = scenario.train.car_length_m if car_length_m is None else car_length_m
    return train_case(engine, setup.passage, setup.plan, length)


def _per_span(values: NDArray, span: NDArray, reduce) -> NDArray:
    """Reduce (n_t, n_rows) over time and over the rows of each span → (n_spans,)."""
    peak = reduce(values, axis=0)
    return np.array([reduce(peak[span == s]) for s in range(int(span.max()) + 1)])


def response(
    engine: Engine, case: TrainCase, speed_m_per_s: float
) -> tuple[ModalResponse, NDArray]:
    """The modal response of ``case`` at ``speed_m_per_s`` (filtered q̈ for the deck band)
    and the bearing damping it was computed with (one per spring)."""
    damping = bearing_damping_at(engine, speed_m_per_s, case.car_length_m)
    r = modal_respond(
        engine.modal,
        case.lines,
        speed_m_per_s,
        time_step_s=engine.time_step_s,
        end_time_s=case.end_time_s(engine, speed_m_per_s),
        bearing_damping_N_s_per_m=damping,
        acceleration_filter=engine.acceleration_filter,
    )
    return r, damping


def _bearing_force(engine: Engine, r: ModalResponse, damping: NDArray) -> NDArray:
    """K d + C ḋ of every bearing spring (n_t, n_springs), with this speed's damping (the
    structure's :meth:`~railbridge.structure.model.Structure.bearing_forces_from_relative`
    holds its own)."""
    rows = engine.observations.blocks["bearing"]
    k = engine.structure.full.bearings.springs.stiffness_N_per_m
    return r.displacement(rows) * k + r.velocity(rows) * damping


def case_peaks(engine: Engine, case: TrainCase, speed_m_per_s: float) -> dict[str, NDArray]:
    """Peak responses of ``case`` at one speed (the envelope entries of a sweep).

    ``deck_acceleration`` (n_spans): max |a| over the span's deck rows at the track, in the
    EN band; ``deck_deflection`` / ``midspan_deflection`` (n_spans): largest downward
    displacement of the deck at the track (anywhere / at mid-span); ``twist`` (scalar, and
    ``twist_x_m`` its window start); ``end_rotation`` (n_spans); ``bearing_force_min`` /
    ``_max`` (n_springs): extremes of the *total* bearing force, own weight included.
    """
    r, damping = response(engine, case, speed_m_per_s)
    obs, s = engine.observations, engine.structure
    deck = r.displacement(obs.blocks["deck"])
    acc = r.acceleration(obs.blocks["deck"])
    twist = np.abs(r.displacement(obs.blocks["twist"])).max(axis=0)
    ends = np.abs(r.displacement(obs.blocks["end_rotation"])).max(axis=0)
    # own weight: a static state, so K d alone
    dead = engine.modal.dead_load[obs.blocks["bearing"]] * s.full.bearings.springs.stiffness_N_per_m
    force = dead + _bearing_force(engine, r, damping)
    n_spans = s.midspan_vertical_dof.size
    return {
        "deck_acceleration": _per_span(np.abs(acc), obs.deck_span, np.max),
        "deck_deflection": _per_span(-deck, obs.deck_span, np.max),
        "midspan_deflection": np.max(-deck[:, obs.midspan_deck_row], axis=0),
        "twist": np.array(twist.max()),
        "twist_x_m": np.array(obs.twist_x_m[int(np.argmax(twist))]),
        "end_rotation": np.array([ends[obs.end_span == k].max() for k in range(n_spans)]),
        "bearing_force_min": force.min(axis=0),
        "bearing_force_max": force.max(axis=0),
    }


def moving_force_history(engine: Engine, case: TrainCase, speed_m_per_s: float) -> dict:
    """Histories as a moving-force ``railbridge run`` records them: mid-span u_z and the
    EN-band acceleration per span, and the bearing forces K d + C ḋ (without own weight)."""
    r, damping = response(engine, case, speed_m_per_s)
    mid = engine.observations.blocks["midspan_vertical"]
    return {
        "time_s": r.time_s,
        "midspan_displacement": r.displacement(mid),
        "midspan_acceleration": r.acceleration(mid),
        "bearing_force": _bearing_force(engine, r, damping),
    }
