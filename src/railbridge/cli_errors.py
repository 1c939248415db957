"""How the command line reports failures: one line on stderr and a documented exit status.

Shared by :mod:`railbridge.cli` (the top-level group) and the command modules (every
package's ``cli.py``), kept apart from all of them so that none imports another.
"""

from __future__ import annotations

import functools
import signal
import sys
import typing
from collections.abc import Callable
from typing import Any

import click

from railbridge.errors import InputError, NumericalError
from railbridge.outputs import input_scope

__all__ = ["EXIT_FAILURE", "EXIT_INPUT", "EXIT_INTERRUPTED", "RailbridgeGroup", "fail", "guard"]

EXIT_INPUT = 2
EXIT_FAILURE = 1
#: 128 + SIGINT, what a shell reports for a program stopped by Ctrl-C.
EXIT_INTERRUPTED = 130


def fail(message: str, status: int) -> typing.NoReturn:
    """Print ``railbridge: error: message`` to stderr and exit with ``status``."""
    click.echo(f"railbridge: error: {message}", err=True)
    sys.exit(status)


def guard(func: Callable[..., Any]) -> Callable[..., Any]:
    """Bad input → one line, exit status 2; numerical failure → one line, exit status 1.

    The command runs in an :func:`~railbridge.outputs.input_scope`: no output it writes may
    replace a file it has read."""

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            with input_scope():
                return func(*args, **kwargs)
        except InputError as exc:
            fail(str(exc), EXIT_INPUT)
        except NumericalError as exc:
            fail(str(exc), EXIT_FAILURE)

    return wrapper


#: Set by a SIGINT or SIGTERM: a KeyboardInterrupt raised inside a library that swallows it
#: (numba's compiler, on the first run with a cold cache, was seen to) is raised again by
#: :func:`raise_if_interrupted` at the next progress report.
_INTERRUPTED = [False]


def _terminate(signum: int, frame: Any) -> None:
    # SIGTERM (kill, a batch system's time limit) unwinds like Ctrl-C, so that every
    # temporary output file is removed by its ``finally`` on the way out
    _INTERRUPTED[0] = True
    raise KeyboardInterrupt


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a SIGINT or SIGTERM has arrived (see ``_INTERRUPTED``)."""
    if _INTERRUPTED[0]:
        raise KeyboardInterrupt


class RailbridgeGroup(click.Group):
    """The top-level group: click's own usage errors in the ``railbridge: error:`` form,
    Ctrl-C and SIGTERM as exit status 130 after cleaning up."""

    def main(self, args: Any = None, prog_name: str | None = None, **extra: Any) -> Any:
        extra.pop("standalone_mode", None)
        previous = {sig: signal.getsignal(sig) for sig in (signal.SIGTERM, signal.SIGINT)}
        try:
            for sig in previous:
                signal.signal(sig, _terminate)
        except ValueError:  # not the main thread (a test runner's worker): leave it
            previous = None
        try:
            return super().main(args, prog_name, standalone_mode=False, **extra)
        except click.exceptions.Exit as exc:  # --help, --version
            sys.exit(exc.exit_code)
        except (KeyboardInterrupt, click.exceptions.Abort):
            click.echo("railbridge: interrupted", err=True)
            sys.exit(EXIT_INTERRUPTED)
        except click.UsageError as exc:
            where = exc.ctx.command_path if exc.ctx is not None else "railbridge"
            fail(f"{where}: {exc.format_message()} (see {where} --help)", EXIT_INPUT)
        except click.ClickException as exc:
            fail(exc.format_message(), exc.exit_code)
        except BaseException:
            # an interrupt that native code turned into its own error (pydantic-core was seen
            # to panic when the KeyboardInterrupt arrived while it built its validators)
            if _INTERRUPTED[0]:
                click.echo("railbridge: interrupted", err=True)
                sys.exit(EXIT_INTERRUPTED)
            raise
        finally:
            if previous is not None:
                for sig, handler in previous.items():
                    signal.signal(sig, handler)
