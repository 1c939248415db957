"""What every validated parameter record shares: strict frozen tables and number types."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["Fraction", "NonNegativeFloat", "PoissonRatio", "PositiveFloat"]

# Shorthands for constrained numbers: they make the allowed range part of the type, so the
# validation error can say what is allowed.
PositiveFloat = Annotated[float, Field(gt=0.0)]
NonNegativeFloat = Annotated[float, Field(ge=0.0)]
PoissonRatio = Annotated[float, Field(ge=0.0, lt=0.5)]
Fraction = Annotated[float, Field(ge=0.0, lt=1.0)]


class _Record(BaseModel):
    """Base of all scenario and vehicle tables: frozen, strict, no unknown keys."""

    # allow_inf_nan=False: every number is finite (issue 12). A NaN or an infinity would pass
    # every range check (NaN compares false, inf is > 0) and fail deep inside the solver.
    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)
