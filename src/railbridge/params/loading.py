"""Reading, merging, validating and writing scenario TOML files.

The built-in ``default_scenario.toml`` is the single source of default values. A user file is
deep-merged over it (tables merge key by key, arrays such as ``[[damage]]`` replace the default
array whole) and the result is validated strictly into a frozen :class:`Scenario`. Any problem
becomes one :class:`~railbridge.errors.InputError` line naming the file, the key, the value and
what is allowed.
"""

from __future__ import annotations

import hashlib
import json
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Any

import tomli_w
from pydantic import ValidationError

from railbridge.errors import InputError
from railbridge.outputs import note_input
from railbridge.params.reading import error_line, read_toml
from railbridge.params.scenario import Scenario
from railbridge.params.vehicle_schema import load_vehicle_file, vehicle_spec_from_dict

__all__ = [
    "default_scenario",
    "default_scenario_text",
    "load_scenario",
    "scenario_from_dict",
    "scenario_to_toml",
]

_DEFAULT_RESOURCE = "default_scenario.toml"


#: ``railbridge scenario default --track ballasted``: the lines that differ from the default
#: (ballasted track; German low-interference irregularity over 2-120 m, the spectrum of
#: ballasted track).
_BALLASTED_LINES = {
    'model = "slab"  ': 'model = "ballasted"',
    'spectrum = "chinese_ballastless"': 'spectrum = "german_low"',
    "max_wavelength_m = 200.0": "max_wavelength_m = 120.0",
}


#: ``railbridge scenario default --double-track``: the tables added to the default.
_DOUBLE_TRACK = """
# Double-track deck (railbridge scenario default --double-track): the seed's girder carries
# a second track at the girder's other side, and a second train meets train 1 on it. Train 1
# is [train] above (track 1, towards +x); further trains are [[trains]] entries, which take
# the model and contact keys of [train] and, unless they say, its formation and speed.
[second_track]
offset_m = -2.5                   # track 2's centre to the right (-y) of the girder axis
# irregularity_seed = 7           # its own irregularity sample; absent: derived from run.seed

[[trains]]
track = 2                         # the train runs on track 2
direction = "-x"                  # towards -x: it enters the bridge by the last girder's end
meet_at_m = 16.3                  # the leading axles meet at mid-span (x = 0: the girder start)
# speed_km_per_h = 300.0          # default: [train]'s; also vehicle, n_cars, car_length_m
# start_m = 300.0                 # instead of meet_at_m: its leading axle's x at t = 0
"""


def default_scenario_text(track: str = "slab", *, double_track: bool = False) -> str:
    """The commented built-in default scenario, as printed by ``railbridge scenario default``.

    ``track = "ballasted"`` gives the same case on ballasted track with the German
    low-interference spectrum over 2-120 m (``scenario default --track ballasted``);
    ``double_track`` adds a second track and a second train meeting train 1 at mid-span
    (``--double-track``).
    """
    text = _default_text(track)
    return text + _DOUBLE_TRACK if double_track else text


def _default_text(track: str) -> str:
    text = resources.files("railbridge.params").joinpath(_DEFAULT_RESOURCE).read_text("utf-8")
    if track == "slab":
        return text
    if track != "ballasted":
        raise InputError(f"--track {track!r}; allowed: slab, ballasted")
    lines = text.splitlines(keepends=True)
    for old, new in _BALLASTED_LINES.items():
        hits = [i for i, line in enumerate(lines) if line.startswith(old)]
        assert len(hits) == 1, old  # the default file and this table must agree
        line = lines[hits[0]]
        lines[hits[0]] = f"{new:<34}{line[line.index('#') :]}" if "#" in line else new + "\n"
    header = "# Ballasted-track variant (railbridge scenario default --track ballasted).\n"
    return header + "".join(lines)


def _default_dict() -> dict[str, Any]:
    return tomllib.loads(default_scenario_text())


def default_scenario() -> Scenario:
    """The built-in default scenario (the seed paper's case, no damage)."""
    return scenario_from_dict({}, source="<default>")


def _deep_merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """Merge ``override`` over ``base``: tables key by key, everything else replaced."""
    merged = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = _deep_merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def _is_path(value: str) -> bool:
    return value.endswith(".toml") or "/" in value or "\\" in value


def _resolve_vehicle(merged: dict[str, Any], source: str, base_dir: Path | None) -> None:
    """Replace a vehicle file path in ``[train] vehicle`` by its validated definition.

    The resolved scenario then holds the vehicle itself, so a result file alone can re-run
    its case and a study's case hash covers the vehicle's content, not its file name.
    ``[[train.cars]]`` entries are resolved the same way, and ``n_cars`` and ``vehicle`` are
    set to the cars' total and the first car.
    """
    train = merged.get("train")
    if not isinstance(train, Mapping) or "vehicle" not in train:
        return
    cars = train.get("cars")
    if isinstance(cars, list) and cars:
        resolved = []
        for k, car in enumerate(cars):
            if not isinstance(car, Mapping):
                raise InputError(f"{source}: train.cars[{k + 1}] = {car!r}: allowed: a table")
            entry = dict(car)
            if "vehicle" in entry:
                entry["vehicle"] = _vehicle_value(
                    entry["vehicle"], source, base_dir, f"train.cars[{k + 1}].vehicle"
                )
            resolved.append(entry)
        counts = [c.get("count") for c in resolved]
        total = sum(c for c in counts if isinstance(c, int) and not isinstance(c, bool))
        train = {**train, "cars": resolved, "n_cars": total}
        if "vehicle" in resolved[0]:
            train["vehicle"] = resolved[0]["vehicle"]
        merged["train"] = train
        return
    vehicle = _vehicle_value(train["vehicle"], source, base_dir, "train.vehicle")
    merged["train"] = {**train, "vehicle": vehicle}


#: What a ``[[trains]]`` entry takes from ``[train]`` when it does not say.
_INHERITED_TRAIN_KEYS = ("vehicle", "n_cars", "speed_km_per_h", "car_length_m", "cars")


def _resolve_trains(merged: dict[str, Any], source: str, base_dir: Path | None) -> None:
    """Complete every ``[[trains]]`` entry from the resolved ``[train]``: the formation and
    speed it does not give are train 1's; its vehicle files and ``[[trains.cars]]`` are
    resolved as ``[train]``'s are (:func:`_resolve_vehicle`)."""
    entries = merged.get("trains")
    train = merged.get("train")
    if not isinstance(entries, list) or not isinstance(train, Mapping):
        return
    out = []
    for k, entry in enumerate(entries):
        if not isinstance(entry, Mapping):
            raise InputError(f"{source}: trains[{k + 1}] = {entry!r}: allowed: a table")
        own = dict(entry)
        if "vehicle" not in own and "cars" not in own:  # the formation of train 1, whole
            own.update({key: train[key] for key in ("vehicle", "cars") if key in train})
            own.setdefault("n_cars", train.get("n_cars"))
        elif "cars" not in own:
            own["cars"] = []
        holder = {"train": own}
        _resolve_vehicle(holder, f"{source} trains[{k + 1}]", base_dir)
        own = dict(holder["train"])
        for key in _INHERITED_TRAIN_KEYS:
            if key not in own and key in train:
                own[key] = train[key]
        out.append(own)
    merged["trains"] = out


def _resolve_second_track(merged: dict[str, Any], source: str, base_dir: Path | None) -> None:
    """``[second_track]``: its profile file made absolute with its sha256, as
    ``[irregularity] file``'s."""
    second = merged.get("second_track")
    if not isinstance(second, Mapping):
        return
    second = dict(second)
    if isinstance(second.get("irregularity_file"), str):
        path, digest = _profile_digest(
            second["irregularity_file"],
            second.get("irregularity_file_sha256"),
            source,
            base_dir,
            "second_track.irregularity_file",
        )
        second.update(irregularity_file=path, irregularity_file_sha256=digest)
    merged["second_track"] = second


def _vehicle_value(vehicle: Any, source: str, base_dir: Path | None, key: str) -> Any:
    """A ``vehicle`` value with a file path replaced by its validated definition."""
    if isinstance(vehicle, str) and _is_path(vehicle):
        path = Path(vehicle)
        if not path.is_absolute():
            path = (base_dir or Path.cwd()) / path
        if not path.is_file():
            raise InputError(
                f"{source}: {key} = {vehicle!r}: vehicle file {path} not found; allowed: "
                "a library name (railbridge vehicle list) or a vehicle TOML file"
            )
        spec = load_vehicle_file(path)
    elif isinstance(vehicle, Mapping):
        spec = vehicle_spec_from_dict(dict(vehicle), source=f"{source} [{key}]")
    else:
        return vehicle
    return spec.model_dump(mode="json")


#: Largest profile CSV: 5 columns of ≤ 24 characters in each of 10 million rows (the row
#: limit of :func:`railbridge.irregularity.profiles.read_profile`) take ≈ 1.2 GB; a file
#: over 1.5 GiB cannot be a profile and is refused before it is read.
MAX_PROFILE_BYTES = 3 * 2**29
#: The header line must come within this many bytes.
_MAX_HEADER_BYTES = 4096


def _check_profile_head(path: Path) -> None:
    """Refuse, before reading it, a profile file too large to be one or whose first line is
    not a CSV header of text (a binary file, a file of NULs)."""
    size = path.stat().st_size
    if size > MAX_PROFILE_BYTES:
        raise InputError(
            f"{path}: the profile file has {size:,} bytes; allowed: at most "
            f"{MAX_PROFILE_BYTES:,} (10 million rows)"
        )
    with path.open("rb") as fh:
        head = fh.readline(_MAX_HEADER_BYTES)
    try:
        text = head.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = None
    if text is not None and ("\x00" in text or (len(head) == _MAX_HEADER_BYTES)):
        text = None  # NUL bytes, or no line end within 4 KiB: not a CSV header line
    if text is None:
        raise InputError(
            f"{path}: the first line is not a profile header (binary, not UTF-8, or longer "
            f"than {_MAX_HEADER_BYTES} bytes); allowed: a CSV header x_m,<columns> "
            "(docs/scenario.md, irregularity.file)"
        )


def _resolve_profile(merged: dict[str, Any], source: str, base_dir: Path | None) -> None:
    """Make ``[irregularity] file`` absolute and record its sha256 (``file_sha256``).

    The resolved scenario then names the exact profile: a study's case hash follows the
    file's content, and a stored scenario whose file has changed since is refused.
    """
    irr = merged.get("irregularity")
    if not isinstance(irr, Mapping) or not isinstance(irr.get("file"), str):
        return
    path, digest = _profile_digest(
        irr["file"], irr.get("file_sha256"), source, base_dir, "irregularity.file"
    )
    merged["irregularity"] = {**irr, "file": path, "file_sha256": digest}


def _profile_digest(
    name: str, stored: Any, source: str, base_dir: Path | None, key: str
) -> tuple[str, str]:
    """The absolute path of profile file ``name`` (key ``key``) and its sha256; a file that
    differs from its ``stored`` digest is refused."""
    path = Path(name)
    if not path.is_absolute():
        path = (base_dir or Path.cwd()) / path
    note_input(path)
    try:
        _check_profile_head(path)
        with path.open("rb") as fh:  # in chunks: a large file is not held in memory
            digest = hashlib.file_digest(fh, "sha256").hexdigest()
    except FileNotFoundError:
        raise InputError(f"{source}: {key} = {name!r}: profile file {path} not found") from None
    except OSError as exc:
        raise InputError(f"{source}: {key} = {name!r}: {exc}") from None
    if stored is not None and stored != digest:
        raise InputError(
            f"{source}: {key} {path} has changed since this scenario was resolved "
            f"(sha256 {digest[:12]}…, stored {str(stored)[:12]}…); allowed: the same file"
        )
    return str(path.resolve()), digest


#: What ``[bridge] supports = "simple"`` means: the idealised simply supported beam of
#: verification and comparisons (bearing plane at the centroid, rigid piers, no overhang,
#: rigid bearings without damping). The span is the girder length.
SIMPLE_SUPPORTS: dict[str, dict[str, Any]] = {
    "bridge": {"centroid_to_bearing_m": 0.0, "piers": "rigid"},
    "bearings": {
        "law": "linear",
        "longitudinal_stiffness_N_per_m": 1e13,
        "lateral_stiffness_N_per_m": 1e13,
        "vertical_stiffness_N_per_m": 1e13,
    },
}


def _apply_simple_supports(data: Mapping[str, Any], source: str) -> dict[str, Any]:
    """``data`` with the keys ``supports = "simple"`` stands for set (SIMPLE_SUPPORTS).

    A key the user gave with another value is a contradiction and refused; the same value
    (as in a stored, resolved scenario) is accepted.
    """
    bridge = data.get("bridge")
    if not isinstance(bridge, Mapping) or bridge.get("supports") != "simple":
        return dict(data)
    out = dict(data)
    implied = {table: dict(values) for table, values in SIMPLE_SUPPORTS.items()}
    girder = bridge.get("girder_length_m", _default_dict()["bridge"]["girder_length_m"])
    implied["bridge"]["span_length_m"] = girder
    for table, values in implied.items():
        given = dict(out.get(table, {})) if isinstance(out.get(table), Mapping) else {}
        for key, value in values.items():
            if key in given and given[key] != value:
                raise InputError(
                    f"{source}: {table}.{key} = {given[key]!r} contradicts bridge.supports = "
                    f"'simple', which sets {key} = {value!r}; allowed: remove the key, or "
                    "supports = 'bearings'"
                )
        out[table] = {**given, **values}
    return out


def scenario_from_dict(
    data: Mapping[str, Any], *, source: str = "<dict>", base_dir: str | Path | None = None
) -> Scenario:
    """Merge ``data`` over the built-in default and validate it.

    Parameters
    ----------
    data
        A (possibly partial) scenario as nested dicts, as read from TOML.
    source
        Name of where ``data`` came from, used in error messages.
    base_dir
        Folder that a relative vehicle file path is relative to (the scenario file's; by
        default the working directory).

    Raises
    ------
    InputError
        One line naming the source, the key, the value and what is allowed.
    """
    merged = _deep_merge(_default_dict(), _apply_simple_supports(data, source))
    base = Path(base_dir) if base_dir is not None else None
    _resolve_vehicle(merged, source, base)
    _resolve_trains(merged, source, base)
    _resolve_profile(merged, source, base)
    _resolve_second_track(merged, source, base)
    try:
        # JSON mode: strict types, but TOML strings are accepted for enums and arrays for tuples.
        return Scenario.model_validate_json(json.dumps(merged))
    except ValidationError as exc:
        raise InputError(error_line(source, exc, merged, schema=Scenario)) from None


def load_scenario(path: str | Path | None) -> Scenario:
    """Load a scenario TOML file (``None``: the built-in default).

    Raises
    ------
    InputError
        Missing or unreadable file, TOML syntax error, or a validation error.

    Examples
    --------
    >>> sc = load_scenario(None)  # the built-in default case
    >>> sc.train.n_cars, sc.train.speed_km_per_h, sc.track.model.value
    (8, 350.0, 'slab')
    >>> load_scenario("no/such/file.toml")
    Traceback (most recent call last):
    ...
    railbridge.errors.InputError: no/such/file.toml: scenario file not found
    """
    if path is None:
        return default_scenario()
    data = read_toml(path, "scenario")
    # A file must say which schema it was written for: an empty file, or a file of another
    # tool, would otherwise run the built-in default case without a word (issue 12).
    if "schema_version" not in data:
        raise InputError(
            f"{path}: missing key 'schema_version'; allowed: schema_version = 1 as the first "
            "line (see `railbridge scenario default`)"
        )
    return scenario_from_dict(data, source=str(path), base_dir=Path(path).parent)


def scenario_to_toml(scenario: Scenario) -> str:
    """The fully resolved scenario as TOML text (stored in every result file)."""
    data = scenario.model_dump(mode="json", exclude_none=True)
    for key in ("damage", "trains"):  # an empty array of tables: no key (as written)
        data[key] = list(data.get(key, ()))
        if not data[key]:
            del data[key]
    for entry in data.get("trains", ()):
        if not entry.get("cars"):
            entry.pop("cars", None)
    return tomli_w.dumps(data)
