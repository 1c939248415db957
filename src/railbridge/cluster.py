"""Where parallel work runs: a local Dask cluster of single-threaded workers, or a given one.

Studies, design assessments and coupled comparisons all hand their cases to the client of
:func:`dask_client`; ``distributed`` is imported only when a client is made, so the
command line starts without it.
"""

from __future__ import annotations

import contextlib
import logging
import re
import socket

from railbridge.errors import InputError

__all__ = ["WORKER_ENV", "dask_client"]

#: Environment of local Dask workers: one BLAS/OpenMP thread each, so N single-threaded
#: workers on N cores do not oversubscribe them (set before NumPy is imported there).
WORKER_ENV: dict[str, str] = {
    "OMP_NUM_THREADS": "1",
    "OPENBLAS_NUM_THREADS": "1",
    "MKL_NUM_THREADS": "1",
    "NUMEXPR_NUM_THREADS": "1",
}


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or "(no message)"
    return f"{type(exc).__name__}: {text}"


@contextlib.contextmanager
def dask_client(workers: int, scheduler: str | None):
    """A Dask client: a local cluster of ``workers`` single-threaded processes (with
    :data:`WORKER_ENV`), or the existing scheduler at ``scheduler``; closed on exit.

    Raises
    ------
    InputError
        If ``scheduler`` cannot be reached.
    """
    from distributed import Client, LocalCluster

    cluster = None
    if scheduler is None:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            env=WORKER_ENV,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        )
        client = Client(cluster)
    else:
        _probe_scheduler(scheduler)
        try:
            client = Client(scheduler, timeout="15s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(
                f"--scheduler {scheduler}: cannot connect ({_one_line(exc)})"
            ) from None
    try:
        yield client
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _probe_scheduler(address: str) -> None:
    """Refuse at once a ``tcp://host:port`` where nothing listens: Dask's client would retry
    for its whole timeout (15 s) before saying so. Other schemes go to the client as given."""
    m = re.fullmatch(r"(?:tcp://)?(\[[^\]]+\]|[^:/\[\]]+):(\d+)", address.strip())
    if m is None:
        return
    host, port = m.group(1).strip("[]"), int(m.group(2))
    try:
        socket.create_connection((host, port), timeout=5.0).close()
    except ConnectionRefusedError as exc:
        raise InputError(f"--scheduler {address}: cannot connect ({exc.strerror})") from None
    except OSError:
        return  # a slow or filtered network: the client's own timeout decides
