"""sam.sweep: a sweep's table as a DataFrame, run on this machine or on a Dask cluster.

The library fixes the cases (case ``i`` depends on the files and ``i`` alone) and formats
each row; so the table is the same text whether the cases run on rayon's threads here or,
in chunks, on Dask workers anywhere. The rows are joined in case order under the header:
the DataFrame equals ``pandas.read_csv`` of the table ``sam sweep`` writes.
"""

from __future__ import annotations

import io
import math
import os
from typing import TYPE_CHECKING, Any, Optional, Union

from ._sam import Sweep

if TYPE_CHECKING:  # pragma: no cover
    import pandas

__all__ = ["read_table", "sweep", "sweep_table"]

SweepSpec = Union[str, "os.PathLike[str]", Sweep]


def _plan(spec: SweepSpec, rtol=None, atol=None, method=None) -> Sweep:
    given = {k: v for k, v in (("rtol", rtol), ("atol", atol), ("method", method)) if v is not None}
    if isinstance(spec, Sweep):
        return spec.with_tolerances(**given) if given else spec
    if isinstance(spec, (str, os.PathLike)):
        return Sweep.from_file(spec, **given)
    raise TypeError(f"a sweep file's path or a sam.Sweep is needed, not {type(spec).__name__}")


def _run_chunk(plan: Sweep, start: int, stop: int, force: bool = False) -> str:
    """One worker's task: the table lines of cases start..stop."""
    return plan.run_lines(start, stop, force=force)


def _chunks(n_cases: int, n_workers: int, chunk_size: Optional[int]) -> list[tuple[int, int]]:
    """Consecutive case ranges: about four per worker (so that a slow chunk does not hold
    up the end), or of `chunk_size` cases."""
    if chunk_size is None:
        chunk_size = max(1, math.ceil(n_cases / (4 * max(1, n_workers))))
    elif chunk_size < 1:
        raise ValueError(f"chunk_size must be at least 1, not {chunk_size}")
    return [(a, min(a + chunk_size, n_cases)) for a in range(0, n_cases, chunk_size)]


def sweep_table(
    spec: SweepSpec,
    client: Any = None,
    *,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
    force: bool = False,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    method: Optional[str] = None,
) -> str:
    """The sweep's table as CSV text, exactly the bytes ``sam sweep`` writes.

    Without ``client``, the cases run here on ``threads`` threads (default: every core).
    With a ``dask.distributed.Client``, chunks of ``chunk_size`` consecutive cases (default:
    about four chunks per worker) run as tasks on its workers, each chunk on one worker
    thread with the GIL released; the sweep reaches the workers as its texts, so they need
    the ``sam`` package but not the files.

    Before any case runs, the sweep's work estimate is checked as ``sam sweep`` checks it:
    an absurd sweep raises :class:`sam.WorkError`. ``force=True`` insists, as ``--force``
    does, and also lets each case run past its own estimate and step budget.

    ``rtol``, ``atol`` and ``method`` override every case's integrator settings, as
    ``sam sweep --rtol --atol --method`` do.
    """
    plan = _plan(spec, rtol, atol, method)
    plan.check_work(force=force)
    if client is None:
        return plan.run_table(threads=threads, force=force)
    n_workers = len(client.scheduler_info().get("workers", {}))
    ranges = _chunks(len(plan), n_workers, chunk_size)
    [remote] = client.scatter([plan], broadcast=True)
    futures = client.map(
        _run_chunk,
        [remote] * len(ranges),
        [a for a, _ in ranges],
        [b for _, b in ranges],
        [force] * len(ranges),
        key=[f"sam-sweep-{plan.hash[7:19]}-{a}-{b}" for a, b in ranges],
    )
    parts = client.gather(futures)
    return plan.header_line + "".join(parts)


def read_table(text: str) -> "pandas.DataFrame":
    """A table's CSV text as a DataFrame whose numbers read back exactly (pandas 3 parses
    floats exactly by default; older pandas needs ``float_precision="round_trip"``)."""
    import pandas as pd

    exact = {} if int(pd.__version__.split(".")[0]) >= 3 else {"float_precision": "round_trip"}
    return pd.read_csv(io.StringIO(text), **exact)


def sweep(
    spec: SweepSpec,
    client: Any = None,
    *,
    chunk_size: Optional[int] = None,
    threads: Optional[int] = None,
    force: bool = False,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    method: Optional[str] = None,
) -> "pandas.DataFrame":
    """Runs every case of a sweep and returns its table as a pandas DataFrame.

    ``spec`` is a sweep file's path (see docs/sweep.md) or a :class:`sam.Sweep`. Without
    ``client`` the cases run on this machine's cores (rayon); with a
    ``dask.distributed.Client`` they run in chunks on its workers (see
    :func:`sweep_table`). Either way the DataFrame has the columns of the table
    ``sam sweep`` writes, in its order, one row per case in case order, and its numbers
    read back exactly: the same as :func:`read_table` of the CLI's file. ``force`` is
    :func:`sweep_table`'s (``sam sweep --force``), and so are ``rtol``, ``atol`` and
    ``method`` (``--rtol``, ``--atol``, ``--method``).
    """
    table = sweep_table(
        spec,
        client,
        chunk_size=chunk_size,
        threads=threads,
        force=force,
        rtol=rtol,
        atol=atol,
        method=method,
    )
    return read_table(table)
