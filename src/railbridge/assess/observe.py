"""What a design assessment observes: the deck rows of :mod:`railbridge.modal.observe` with
the twist base and gauge of EN 1990 A2.4.4.2.2 (:mod:`railbridge.assess.en_rules`)."""

from __future__ import annotations

from railbridge.assess.en_rules import TWIST_BASE_M, TWIST_GAUGE_M
from railbridge.modal.observe import Observations, deck_observations
from railbridge.structure.model import Structure

__all__ = ["assessment_observations"]


def assessment_observations(structure: Structure, track_offset_m: float) -> Observations:
    """The observation blocks an assessment reads (:func:`deck_observations`, EN twist)."""
    return deck_observations(
        structure, track_offset_m, twist_base_m=TWIST_BASE_M, gauge_m=TWIST_GAUGE_M
    )
