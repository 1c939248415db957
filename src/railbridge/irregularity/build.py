"""The irregularity a run's wheels follow: a random sample, a profile file, defects, summed.

:func:`track_irregularity` returns one :class:`~railbridge.irregularity.samples.IrregularitySample`
on a regular grid over the wheels' path, whatever its sources, so the solver evaluates it in
one way (cubic Hermite from grid values and exact slopes). With only a random spectrum it is
exactly :func:`~railbridge.irregularity.samples.generate_sample`'s sample, as before.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from railbridge.irregularity.profiles import defect_components, read_profile
from railbridge.irregularity.samples import IrregularitySample, generate_sample
from railbridge.params.scenario import IrregularityConfig, IrregularitySpectrum

__all__ = ["RANDOM_SPECTRA", "track_irregularity"]

RANDOM_SPECTRA = (
    IrregularitySpectrum.GERMAN_LOW,
    IrregularitySpectrum.GERMAN_HIGH,
    IrregularitySpectrum.CHINESE_BALLASTLESS,
)
#: Grid points per defect wavelength (the cosine's curvature is resolved to ~1e-4).
_POINTS_PER_DEFECT = 40


def track_irregularity(
    config: IrregularityConfig, *, seed: int, x0_m: float, length_m: float
) -> IrregularitySample | None:
    """The irregularity over [x0, x0 + length] (None: smooth track)."""
    defects = config.defect
    file = config.spectrum is IrregularitySpectrum.FILE
    random = config.spectrum in RANDOM_SPECTRA
    if not (random or file or defects):
        return None
    if random and not defects:
        return generate_sample(
            config.spectrum.value,
            length_m=length_m,
            seed=seed,
            min_wavelength_m=config.min_wavelength_m,
            max_wavelength_m=config.max_wavelength_m,
            x0_m=x0_m,
        )
    profile = read_profile(config.file) if file else None
    steps = [0.1, config.min_wavelength_m / 10.0]
    steps += [d.wavelength_m / _POINTS_PER_DEFECT for d in defects]
    if profile is not None:
        steps.append(profile.max_spacing_m / 4.0)
    dx = min(steps)
    if random:
        sample = generate_sample(
            config.spectrum.value,
            length_m=length_m,
            seed=seed,
            min_wavelength_m=config.min_wavelength_m,
            max_wavelength_m=config.max_wavelength_m,
            x0_m=x0_m,
            dx_m=dx,
        )
    else:
        n = math.ceil(length_m / dx) + 2
        sample = IrregularitySample(
            x0_m=x0_m,
            dx_m=dx,
            values=np.zeros((4, n)),
            slopes=np.zeros((4, n)),
            spectrum=config.spectrum.value,
            seed=seed,
            min_wavelength_m=config.min_wavelength_m,
            max_wavelength_m=config.max_wavelength_m,
        )
    x = sample.x_m
    values, slopes = sample.values.copy(), sample.slopes.copy()
    if profile is not None:
        v, s = profile.at(x)
        values += v
        slopes += s
    if defects:
        v, s = defect_components(defects, x)
        values += v
        slopes += s
    return replace(sample, values=values, slopes=slopes)
