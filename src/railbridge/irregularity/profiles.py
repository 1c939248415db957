r"""Deterministic track profiles: measured profiles from CSV files and local defects.

**Profile files** (``[irregularity] spectrum = "file"``, ``file = "profile.csv"``) give the
rails as a track recording car reports them: a header row, then one row per position,

=================== ==========================================================
column              meaning (m; positive up for vertical, to the left for lateral)
=================== ==========================================================
``x_m``             position along the track (the bridge's x; strictly increasing)
``vertical_left_m`` vertical profile of the left rail (optional, default 0)
``vertical_right_m`` vertical profile of the right rail (optional)
``lateral_left_m``  lateral position of the left rail (optional)
``lateral_right_m`` lateral position of the right rail (optional)
=================== ==========================================================

at least one of the four rail columns present. The rails become the solver's components
as z_v = (z_L + z_R)/2, c = z_L − z_R, y_a = (y_L + y_R)/2, g = y_L − y_R (module
:mod:`railbridge.irregularity.samples`), each resampled by a not-a-knot cubic spline
(values and slopes), so the wheels follow a profile with a continuous slope, evaluated by
the same cubic-Hermite interpolation as a random sample. The profile is used as given: it is
not filtered to the wavelength window.

**Local defects** (``[[irregularity.defect]]``): a cosine dip or bump of wavelength λ and
depth d starting at x₀ on one or both rails,

.. math:: z(x) = \mp \tfrac{d}{2} \left(1 - \cos \tfrac{2\pi (x - x_0)}{\lambda}\right),
   \qquad x_0 \le x \le x_0 + \lambda,

(− for a dip), the usual local-defect check case (e.g. a dipped joint or a settlement).
Defects add to a random sample or a profile file, or stand alone (``spectrum = "none"``).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import NDArray
from scipy.interpolate import CubicSpline

from railbridge.errors import InputError

__all__ = ["PROFILE_COLUMNS", "Profile", "defect_components", "read_profile"]

PROFILE_COLUMNS = ("vertical_left_m", "vertical_right_m", "lateral_left_m", "lateral_right_m")
_MAX_ROWS = 10_000_000
#: Largest |rail displacement| a profile may give. Track geometry on a high-speed line stays
#: within a few mm (random irregularity) to a few cm (the worst isolated defects the
#: maintenance standards still tolerate before closing a line, e.g. EN 13848-5's
#: immediate-action limits); beyond 5 cm the model's wheel-rail geometry, linearised about
#: the nominal contact with the flange clearance of a few mm laterally, no longer holds,
#: and a value that large is far more likely a unit error (mm given as m) than a track.
MAX_AMPLITUDE_M = 0.05


@dataclass(frozen=True)
class Profile:
    """A measured profile: positions and the four components (vertical, alignment,
    cross-level, gauge) at them, shape (4, n)."""

    x_m: NDArray
    components: NDArray
    path: str

    @property
    def max_spacing_m(self) -> float:
        """Largest distance between consecutive rows."""
        return float(np.max(np.diff(self.x_m)))

    def at(self, x_m: NDArray) -> tuple[NDArray, NDArray]:
        """Components and slopes at ``x_m`` (4, n), zero outside the profile's range."""
        spline = CubicSpline(self.x_m, self.components, axis=1, bc_type="not-a-knot")
        inside = (x_m >= self.x_m[0]) & (x_m <= self.x_m[-1])
        vals = np.zeros((4, x_m.size))
        slopes = np.zeros((4, x_m.size))
        vals[:, inside] = spline(x_m[inside])
        slopes[:, inside] = spline(x_m[inside], 1)
        return vals, slopes


def read_profile(path: str | Path) -> Profile:
    """Read and check a profile CSV file (module docstring).

    Raises
    ------
    InputError
        One line naming the file, the row or column and what is allowed: unknown or missing
        columns, a non-number or non-finite value, fewer than 4 rows, x not strictly
        increasing.
    """
    path = Path(path)
    try:
        with path.open(newline="", encoding="utf-8-sig") as fh:
            reader = csv.reader(fh)
            header = [h.strip() for h in next(reader, [])]
            rows = [row for row in reader if row and any(c.strip() for c in row)]
    except FileNotFoundError:
        raise InputError(f"{path}: profile file not found") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise InputError(f"{path}: cannot read the profile file ({exc})") from None
    allowed = ", ".join(("x_m", *PROFILE_COLUMNS))
    unknown = [h for h in header if h not in ("x_m", *PROFILE_COLUMNS)]
    if "x_m" not in header or unknown or len(set(header)) != len(header) or len(header) < 2:
        raise InputError(
            f"{path}: header {','.join(header) or '<empty>'}; allowed: x_m and at least one of "
            f"the columns {', '.join(PROFILE_COLUMNS)}, each once (columns: {allowed})"
        )
    if len(rows) < 4 or len(rows) > _MAX_ROWS:
        raise InputError(f"{path}: {len(rows)} data rows; allowed: 4 to {_MAX_ROWS:,}")
    data = np.empty((len(rows), len(header)))
    for i, row in enumerate(rows):
        if len(row) != len(header):
            raise InputError(
                f"{path}: row {i + 2} has {len(row)} fields; allowed: {len(header)} ({allowed})"
            )
        for j, cell in enumerate(row):
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise InputError(
                    f"{path}: row {i + 2}, {header[j]} = {cell.strip()!r}; allowed: a finite number"
                )
            data[i, j] = value
    x = data[:, header.index("x_m")]
    steps = np.diff(x)
    if np.any(steps <= 0.0):
        bad = int(np.argmax(steps <= 0.0))
        raise InputError(
            f"{path}: row {bad + 3}, x_m = {x[bad + 1]:g} after {x[bad]:g}; allowed: strictly "
            "increasing x_m"
        )
    for j, name in enumerate(header):
        worst = int(np.argmax(np.abs(data[:, j])))
        if name != "x_m" and abs(data[worst, j]) > MAX_AMPLITUDE_M:
            raise InputError(
                f"{path}: row {worst + 2}, {name} = {data[worst, j]:g} m; allowed: within "
                f"±{MAX_AMPLITUDE_M:g} m (a rail profile in metres; see MAX_AMPLITUDE_M)"
            )
    rails = {
        name: data[:, header.index(name)] if name in header else np.zeros(x.size)
        for name in PROFILE_COLUMNS
    }
    z_l, z_r = rails["vertical_left_m"], rails["vertical_right_m"]
    y_l, y_r = rails["lateral_left_m"], rails["lateral_right_m"]
    components = np.stack([0.5 * (z_l + z_r), 0.5 * (y_l + y_r), z_l - z_r, y_l - y_r])
    return Profile(x_m=x, components=components, path=str(path))


def defect_components(defects, x_m: NDArray) -> tuple[NDArray, NDArray]:
    """Components and slopes (4, n) of cosine dips and bumps at ``x_m`` (module docstring).

    ``defects`` are records with ``kind`` ("dip" | "bump"), ``wavelength_m``, ``depth_m``,
    ``position_m`` (x of the start) and ``rail`` ("both" | "left" | "right").
    """
    vals = np.zeros((4, x_m.size))
    slopes = np.zeros((4, x_m.size))
    for d in defects:
        sign = -1.0 if d.kind == "dip" else 1.0
        s = x_m - d.position_m
        inside = (s >= 0.0) & (s <= d.wavelength_m)
        k = 2.0 * math.pi / d.wavelength_m
        z = np.where(inside, sign * 0.5 * d.depth_m * (1.0 - np.cos(k * s)), 0.0)
        dz = np.where(inside, sign * 0.5 * d.depth_m * k * np.sin(k * s), 0.0)
        # rails → components: vertical (z_L + z_R)/2, cross-level z_L − z_R
        left = 1.0 if d.rail in ("both", "left") else 0.0
        right = 1.0 if d.rail in ("both", "right") else 0.0
        vals[0] += 0.5 * (left + right) * z
        slopes[0] += 0.5 * (left + right) * dz
        vals[2] += (left - right) * z
        slopes[2] += (left - right) * dz
    return vals, slopes
