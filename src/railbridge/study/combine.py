"""The combined study result: every case's summaries (and chosen histories) along ``case``.

Coordinates along ``case``: one per varied parameter (``damage_case``, ``damage_rate``;
``rate_case2``, ``rate_case3``; ``train_speed_km_per_h`` ...), plus ``case_label``,
``case_hash`` and ``case_status`` (``ok`` | ``failed``; a failed case's values are NaN and
its error is in ``case_error``). Values are copied unchanged from the case files, so the
combined file equals the single runs exactly.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from railbridge import __version__
from railbridge.fingerprint import code_fingerprint
from railbridge.outputs import atomic_path
from railbridge.params import scenario_to_toml
from railbridge.study.execute import case_path, cases_folder, failed_path
from railbridge.study.plan import StudyPlan, coordinate_name

__all__ = ["combine_study", "write_combined"]


def _read_needed(path: Path, histories: tuple[str, ...]) -> xr.Dataset:
    """Only the scalar summaries and the chosen histories, loaded.

    The full result (wheel forces over time for every wheel) is ~10 MB for the default
    train; a 40-case study does not need it in memory to be combined.
    """
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        keep = {name for name, var in ds.data_vars.items() if var.dims in ((), ("train",))}
        keep |= set(histories)
        return ds[sorted(keep & set(ds.data_vars))].load()


def _scalars(ds: xr.Dataset) -> dict[str, xr.DataArray]:
    """The case's scalar summaries (the indicator registry's, as its run wrote them), and
    per train those of a run with several (``*_by_train``, ``train_*``: dims ``train``)."""
    return {name: var for name, var in ds.data_vars.items() if var.dims in ((), ("train",))}


def _coordinate(values: list) -> np.ndarray:
    """Numbers stay numbers (int if all are), anything else becomes text."""
    if all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=np.int64)
    if all(isinstance(v, int | float) and not isinstance(v, bool) for v in values):
        return np.asarray(values, dtype=float)
    return np.asarray([str(v) for v in values], dtype=str)


def _stack(arrays: list[np.ndarray | None], template: np.ndarray) -> np.ndarray:
    """Stack along a new first axis; a failed case (None) becomes NaN of the same shape."""
    filler = np.full(template.shape, np.nan)
    return np.stack([filler if a is None else a for a in arrays])


def combine_study(
    plan: StudyPlan, out_dir: str | Path, cases_dir: str | Path | None = None
) -> xr.Dataset:
    """Read every case file of ``plan`` from its case folder and combine them along ``case``.

    The case folder is ``cases_dir``, or ``out_dir/cases`` by default.

    A case without a result file is marked failed (its error read from its
    ``<hash>.failed.txt``, or "not computed"). Histories (``plan.spec.histories``) are kept
    when all finished cases share one time axis; otherwise they are omitted and the
    attribute ``histories_omitted`` says why.

    Raises
    ------
    ValueError
        No case has a result.
    """
    folder = cases_folder(out_dir, cases_dir)
    results: dict[str, xr.Dataset | None] = {}
    errors: dict[str, str] = {}
    for digest in plan.unique_hashes:
        path = case_path(folder, digest)
        if path.exists():
            results[digest] = _read_needed(path, plan.spec.histories)
        else:
            results[digest] = None
            fail = failed_path(folder, digest)
            errors[digest] = fail.read_text("utf-8").strip() if fail.exists() else "not computed"
    done = [ds for ds in results.values() if ds is not None]
    if not done:
        raise ValueError("no case of the study has a result")
    first = done[0]
    per_case = [results[c.hash] for c in plan.cases]

    coords: dict[str, tuple] = {
        "case": ("case", np.arange(1, len(plan.cases) + 1), {"units": "1", "long_name": "case"}),
        "case_label": (
            "case",
            [c.label for c in plan.cases],
            {"units": "1", "long_name": "case label"},
        ),
        "case_hash": (
            "case",
            [c.hash for c in plan.cases],
            {"units": "1", "long_name": "sha256 of railbridge version + resolved scenario TOML"},
        ),
        "case_status": (
            "case",
            ["ok" if ds is not None else "failed" for ds in per_case],
            {"units": "1", "long_name": "case status: ok | failed"},
        ),
        "case_error": (
            "case",
            [errors.get(c.hash, "") for c in plan.cases],
            {"units": "1", "long_name": "one-line error of a failed case"},
        ),
    }
    for path in plan.spec.varied_paths():
        values = [dict(c.values)[path] for c in plan.cases]
        coords[coordinate_name(path)] = (
            "case",
            _coordinate(values),
            _coordinate_attrs(path),
        )
    combined = xr.Dataset(coords=coords)

    first_scalars = _scalars(first)
    for name, template in first_scalars.items():
        column = [None if ds is None else _scalars(ds)[name].values for ds in per_case]
        dims = ("case", *template.dims)  # a study varies the trains' keys, not their number
        combined[name] = (dims, _stack(column, template.values), dict(template.attrs))
    if "train" in first.coords:
        combined = combined.assign_coords(train=first["train"])

    omitted = _add_histories(combined, plan, per_case, first)
    combined.attrs.update(
        railbridge_version=__version__,
        study_name=plan.spec.name,
        study_spec=plan.spec.to_json(),
        base_scenario=scenario_to_toml(plan.base),
        n_unique_runs=len(plan.unique_hashes),
        code_fingerprint=code_fingerprint(),
    )
    if omitted:
        combined.attrs["histories_omitted"] = omitted
    return combined


def _add_histories(
    combined: xr.Dataset, plan: StudyPlan, per_case: list[xr.Dataset | None], first: xr.Dataset
) -> str:
    """Add the chosen histories along ``case``; return why they were omitted ("" if not)."""
    if not plan.spec.histories:
        return ""
    done = [ds for ds in per_case if ds is not None]
    for ds in done:
        for name in plan.spec.histories:
            if ds[name].dims != first[name].dims or any(
                not np.array_equal(ds[d].values, first[d].values) for d in first[name].dims
            ):
                return f"{name}: the cases do not share its coordinates {first[name].dims}"
    for name in plan.spec.histories:
        var = first[name]
        for dim in var.dims:
            if dim not in combined.coords:
                combined.coords[dim] = first[dim]
        column = [None if ds is None else ds[name].values for ds in per_case]
        combined[name] = (("case", *var.dims), _stack(column, var.values), dict(var.attrs))
    return ""


def _coordinate_attrs(path: str) -> dict[str, str]:
    if path.startswith("damage."):
        what = "damage case (seed Table 3)" if path == "damage.case" else "damage rate"
        return {"units": "1", "long_name": f"{what}, study key {path}"}
    # every scenario key carries its SI unit in its name (DESIGN §5)
    return {"units": key_units(path), "long_name": f"scenario key {path}"}


#: The unit a scenario key's name ends with (DESIGN §5), longest suffix first; a key without
#: one is a count, a ratio or a label ("1").
_KEY_UNITS = (
    ("_N_m_per_rad", "N m rad-1"),
    ("_N_s_per_m", "N s m-1"),
    ("_rad_per_s", "rad s-1"),
    ("_kg_per_m3", "kg m-3"),
    ("_km_per_h", "km h-1"),
    ("_N_per_m", "N m-1"),
    ("_kg_per_m", "kg m-1"),
    ("_m_per_s", "m s-1"),
    ("_N23", "m N-2/3"),
    ("_kg_m2", "kg m2"),
    ("_per_m", "m-1"),
    ("_deg", "degree"),
    ("_rad", "rad"),
    ("_kg", "kg"),
    ("_Pa", "Pa"),
    ("_Hz", "Hz"),
    ("_m4", "m4"),
    ("_m3", "m3"),
    ("_m2", "m2"),
    ("_J", "J"),
    ("_N", "N"),
    ("_m", "m"),
    ("_s", "s"),
)


def key_units(path: str) -> str:
    """The units of scenario key ``path`` from its name (``train.speed_km_per_h``: km/h)."""
    key = path.rsplit(".", 1)[-1]
    return next((units for suffix, units in _KEY_UNITS if key.endswith(suffix)), "1")


def write_combined(ds: xr.Dataset, path: str | Path) -> Path:
    """Write the combined study result atomically (NetCDF, h5netcdf)."""
    path = Path(path)
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="h5netcdf")
    return path
