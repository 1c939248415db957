"""Per-case claims, so that two studies on one case folder never compute a case twice.

A process claims a case by creating ``<hash>.lock`` beside its result, atomically
(``O_CREAT | O_EXCL``), with its host, process id and the time; it removes the claim once the
case's result (or failure) is written. Another process that finds the claim leaves the case
to its owner and, at the end of its own work, waits for the owner's result
(:func:`wait_for_claimed`); it takes the case over when the claim is stale:

- the owner is on this host and its process is gone (killed, crashed);
- the owner is on another host and the claim is older than :data:`STALE_AFTER_S` (its
  process cannot be asked; a case runs for minutes, not hours).

A claim that cannot be read (a writer killed mid-write) is stale too.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import time
from pathlib import Path

from railbridge.outputs import pid_alive

__all__ = ["STALE_AFTER_S", "claim", "claim_path", "holder", "release"]

#: A claim from another host older than this is taken over (12 h).
STALE_AFTER_S = 12 * 3600.0


def claim_path(cases_dir: Path, digest: str) -> Path:
    """The claim file of one case."""
    return Path(cases_dir) / f"{digest}.lock"


def _owner() -> dict:
    return {"host": socket.gethostname(), "pid": os.getpid(), "time": time.time()}


def holder(path: Path) -> dict | None:
    """The live owner of the claim at ``path`` (host, pid, time), or None when there is no
    claim or it is stale (module docstring)."""
    try:
        text = path.read_text("utf-8")
        mtime = path.stat().st_mtime
    except FileNotFoundError:
        return None
    try:
        owner = json.loads(text)
        host, pid = str(owner["host"]), int(owner["pid"])
    except (ValueError, KeyError, TypeError):
        return None  # half-written by a killed process
    if host == socket.gethostname():
        return owner if pid_alive(pid) and pid != os.getpid() else None
    return owner if time.time() - mtime < STALE_AFTER_S else None


def claim(cases_dir: Path, digest: str) -> bool:
    """Claim a case for this process: True when it is ours now, False when a live process
    holds it. A stale claim is replaced."""
    path = claim_path(cases_dir, digest)
    for _ in range(2):  # at most one take-over of a stale claim
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            if holder(path) is not None:
                return False
            with contextlib.suppress(FileNotFoundError):
                path.unlink()  # stale: taken over
            continue
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(_owner(), fh)
        return True
    return False  # another process took the stale claim over first


def release(cases_dir: Path, digest: str) -> None:
    """Remove this process's claim of a case (nothing if it holds none)."""
    path = claim_path(cases_dir, digest)
    try:
        owner = json.loads(path.read_text("utf-8"))
    except (FileNotFoundError, ValueError):
        return
    if owner.get("host") == socket.gethostname() and owner.get("pid") == os.getpid():
        with contextlib.suppress(FileNotFoundError):
            path.unlink()
