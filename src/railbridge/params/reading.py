"""Reading TOML input files, and wording a validation error as one line.

Shared by every loader of the ``params`` package (scenarios, vehicle files, study sweeps):
each reads its file with :func:`read_toml` and reports pydantic's first error with
:func:`error_line` — the file, the key, the value and what is allowed.
"""

from __future__ import annotations

import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from railbridge.errors import InputError
from railbridge.outputs import note_input

__all__ = ["error_line", "read_toml"]


def read_toml(path: str | Path, kind: str) -> dict[str, Any]:
    """Read and parse a TOML file; ``kind`` ("scenario", "sweep") names it in errors.

    Raises
    ------
    InputError
        Missing or unreadable file, or a TOML syntax error (one line naming the file).
    """
    path = Path(path)
    note_input(path)
    try:
        # utf-8-sig: a byte-order mark (as some Windows editors write) is dropped, not parsed
        text = path.read_text("utf-8-sig")
    except FileNotFoundError:
        raise InputError(f"{path}: {kind} file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read {kind} file ({exc})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"{path}: not valid TOML: {exc}") from None


def _format_loc(loc: tuple[int | str, ...]) -> str:
    """Dotted key path; list positions become ``[i]`` with 1-based numbering of entries."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part + 1}]"
        else:
            out += ("." if out else "") + str(part)
    return out


def _lookup(data: Any, loc: tuple[int | str, ...]) -> tuple[bool, Any]:
    for part in loc:
        try:
            data = data[part]
        except (KeyError, IndexError, TypeError):
            return False, None
    return True, data


def _allowed_keys(data_schema: Any, loc: tuple[int | str, ...]) -> list[str] | None:
    """Keys allowed in the table at ``loc`` (for the unknown-key message)."""
    model: Any = data_schema
    for part in loc:
        if isinstance(part, int):
            continue
        field = model.model_fields.get(part)
        if field is None:
            return None
        annotation = field.annotation
        candidates = getattr(annotation, "__args__", (annotation,))
        nested = [c for c in candidates if isinstance(c, type) and hasattr(c, "model_fields")]
        if not nested:
            return None
        model = nested[0]
    return sorted(model.model_fields)


def error_line(
    source: str,
    exc: ValidationError,
    data: Mapping[str, Any],
    *,
    skip: int = 0,
    schema: Any = None,
    what: str = "scenario",
) -> str:
    """One line for the first validation error: file, key, value, what is allowed.

    ``skip`` drops leading location parts (a discriminated union's tag); ``schema`` (a
    pydantic model class) lists the allowed keys for an unknown one (None: point to the
    docs); ``what`` names the
    record in a cross-key message.
    """
    err = exc.errors(include_url=False)[0]
    loc = tuple(err["loc"])[skip:]
    key = _format_loc(loc)
    kind = err["type"]
    if kind == "extra_forbidden":
        if schema is None:
            return f"{source}: unknown key '{key}' (docs/{what}.md lists the keys)"
        allowed = _allowed_keys(schema, loc[:-1])
        table = _format_loc(loc[:-1]) or "top level"
        hint = f"; allowed keys in [{table}]: {', '.join(allowed)}" if allowed else ""
        return f"{source}: unknown key '{key}'{hint}"
    if kind == "missing":
        return f"{source}: missing key '{key}'"
    found, value = _lookup(data, loc)
    msg = err["msg"]
    if kind == "value_error":
        # our own model validators already phrase the value and what is allowed
        msg = msg.removeprefix("Value error, ")
        where = f"[{key}]" if key else what
        return f"{source}: {where}: {msg}"
    shown = repr(value) if found else "<absent>"
    allowed = msg.removeprefix("Input should be ").removeprefix("input should be ")
    return f"{source}: {key} = {shown}: allowed: {allowed}"
