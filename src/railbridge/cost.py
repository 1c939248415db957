"""A guard against computations that would not fit in memory (issue 12 item 6).

A study estimates the bytes of the arrays it will allocate *before* allocating any of them
and calls :func:`check_memory`; beyond the limit it is refused with one line saying what it
would need, what the limit is and what to lower, instead of swapping the machine to a halt or
dying with a ``MemoryError`` traceback. The default limit is a fraction
(:data:`MEMORY_FRACTION`) of the machine's physical memory, which leaves room for the
interpreter, the caller's copies (tables, files being written) and other programs.

>>> format_bytes(3 * 2**30)
'3 GiB'
>>> check_memory("a study", 2e9, limit_bytes=1e9)
Traceback (most recent call last):
...
railbridge.errors.InputError: a study would store 1.86 GiB; the limit is 954 MiB
"""

from __future__ import annotations

import math
import os

from railbridge.errors import InputError

__all__ = [
    "MEMORY_FRACTION",
    "check_memory",
    "format_bytes",
    "memory_limit_bytes",
    "physical_memory_bytes",
]

#: Fraction of the physical memory a single computation may store by default.
MEMORY_FRACTION = 0.5

#: Physical memory assumed where the platform does not report it (no ``os.sysconf``).
_ASSUMED_PHYSICAL_BYTES = 8 * 2**30

_UNITS = ("B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB", "ZiB", "YiB")


def format_bytes(n: float) -> str:
    """A byte count in binary units with about three significant digits.

    Parameters
    ----------
    n
        Number of bytes (may be fractional, huge or infinite).

    Returns
    -------
    str
        For example ``'512 B'``, ``'11.8 GiB'``, ``'2.84 PiB'``; ``'inf B'`` if infinite.

    Examples
    --------
    >>> format_bytes(512), format_bytes(1536), format_bytes(12 * 2**30), format_bytes(3.2e15)
    ('512 B', '1.5 KiB', '12 GiB', '2.84 PiB')
    """
    n = float(n)
    if not math.isfinite(n):
        return f"{n} B"
    value, unit = abs(n), _UNITS[0]
    for unit in _UNITS:
        if value < 1024.0 or unit == _UNITS[-1]:
            break
        value /= 1024.0
    digits = 0 if value >= 100.0 or unit == "B" else 1 if value >= 10.0 else 2
    text = f"{value:.{digits}f}"
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return f"{'-' if n < 0 else ''}{text} {unit}"


def physical_memory_bytes() -> int | None:
    """The machine's physical memory, ``SC_PAGE_SIZE × SC_PHYS_PAGES``; None if unknown."""
    try:
        total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (AttributeError, ValueError, OSError):  # no sysconf (Windows) or name unsupported
        return None
    return total if total > 0 else None


def memory_limit_bytes() -> float:
    """The default limit: :data:`MEMORY_FRACTION` of the physical memory.

    Where the physical memory is unknown, 8 GiB is assumed.
    """
    physical = physical_memory_bytes()
    return MEMORY_FRACTION * (_ASSUMED_PHYSICAL_BYTES if physical is None else physical)


def _default_limit_reason() -> str:
    physical = physical_memory_bytes()
    share = "half" if MEMORY_FRACTION == 0.5 else f"{MEMORY_FRACTION:g} ×"
    if physical is None:
        return f"{share} of an assumed {format_bytes(_ASSUMED_PHYSICAL_BYTES)} of memory"
    return f"{share} of this machine's {format_bytes(physical)} of memory"


def check_memory(
    what: str, need_bytes: float, limit_bytes: float | None = None, *, advice: str = ""
) -> None:
    """Refuse a computation that would store more than the limit.

    Parameters
    ----------
    what
        What would be computed and its size drivers, the start of the message, e.g.
        ``"bearing compare (n_elements = 10000000, 31417 time steps)"``.
    need_bytes
        Estimated bytes of the arrays the computation would allocate (may be ``inf``).
    limit_bytes
        The limit; None for :func:`memory_limit_bytes`.
    advice
        What to lower, appended to the message, e.g. ``"lower n_elements"``.

    Raises
    ------
    InputError
        One line: ``"<what> would store <need>; the limit is <limit> (<why>); <advice>"``.
    """
    reason = ""
    if limit_bytes is None:
        limit_bytes, reason = memory_limit_bytes(), f" ({_default_limit_reason()})"
    if need_bytes <= limit_bytes:  # False for a NaN estimate, which is refused too
        return
    message = (
        f"{what} would store {format_bytes(need_bytes)}; "
        f"the limit is {format_bytes(limit_bytes)}{reason}"
    )
    raise InputError(message + (f"; {advice}" if advice else ""))
