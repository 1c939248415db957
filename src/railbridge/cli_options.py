"""Option types and options shared by the command modules (``<package>/cli.py``).

Kept apart from :mod:`railbridge.cli` (the top-level group) so that a command module needs
neither the group nor another command module; it imports only click and the error types.
"""

from __future__ import annotations

import dataclasses
import enum
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from railbridge.errors import InputError

__all__ = [
    "MAX_MEMORY",
    "OUT_DIR",
    "ByteSize",
    "CommaList",
    "build_setup",
    "print_table",
    "setup_options",
]


class CommaList(click.ParamType):
    """A comma-separated list, e.g. ``0,0.2,0.4`` or ``loop,linear``."""

    name = "LIST"

    def __init__(self, item: Callable[[str], Any], what: str) -> None:
        self.item = item
        self.what = what

    def convert(self, value: Any, param: Any, ctx: Any) -> tuple[Any, ...]:
        if isinstance(value, tuple):
            return value
        try:
            return tuple(self.item(v.strip()) for v in str(value).split(",") if v.strip())
        except ValueError:
            self.fail(f"{value!r} is not a comma-separated list of {self.what}", param, ctx)


def _option_name(field: str) -> str:
    return "--" + field.replace("_", "-")


def setup_options(setup_cls: type) -> Callable[[Callable[..., Any]], Callable[..., Any]]:
    """Add one ``--field-name`` option per field of a frozen setup dataclass.

    Options default to "not given", so the dataclass default (shown in ``--help``) applies and
    the command passes only what the user set.
    """
    hints = typing.get_type_hints(setup_cls)
    defaults = setup_cls()

    def decorate(func: Callable[..., Any]) -> Callable[..., Any]:
        for field in reversed(dataclasses.fields(setup_cls)):
            hint = hints[field.name]
            default = getattr(defaults, field.name)
            if isinstance(hint, type) and issubclass(hint, enum.Enum):
                kind: Any = click.Choice([m.value for m in hint])
                shown = default.value
            elif typing.get_origin(hint) is tuple:
                item = typing.get_args(hint)[0]
                if isinstance(item, type) and issubclass(item, enum.Enum):
                    kind = CommaList(item, "|".join(m.value for m in item))
                    shown = ",".join(v.value for v in default)
                else:
                    kind = CommaList(float, "numbers")
                    shown = ",".join(f"{v:g}" for v in default)
            else:
                kind = hint
                shown = default
            func = click.option(
                _option_name(field.name),
                field.name,
                type=kind,
                default=None,
                help=f"[default: {shown}]",
            )(func)
        return func

    return decorate


def build_setup(setup_cls: type, given: dict[str, Any]) -> Any:
    """The setup with the user's options applied; a bad value is an input error."""
    hints = typing.get_type_hints(setup_cls)
    changes = {}
    for name, value in given.items():
        if value is None:
            continue
        hint = hints[name]
        if isinstance(hint, type) and issubclass(hint, enum.Enum):
            value = hint(value)
        changes[name] = value
    try:
        return setup_cls(**changes) if changes else setup_cls()
    except ValueError as exc:
        message = str(exc)
        for field in dataclasses.fields(setup_cls):
            if message.startswith(field.name + " "):
                message = _option_name(field.name) + message[len(field.name) :]
        raise InputError(message) from None


def print_table(df: Any) -> None:
    """A summary table on stdout, numbers to six significant digits."""
    click.echo(df.to_string(index=False, float_format=lambda v: f"{v:.6g}"))


OUT_DIR = click.option(
    "-o",
    "--out-dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("railbridge-output"),
    show_default=True,
    help="Folder for the PNG and CSV files.",
)


class ByteSize(click.ParamType):
    """A memory size: bytes, or a number with a unit, e.g. ``8GiB``, ``500MB``, ``2e9``."""

    name = "SIZE"
    _UNITS: typing.ClassVar[dict[str, float]] = {
        **{"": 1, "b": 1, "kb": 1e3, "mb": 1e6, "gb": 1e9, "tb": 1e12},
        **{"kib": 2**10, "mib": 2**20, "gib": 2**30, "tib": 2**40},
    }

    def convert(self, value: Any, param: Any, ctx: Any) -> float:
        if isinstance(value, float):
            return value
        text = str(value).strip().lower().replace(" ", "")
        number = text.rstrip("kmgtib")
        unit = text[len(number) :]
        try:
            size = float(number) * self._UNITS[unit]
        except (ValueError, KeyError):
            self.fail(f"{value!r}: allowed: a size such as 8GiB, 500MB or 2e9 (bytes)", param, ctx)
        if not (size > 0 and size < float("inf")):
            self.fail(f"{value!r}: allowed: a finite size > 0", param, ctx)
        return size


MAX_MEMORY = click.option(
    "--max-memory",
    type=ByteSize(),
    default=None,
    help="Refuse a run whose estimated peak memory exceeds SIZE, e.g. 8GiB "
    "[default: half of this machine's memory].",
)
