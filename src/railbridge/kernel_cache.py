"""Whether numba's on-disk cache already holds railbridge's compiled kernels.

The kernels (``@numba.njit(cache=True)`` and ``numba.vectorize(..., cache=True)``) compile on
their first use after an install and are loaded from numba's cache afterwards. A first run
spends those seconds before its progress bar appears; the command line says so in one line
(:func:`cold_kernel_sources`), so that a newcomer does not take the pause for a hang.

This reads files only and imports neither numba nor the kernels, so that the answer comes
before anything compiles (a ``numba.vectorize`` with signatures compiles when it is made). It
looks where numba's cache locators put index files (``<module>.<function>-<line>
.pyXY.nbi``): ``$NUMBA_CACHE_DIR``, the ``__pycache__`` beside the source, and the user-wide
cache folder, and counts an index as fresh when it is newer than its source and was written by
the installed numba. That is a heuristic about numba's layout, not its API: at worst the line
is printed when nothing compiles, or missing when something does.
"""

from __future__ import annotations

import os
import pickle
import re
from functools import cache
from importlib import metadata
from pathlib import Path

__all__ = ["cold_kernel_sources", "kernel_sources"]

PACKAGE = Path(__file__).resolve().parent
#: A kernel module imports numba and asks for its on-disk cache.
_IMPORTS_NUMBA = re.compile(r"^import numba$", re.M)
_MARK = "cache=True"


@cache
def kernel_sources() -> tuple[Path, ...]:
    """The package's modules that import numba and ask for its on-disk cache."""
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        if _IMPORTS_NUMBA.search(text) and _MARK in text:
            found.append(path)
    return tuple(found)


def _cache_dirs(source: Path) -> list[Path]:
    """Folders where numba may keep the cache of ``source``, most specific first."""
    dirs = []
    user = os.environ.get("NUMBA_CACHE_DIR")
    if user:
        dirs.append(Path(user))
    dirs.append(source.parent / "__pycache__")
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    dirs.append(Path(xdg) / "numba")
    return dirs


def _numba_version() -> str | None:
    try:
        return metadata.version("numba")
    except metadata.PackageNotFoundError:
        return None


def _written_by(index: Path, version: str | None) -> bool:
    """True when the index file's first record (numba writes its version there) is ``version``."""
    try:
        with index.open("rb") as f:
            return pickle.load(f) == version
    except Exception:  # unreadable or foreign: not a fresh cache
        return False


def _has_fresh_index(source: Path, version: str | None) -> bool:
    stem, mtime = source.stem, source.stat().st_mtime
    for folder in _cache_dirs(source):
        if not folder.is_dir():
            continue
        # beside the source: a flat folder; elsewhere numba nests by the source's path
        pattern = f"{stem}.*.nbi" if folder.name == "__pycache__" else f"**/{stem}.*.nbi"
        for index in folder.glob(pattern):
            if index.stat().st_mtime >= mtime and _written_by(index, version):
                return True
    return False


def cold_kernel_sources() -> tuple[Path, ...]:
    """The kernel modules whose compiled code numba will have to make on first use.

    Empty when every kernel module has a fresh cache index (nothing to compile).

    >>> all(p.suffix == ".py" for p in cold_kernel_sources())
    True
    """
    version = _numba_version()
    return tuple(p for p in kernel_sources() if not _has_fresh_index(p, version))
