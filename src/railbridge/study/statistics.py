r"""Statistics over track samples: means and 95 % intervals per study cell, paired effects.

A study with the irregularity seed as an axis (``run.seed``, coordinate ``run_seed``) holds,
per *cell* (one value of every other varied parameter), one run per seed. Every indicator is
a random variable over track samples; what a study can claim is its mean and an interval.

* :func:`t_interval` — mean and the half-width of the two-sided Student-t interval,

  .. math:: \bar y \pm t_{1-(1-c)/2,\;n-1}\, s / \sqrt{n},

  s the sample standard deviation (ddof = 1), exact for normal samples (Student 1908) and a
  good approximation for the means of the study's indicators.
* :func:`cell_statistics` — per cell and indicator: the per-seed values, their mean and
  interval.
* :func:`paired_changes` — per damaged cell: the relative change against the intact run *of
  the same seed*, δ_s = y(cell, s) / y(intact, s) − 1, and the interval of its mean. Pairing
  cancels what the track sample does to both runs, so the interval is that of the damage
  effect alone; an effect whose interval contains 0 is not significant at that level.
"""

from __future__ import annotations

import warnings

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray
from scipy import stats

__all__ = [
    "CONFIDENCE",
    "SEED_COORD",
    "cell_keys",
    "cell_statistics",
    "has_seeds",
    "paired_changes",
    "t_interval",
]

#: Coordinate of the irregularity seed in a combined study (the path ``run.seed``).
SEED_COORD = "run_seed"
#: Confidence level of every interval a study reports.
CONFIDENCE = 0.95


def t_interval(
    samples: ArrayLike, axis: int = -1, confidence: float = CONFIDENCE
) -> tuple[NDArray, NDArray, NDArray]:
    """(mean, half-width, n) of the Student-t interval of the mean along ``axis``.

    NaN samples (failed runs) are left out; fewer than 2 samples give a NaN half-width.
    """
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence = {confidence}: allowed: 0 < confidence < 1")
    y = np.asarray(samples, dtype=float)
    n = np.sum(np.isfinite(y), axis=axis)
    # all-NaN cells (every run failed) and single runs give NaN, not warnings
    with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(y, axis=axis)
        sd = np.nanstd(y, axis=axis, ddof=1)
    t = stats.t.ppf(0.5 + 0.5 * confidence, np.maximum(n - 1, 1))
    half = np.where(n >= 2, t * sd / np.sqrt(np.maximum(n, 1)), np.nan)
    return mean, half, n


def has_seeds(ds: xr.Dataset) -> bool:
    """True if the study varies the irregularity seed."""
    return SEED_COORD in ds.coords and ds[SEED_COORD].dims == ("case",)


def cell_keys(ds: xr.Dataset, params: list[str]) -> tuple[list[tuple], NDArray]:
    """The distinct cells (tuples of the non-seed ``params``) and each case's cell index."""
    others = [p for p in params if p != SEED_COORD]
    keys = list(zip(*(ds[p].values.tolist() for p in others), strict=True))
    if not others:
        keys = [()] * ds.sizes["case"]
    cells = list(dict.fromkeys(keys))
    index = {k: i for i, k in enumerate(cells)}
    return cells, np.array([index[k] for k in keys], dtype=np.int64)


def _by_cell(values: NDArray, cell: NDArray, seed: NDArray) -> tuple[NDArray, NDArray]:
    """(n_cells, n_seeds) array of ``values`` (NaN where a cell lacks a seed) and the seeds."""
    seeds = np.unique(seed)
    out = np.full((int(cell.max()) + 1, seeds.size), np.nan)
    out[cell, np.searchsorted(seeds, seed)] = values
    return out, seeds


def cell_statistics(ds: xr.Dataset, params: list[str], variables: list[str]) -> xr.Dataset:
    """Per cell (dim ``cell``, its parameters as coordinates) and seed (dim ``seed``): every
    variable's per-seed values, and its ``*_mean`` and ``*_half_width`` over the seeds."""
    cells, cell = cell_keys(ds, params)
    seed = ds[SEED_COORD].values
    others = [p for p in params if p != SEED_COORD]
    coords = {p: ("cell", [c[i] for c in cells], dict(ds[p].attrs)) for i, p in enumerate(others)}
    ok = ds.case_status.values == "ok" if "case_status" in ds else np.ones(seed.size, bool)
    finished, seeds = _by_cell(ok.astype(float), cell, seed)
    out = xr.Dataset(
        {
            "n_seeds": (
                "cell",
                np.nansum(finished, axis=1).astype(np.int64),
                {"units": "1", "long_name": "finished runs (seeds)"},
            )
        },
        coords={
            "cell": (
                "cell",
                np.arange(len(cells)),
                {"units": "1", "long_name": "study cell: one value of every non-seed parameter"},
            ),
            **coords,
            "seed": ("seed", seeds, {"units": "1", "long_name": "seed"}),
        },
    )
    for var in variables:
        values = np.where(ok, np.asarray(ds[var].values, dtype=float), np.nan)
        table, _ = _by_cell(values, cell, seed)
        mean, half, _ = t_interval(table, axis=1)
        attrs = dict(ds[var].attrs)
        out[var] = (("cell", "seed"), table, attrs)
        out[f"{var}_mean"] = ("cell", mean, attrs | {"long_name": f"mean over seeds: {var}"})
        out[f"{var}_half_width"] = (
            "cell",
            half,
            attrs | {"long_name": f"half-width of the {CONFIDENCE:.0%} interval of the mean"},
        )
    out.attrs["confidence"] = CONFIDENCE
    return out


def paired_changes(
    changes: NDArray, cell: NDArray, seed: NDArray
) -> tuple[NDArray, NDArray, NDArray, NDArray, NDArray]:
    """Mean, half-width, low, high and significance of per-seed relative changes per cell.

    ``changes`` are the per-case relative changes against the intact run of the same seed
    (:func:`railbridge.study.report.sensitivity` pairs them so); the interval is that of the
    mean of the paired changes. ``significant``: the interval excludes 0.
    """
    table, _ = _by_cell(np.asarray(changes, dtype=float), cell, seed)
    mean, half, _ = t_interval(table, axis=1)
    lo, hi = mean - half, mean + half
    significant = np.isfinite(half) & ((lo > 0.0) | (hi < 0.0))
    return mean, half, lo, hi, significant
