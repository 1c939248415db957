"""Tables of the bearing-model studies (compute stays in loop/impact/compare).

The tables are written with :func:`railbridge.outputs.write_csv`.
"""

from __future__ import annotations

import pandas as pd
import xarray as xr

__all__ = [
    "compare_summary",
    "impact_summary",
    "loop_summary",
]


def loop_summary(ds: xr.Dataset) -> pd.DataFrame:
    """One row per (law, damage rate): K_d, C, loop area, equivalent loss factor."""
    names = ["stiffness", "damping", "loop_area", "loop_area_closed_form", "equivalent_loss_factor"]
    df = ds[names].to_dataframe().reset_index()  # K_d broadcasts over the laws
    return df.rename(
        columns={
            "stiffness": "stiffness_N_per_m",
            "damping": "damping_N_s_per_m",
            "loop_area": "loop_area_J",
            "loop_area_closed_form": "loop_area_closed_form_J",
        }
    )


def impact_summary(ds: xr.Dataset) -> pd.DataFrame:
    """One row per damage rate: simulated and closed-form frequency and decay."""
    names = [
        "stiffness",
        "damping",
        "damping_ratio",
        "closed_form_frequency_Hz",
        "simulated_frequency_Hz",
        "closed_form_log_decrement",
        "simulated_log_decrement",
        "closed_form_attenuation_rate",
        "simulated_attenuation_rate",
        "simulated_amplitude_ratio",
    ]
    df = ds[names].to_dataframe().reset_index()
    return df.rename(columns={"stiffness": "stiffness_N_per_m", "damping": "damping_N_s_per_m"})


def compare_summary(ds: xr.Dataset) -> pd.DataFrame:
    """One row per damage rate: peak values under each law and their ratio proposed/linear."""
    proposed, linear = (str(v) for v in ds.law.values)
    columns: dict[str, object] = {"damage_rate": ds.damage_rate.values}
    for name, unit in (
        ("displacement_B", "m"),
        ("acceleration_B", "m_per_s2"),
        ("force_A", "N"),
        ("force_C", "N"),
    ):
        peak = ds[f"peak_{name}"]
        columns[f"{name}_{proposed}_{unit}"] = peak.sel(law=proposed).values
        columns[f"{name}_{linear}_{unit}"] = peak.sel(law=linear).values
        columns[f"{name}_ratio"] = (peak.sel(law=proposed) / peak.sel(law=linear)).values
    return pd.DataFrame(columns)
