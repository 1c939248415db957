"""Study specifications: a base scenario plus overrides, combined as a grid or a zip.

A study is a frozen, validated :class:`StudySpec`. It is written as a ``SWEEP.toml`` file
(see ``docs/study.md``)::

    schema_version = 1
    name = "speed-and-damage"          # optional; names the output folder
    base = "my_scenario.toml"          # optional; relative to this file; default: built-in
    mode = "grid"                      # "grid" (every combination) | "zip" (paired lists)

    [base_overrides]                   # applied to every case
    "train.n_cars" = 1

    [parameters]                       # the varied keys, one list each
    "train.speed_km_per_h" = [300, 350]
    "damage.case3.rate" = [0.0, 0.4, 0.8]

or with ``[[axis]]`` tables instead of ``[parameters]`` + ``mode``: the keys inside one
``[[axis]]`` table are zipped (equal lengths) and the axes form a grid.

Keys are dotted scenario paths (``table.key``, ``track.ballast.sleeper_mass_kg``) or damage
keys:

- ``damage.case`` with ``damage.rate`` — single-point damage: the one damage case and its
  rate (the seed's SPD study is ``damage.case = [1..8]`` × ``damage.rate = [0, ..., 0.8]``);
- ``damage.case<N>.rate`` — the rate of damage case N (1..8) on span 1, and
  ``damage.case<N>.span<S>.rate`` on span S (multi-point damage: several such keys).

If the study has any damage key, each case's damage entries *replace* the base scenario's
``[[damage]]`` list; a rate of 0 means "no entry", so the intact case is the same scenario
(the same hash) whichever damage case it belongs to and is computed once.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from railbridge.errors import InputError
from railbridge.params.reading import read_toml
from railbridge.params.scenario import Scenario
from railbridge.results import REQUIRED_VARIABLES

__all__ = [
    "DEFAULT_HISTORIES",
    "PAPER_DAMAGE_RATES",
    "StudySpec",
    "check_path",
    "flatten",
    "load_sweep",
    "mpd_spec",
    "spd_spec",
    "spec_from_dict",
]

#: The seed's damage rates (seed §5.2, Table 4).
PAPER_DAMAGE_RATES: tuple[float, ...] = (0.0, 0.2, 0.4, 0.6, 0.8)
#: Time histories kept in the combined study file by default (small: span x time each).
DEFAULT_HISTORIES: tuple[str, ...] = (
    "bridge_midspan_vertical_displacement",
    "bridge_midspan_vertical_acceleration",
    "bridge_midspan_lateral_displacement",
    "bridge_midspan_lateral_acceleration",
)

Scalar = bool | int | float | str
_DAMAGE_CASE_RE = re.compile(r"^damage\.case([1-8])(?:\.span([1-9][0-9]*))?\.rate$")
_DAMAGE_HELP = (
    "allowed damage keys: damage.case with damage.rate (single-point damage), "
    "damage.case<N>.rate, damage.case<N>.span<S>.rate (N = 1..8, S >= 1)"
)


class StudySpec(BaseModel):
    """A validated study: base scenario, overrides and the varied parameters.

    Attributes
    ----------
    base
        Path of the base scenario TOML (``None``: the built-in default scenario).
    base_overrides
        Dotted path -> value, applied to every case.
    mode, parameters
        The simple form: ``parameters`` maps dotted paths to value lists, combined by
        ``mode`` (``"grid"``: every combination, ``"zip"``: i-th values together).
    axis
        The general form (instead of ``parameters``): a grid over axes, each axis zipping
        its own paths.
    histories
        Result variables (dims ending in ``time``) kept per case in the combined file.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    schema_version: Literal[1]
    name: Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")] = "study"
    base: str | None = None
    base_overrides: dict[str, Scalar] = Field(default_factory=dict)
    mode: Literal["grid", "zip"] | None = None
    parameters: dict[str, Annotated[list[Scalar], Field(min_length=1)]] | None = None
    axis: Annotated[list[dict[str, list[Scalar]]], Field(min_length=1)] | None = None
    histories: tuple[str, ...] = DEFAULT_HISTORIES

    @model_validator(mode="after")
    def _one_form(self) -> StudySpec:
        if (self.parameters is None) == (self.axis is None):
            raise ValueError("give exactly one of [parameters] (with mode) or [[axis]] tables")
        if self.axis is not None and self.mode is not None:
            raise ValueError("mode applies to [parameters] only; [[axis]] tables form a grid")
        if self.parameters is not None and not self.parameters:
            raise ValueError("[parameters] is empty; allowed: at least one varied key")
        for i, table in enumerate(self.axis or ()):
            if not table:
                raise ValueError(f"axis[{i + 1}] is empty; allowed: at least one key")
            lengths = {len(v) for v in table.values()}
            if len(lengths) != 1 or 0 in lengths:
                raise ValueError(
                    f"axis[{i + 1}] zips lists of lengths {sorted(lengths)}; "
                    "allowed: non-empty lists of equal length"
                )
        if self.parameters is not None and self.mode == "zip":
            lengths = {len(v) for v in self.parameters.values()}
            if len(lengths) != 1:
                raise ValueError(
                    f"mode = 'zip' with lists of lengths {sorted(lengths)}; "
                    "allowed: lists of equal length"
                )
        bad = [h for h in self.histories if h not in REQUIRED_VARIABLES]
        if bad:
            raise ValueError(
                f"histories: unknown variable {bad[0]!r}; allowed: "
                + ", ".join(sorted(REQUIRED_VARIABLES))
            )
        return self

    def axes(self) -> tuple[tuple[tuple[str, tuple[Scalar, ...]], ...], ...]:
        """The grid axes; each is a tuple of (path, values) zipped together."""
        if self.axis is not None:
            return tuple(
                tuple((path, tuple(values)) for path, values in table.items())
                for table in self.axis
            )
        assert self.parameters is not None
        items = tuple((path, tuple(values)) for path, values in self.parameters.items())
        if self.mode == "zip":
            return (items,)
        return tuple((item,) for item in items)

    def varied_paths(self) -> tuple[str, ...]:
        """Every varied path, in axis order."""
        return tuple(path for axis in self.axes() for path, _ in axis)

    def to_json(self) -> str:
        """Canonical JSON text of the spec (stored in the combined result)."""
        return json.dumps(self.model_dump(mode="json"), sort_keys=True)


def flatten(table: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested TOML tables -> dotted paths (``{"train": {"n_cars": 1}}`` -> ``train.n_cars``).

    Both spellings of a TOML key, quoted ``"train.n_cars"`` and bare ``train.n_cars``, end
    up as the same path.
    """
    out: dict[str, Any] = {}
    for key, value in table.items():
        path = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            out.update(flatten(value, path))
        else:
            out[path] = value
    return out


def _nested_model(annotation: Any) -> Any:
    """The pydantic record inside an annotation (``X``, ``X | None``), or None for a leaf."""
    candidates = getattr(annotation, "__args__", (annotation,))
    for c in candidates:
        if isinstance(c, type) and issubclass(c, BaseModel):
            return c
    return None


def _entry_model(annotation: Any) -> Any:
    """The record of an array of tables (``tuple[X, ...]``: ``[[trains]]``), or None."""
    if getattr(annotation, "__origin__", None) is not tuple:
        return None
    return _nested_model(annotation.__args__[0])


def check_path(path: str) -> None:
    """Raise InputError (message without file name) if ``path`` is not an overridable key.

    Scenario keys are checked against the :class:`~railbridge.params.scenario.Scenario`
    records; the message names the table's allowed keys.
    """
    if path == "damage" or path.startswith("damage."):
        if path in ("damage.case", "damage.rate") or _DAMAGE_CASE_RE.match(path):
            return
        raise InputError(f"unknown damage key '{path}'; {_DAMAGE_HELP}")
    model: Any = Scenario
    parts = path.split(".")
    entry = None  # the record of an array of tables whose entry number comes next
    for depth, part in enumerate(parts):
        table = ".".join(parts[:depth]) or "top level"
        if entry is not None:  # ``trains.2.speed_km_per_h``: entry 2 of [[trains]]
            if not part.isdigit() or int(part) < 1 or depth == len(parts) - 1:
                raise InputError(
                    f"'{path}': [[{table}]] entries are addressed by number; allowed: "
                    f"'{table}.<N>.<key>' with N = 1, 2, … (keys: "
                    f"{', '.join(sorted(entry.model_fields))})"
                )
            model, entry = entry, None
            continue
        fields = {k: f for k, f in model.model_fields.items() if k not in ("schema_version",)}
        if part not in fields:
            allowed = ", ".join(sorted(fields))
            raise InputError(f"unknown key '{path}'; allowed keys in [{table}]: {allowed}")
        entry = _entry_model(fields[part].annotation) if part != "cars" else None
        if entry is not None:
            continue
        nested = _nested_model(fields[part].annotation)
        last = depth == len(parts) - 1
        if nested is None and not last:
            raise InputError(f"unknown key '{path}': '{'.'.join(parts[: depth + 1])}' is a value")
        if nested is not None and last:
            allowed = ", ".join(sorted(nested.model_fields))
            raise InputError(f"'{path}' is a table; give one of its keys: {allowed}")
        model = nested


def _check_damage_values(path: str, values: Sequence[Any]) -> None:
    for v in values:
        if path == "damage.case":
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= 8:
                raise InputError(f"'{path}' value {v!r}; allowed: integers 1..8 (seed Table 3)")
        elif isinstance(v, bool) or not isinstance(v, int | float) or not 0.0 <= v < 1.0:
            raise InputError(f"'{path}' value {v!r}; allowed: 0 <= rate < 1")


def _check_paths(spec: StudySpec) -> None:
    """Every path known, none given twice, damage keys consistent (messages without file)."""
    varied = spec.varied_paths()
    seen: set[str] = set()
    for path in varied:
        if path in seen:
            raise InputError(f"'{path}' is varied twice; allowed: each key on one axis")
        seen.add(path)
    for path in (*spec.base_overrides, *varied):
        check_path(path)
    both = set(spec.base_overrides) & set(varied)
    if both:
        raise InputError(f"'{sorted(both)[0]}' is both in [base_overrides] and varied")
    everything = {**{p: (v,) for p, v in spec.base_overrides.items()}}
    for axis in spec.axes():
        everything.update(dict(axis))
    for path, values in everything.items():
        if path.startswith("damage."):
            _check_damage_values(path, values)
    if ("damage.case" in everything) != ("damage.rate" in everything):
        raise InputError("'damage.case' and 'damage.rate' go together (single-point damage)")


def _format_spec_error(source: str, exc: ValidationError) -> str:
    err = exc.errors(include_url=False)[0]
    loc = ".".join(str(p) for p in err["loc"])
    if err["type"] == "extra_forbidden":
        allowed = ", ".join(sorted(StudySpec.model_fields))
        return f"{source}: unknown key '{loc}'; allowed keys: {allowed}"
    if err["type"] == "missing":
        return f"{source}: missing key '{loc}'"
    msg = err["msg"].removeprefix("Value error, ")
    return f"{source}: {loc + ': ' if loc else ''}{msg}"


def spec_from_dict(data: Mapping[str, Any], *, source: str = "<study>") -> StudySpec:
    """Validate a study given as nested dicts (as read from TOML); paths are checked too.

    Raises
    ------
    InputError
        One line naming ``source``, the key and what is allowed.
    """
    data = dict(data)
    for key in ("base_overrides", "parameters"):
        if isinstance(data.get(key), Mapping):
            data[key] = flatten(data[key])
    if isinstance(data.get("axis"), list):
        data["axis"] = [flatten(t) if isinstance(t, Mapping) else t for t in data["axis"]]
    try:
        # JSON mode: strict types, yet a TOML array is accepted for a tuple
        spec = StudySpec.model_validate_json(json.dumps(data))
    except ValidationError as exc:
        raise InputError(_format_spec_error(source, exc)) from None
    except TypeError as exc:  # a TOML date/time value: not JSON-serialisable, never valid
        raise InputError(f"{source}: unsupported value ({exc})") from None
    try:
        _check_paths(spec)
    except InputError as exc:
        raise InputError(f"{source}: {exc}") from None
    return spec


def load_sweep(path: str | Path) -> StudySpec:
    """Load a ``SWEEP.toml`` study file; a relative ``base`` is taken relative to the file.

    Raises
    ------
    InputError
        Missing file, TOML syntax error, or a validation error (one line).
    """
    path = Path(path)
    data = read_toml(path, "sweep")
    base = data.get("base")
    if isinstance(base, str) and not Path(base).is_absolute():
        data["base"] = str((path.parent / base).resolve())
    if "name" not in data:
        data["name"] = re.sub(r"[^A-Za-z0-9_.-]", "_", path.stem) or "study"
    return spec_from_dict(data, source=str(path))


def _seed_axis(seeds: Sequence[int] | None) -> dict[str, list[int]]:
    """The ``run.seed`` parameter of a study over track samples (none: the base's seed)."""
    if seeds is None:
        return {}
    if not seeds or len(set(seeds)) != len(seeds):
        raise InputError(
            f"--seeds {','.join(map(str, seeds))}: allowed: distinct seeds, or a count N"
        )
    return {"run.seed": [int(s) for s in seeds]}


def spd_spec(
    *,
    cases: Sequence[int] = tuple(range(1, 9)),
    rates: Sequence[float] = PAPER_DAMAGE_RATES,
    base: str | None = None,
    base_overrides: Mapping[str, Scalar] | None = None,
    seeds: Sequence[int] | None = None,
) -> StudySpec:
    """The seed's single-point damage study (§5.2): every case × every rate, one at a time;
    with ``seeds``, once per irregularity seed (paired statistics: docs/study.md)."""
    return spec_from_dict(
        {
            "schema_version": 1,
            "name": "spd",
            "base": base,
            "base_overrides": dict(base_overrides or {}),
            "mode": "grid",
            "parameters": {
                "damage.case": list(cases),
                "damage.rate": list(rates),
                **_seed_axis(seeds),
            },
        },
        source="study spd",
    )


def mpd_spec(
    *,
    cases: Sequence[int],
    rates: Sequence[float] = PAPER_DAMAGE_RATES,
    base: str | None = None,
    base_overrides: Mapping[str, Scalar] | None = None,
    seeds: Sequence[int] | None = None,
) -> StudySpec:
    """The seed's multi-point damage study (§5.3): a rate grid over two or more cases (and
    the irregularity seeds, with ``seeds``)."""
    if len(cases) < 2 or len(set(cases)) != len(cases):
        raise InputError(
            f"study mpd: --cases {','.join(map(str, cases))}; allowed: two or more "
            "different damage cases 1..8, e.g. --cases 2,3"
        )
    return spec_from_dict(
        {
            "schema_version": 1,
            "name": "mpd_" + "_".join(f"case{c}" for c in cases),
            "base": base,
            "base_overrides": dict(base_overrides or {}),
            "mode": "grid",
            "parameters": {
                **{f"damage.case{c}.rate": list(rates) for c in cases},
                **_seed_axis(seeds),
            },
        },
        source="study mpd",
    )
