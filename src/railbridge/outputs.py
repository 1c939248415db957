"""Writing output files so that a failure never leaves a half-written file behind, and no
output ever replaces something that is not an output.

Every file railbridge writes goes through :func:`atomic_path`: the data are written to a
temporary file beside the target, which is moved over the target only when the writer
succeeded. The target is checked first (:func:`check_output_path`): it must be a new path or
a regular file, never a directory, a symbolic link, a FIFO or a device (``os.replace`` would
put a regular file in their place), and never one of the command's input files: those the
caller names, and every file read since the command began (:func:`input_scope`,
:func:`note_input`: scenarios, vehicle files, profiles, sweep files, measurements, results
read back).

Temporary files are named ``.<stem>.rbtmp-<host>-<pid>-<random><suffix>``. A process killed
before it could clean up (SIGKILL, power loss) leaves one behind; the next write of the same
target removes those whose process, on this host, is gone (:func:`remove_stale_temporaries`).
"""

from __future__ import annotations

import contextlib
import contextvars
import os
import re
import socket
import stat
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

from railbridge.errors import InputError

if TYPE_CHECKING:  # pandas is only needed by the caller that passes a table
    import pandas as pd

__all__ = [
    "atomic_path",
    "check_output_names",
    "check_output_path",
    "command_inputs",
    "input_scope",
    "note_input",
    "pid_alive",
    "prepare_out_dir",
    "remove_stale_temporaries",
    "write_csv",
]

_TMP_TAG = "rbtmp"

#: The files read since the current command began; None outside a command (a script that
#: reads a result and writes it back on purpose is not refused).
_INPUTS: contextvars.ContextVar[tuple[Path, ...] | None] = contextvars.ContextVar(
    "railbridge_inputs", default=None
)


@contextlib.contextmanager
def input_scope() -> Iterator[None]:
    """Within the block, every file :func:`note_input` records is an input that no output may
    replace (the command line opens one per command)."""
    token = _INPUTS.set(())
    try:
        yield
    finally:
        _INPUTS.reset(token)


def note_input(path: str | Path) -> None:
    """Record ``path`` as an input of the current command (nothing outside a command)."""
    inputs = _INPUTS.get()
    if inputs is not None:
        _INPUTS.set((*inputs, Path(path)))


def command_inputs() -> tuple[Path, ...]:
    """The files read since the current command began (empty outside a command)."""
    return _INPUTS.get() or ()


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _host() -> str:
    # only characters that cannot be confused with the name's separators
    return re.sub(r"[^A-Za-z0-9]", "_", socket.gethostname()) or "host"


def _kind(mode: int) -> str:
    for test, name in (
        (stat.S_ISDIR, "a directory"),
        (stat.S_ISLNK, "a symbolic link"),
        (stat.S_ISFIFO, "a FIFO"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
    ):
        if test(mode):
            return name
    return "not a regular file"


def check_output_path(
    path: str | Path, *, inputs: Iterable[str | Path | None] = (), what: str = "output"
) -> Path:
    """Refuse an output path that writing would destroy something at (one line, exit 2).

    Allowed: a path that does not exist yet, or an existing regular file that is none of
    ``inputs`` nor a file the command has read (:func:`note_input`). Refused: a directory, a
    symbolic link, a FIFO, a device or socket, an input file of the same command (same
    inode), and a path whose parent is a file.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    InputError
        Naming the path, what it is and what is allowed.
    """
    path = Path(path)
    allowed = "allowed: a new path or an existing regular file"
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return path
    except NotADirectoryError:
        raise InputError(f"{path}: cannot write the {what}: a parent is a file") from None
    except OSError as exc:
        raise InputError(f"{path}: cannot write the {what} ({exc.strerror})") from None
    if not stat.S_ISREG(st.st_mode):
        raise InputError(f"{path}: the {what} path is {_kind(st.st_mode)}; {allowed}")
    for given in (*inputs, *command_inputs()):
        if given is None:
            continue
        with contextlib.suppress(OSError):
            if os.path.samefile(path, given):
                raise InputError(
                    f"{path}: the {what} would overwrite the input file {given}; {allowed} "
                    "that is not an input"
                )
    return path


def check_output_names(folder: str | Path, names: Iterable[str]) -> None:
    """:func:`check_output_path` for each file ``folder/name`` a command will write: called
    once its inputs are read, so that an input under one of those names is refused before
    any work, not when the report is written."""
    for name in names:
        check_output_path(Path(folder) / name)


def prepare_out_dir(path: str | Path) -> Path:
    """Create the output folder ``path`` (and its parents); refuse what is not a folder.

    Raises
    ------
    InputError
        ``path`` exists and is not a directory, or cannot be created.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise InputError(f"{path}: the output folder path is a file; allowed: a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{path}: cannot create the output folder ({exc.strerror})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise InputError(f"{path}: the output folder is not writable")
    return path


def pid_alive(pid: int) -> bool:
    """Whether a process of this id runs on this host (any user's)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # it exists, under another user
        return True
    return True


def remove_stale_temporaries(path: str | Path) -> list[Path]:
    """Remove temporary files of ``path`` left by dead processes of this host; return them."""
    path = Path(path)
    pattern = re.compile(
        rf"^\.{re.escape(path.stem)}\.{_TMP_TAG}-{re.escape(_host())}-(\d+)-.*"
        rf"{re.escape(path.suffix)}$"
    )
    removed = []
    with contextlib.suppress(OSError):
        for entry in os.scandir(path.parent if str(path.parent) else "."):
            m = pattern.match(entry.name)
            if m and entry.is_file(follow_symlinks=False) and not pid_alive(int(m.group(1))):
                with contextlib.suppress(OSError):
                    os.unlink(entry.path)
                    removed.append(Path(entry.path))
    return removed


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it into place only if the block succeeds.

    The target is checked by :func:`check_output_path` and the temporary file is created
    before the block runs, so an unwritable folder or a bad target is reported before any
    work. The temporary file keeps the suffix of ``path`` so that writers that infer the
    format from it (Matplotlib, xarray) still work.

    Raises
    ------
    InputError
        A target that must not be replaced, or a folder where the file cannot be created.
    """
    path = check_output_path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(path)
        fd, tmp = tempfile.mkstemp(
            prefix=f".{path.stem}.{_TMP_TAG}-{_host()}-{os.getpid()}-",
            suffix=path.suffix,
            dir=path.parent,
        )
    except OSError as exc:
        raise InputError(f"{path}: cannot create the output file ({exc.strerror})") from None
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        check_output_path(path)  # nothing may have taken the target's place meanwhile
        os.chmod(tmp_path, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual mode
        os.replace(tmp_path, path)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_csv(table: pd.DataFrame, path: str | Path, float_format: str | None = None) -> Path:
    """Write ``table`` to ``path`` as CSV atomically, without the index.

    Parameters
    ----------
    table
        The table to write.
    path
        Destination file.
    float_format
        printf-style format of floats, as in :meth:`pandas.DataFrame.to_csv`; None keeps
        pandas' default (each float's ``repr``).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    with atomic_path(path) as tmp:
        table.to_csv(tmp, index=False, float_format=float_format)
    return path
