"""The ``railbridge`` console script: Ctrl-C and SIGTERM handled from the first instant.

Importing the command line takes a moment (NumPy, SciPy, click); a SIGINT or SIGTERM in that
window used to end the process with a traceback or by the signal (status 143). The handlers
are installed here, before any heavy import, and turn either signal into exit status 130
with the one line the command line prints for an interrupted run
(:mod:`railbridge.cli_errors` takes over once the command starts).
"""

from __future__ import annotations

import os
import signal
from typing import Any

__all__ = ["main"]

#: 128 + SIGINT, as :data:`railbridge.cli_errors.EXIT_INTERRUPTED` (not imported: it pulls
#: in click before the handlers are in place).
_EXIT_INTERRUPTED = 130


def _interrupt(signum: int, frame: Any) -> None:
    # Nothing is written yet while the command line imports, so there is nothing to clean
    # up: leave at once. Raising KeyboardInterrupt here is not safe: inside a native
    # extension's import (pydantic-core building its validators was seen to) it becomes a
    # panic with a traceback instead of an interrupt.
    os.write(2, b"railbridge: interrupted\n")
    os._exit(_EXIT_INTERRUPTED)


def main() -> None:
    """Install the signal handlers, then run :data:`railbridge.cli.main` (whose own
    handlers replace these once a command starts, to clean up its temporary files)."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _interrupt)
    from railbridge.cli import main as cli_main

    cli_main()
