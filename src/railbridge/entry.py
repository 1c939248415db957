"""The ``railbridge`` console script: Ctrl-C and SIGTERM handled from the first instant.

Importing the command line takes a moment (NumPy, SciPy, click); a SIGINT or SIGTERM in that
window used to end the process with a traceback or by the signal (status 143). The handlers
are installed here, before any heavy import, and turn either signal into exit status 130
with the one line the command line prints for an interrupted run
(:mod:`railbridge.cli_errors` takes over once the command starts).
"""

from __future__ import annotations

import signal
import sys
from typing import Any

__all__ = ["main"]

#: 128 + SIGINT, as :data:`railbridge.cli_errors.EXIT_INTERRUPTED` (not imported: it pulls
#: in click before the handlers are in place).
_EXIT_INTERRUPTED = 130


def _interrupt(signum: int, frame: Any) -> None:
    raise KeyboardInterrupt


def main() -> None:
    """Install the signal handlers, then run :data:`railbridge.cli.main`."""
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _interrupt)
    try:
        from railbridge.cli import main as cli_main
    except KeyboardInterrupt:
        sys.stderr.write("railbridge: interrupted\n")
        sys.exit(_EXIT_INTERRUPTED)
    cli_main()
