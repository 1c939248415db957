"""A fingerprint of the computing source code: what a cached result depends on.

A study's case, an assessment's train sweep and the like are cached under a hash of the
package version, this fingerprint and their inputs, so that a result from an editable
install whose physics changed without a version bump is never reused.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

__all__ = ["code_fingerprint", "tree_fingerprint"]

#: Parts of the package that cannot change a result: left out of the code fingerprint so
#: that editing the study layer, the plots, the CLI or the assessment (which no run
#: imports; its caches add its own files: :func:`railbridge.assess.assessment.
#: assess_fingerprint`) does not invalidate finished cases.
_NOT_COMPUTING = (
    "study",
    "plot",
    "cli.py",
    "cli_options.py",
    "cli_errors.py",
    "assess",
    "identify",
)
#: The command modules, in whichever package they are (``solver/cli.py``, ...): left out too.
_COMMAND_MODULE = "cli.py"


@functools.cache
def code_fingerprint() -> str:
    """sha256 (hex) over the package's computing source files (``*.py``, ``*.toml``).

    Computed once per process; everything except :data:`_NOT_COMPUTING` and the command
    modules counts.
    """
    return tree_fingerprint(Path(__file__).resolve().parent)


def tree_fingerprint(root: Path) -> str:
    """sha256 (hex) over the computing files of the package tree at ``root``."""
    digest = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        rel = path.relative_to(root)
        if path.suffix not in (".py", ".toml") or rel.parts[0] in _NOT_COMPUTING:
            continue
        if rel.name == _COMMAND_MODULE:
            continue
        digest.update(rel.as_posix().encode() + b"\0" + path.read_bytes() + b"\0")
    return digest.hexdigest()
