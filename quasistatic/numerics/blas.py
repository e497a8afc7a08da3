"""How many BLAS threads the solver's dense factorisations use: one per process by default.

The systems here are small (K <= 4096) and solved many times, often in several processes at
once (sweeps on Dask, a growth run beside a viewer). On the 2-core machine `propagate bench`
measures LU at K = 256..1024 with two OpenBLAS threads 1.1-1.8x *slower* than with one while
the other core is busy, and at best 1.2x faster when it is idle: one thread is never the
slow choice. So the first factorisation pins BLAS to ``NANOFRACTURE_BLAS_THREADS`` threads
(default 1; ``0`` leaves the BLAS libraries' own setting alone) with ``threadpoolctl``, for
the whole process; the command line sets the same through ``OPENBLAS_NUM_THREADS`` before
numpy loads, which costs nothing.
"""

from __future__ import annotations

import os

ENV = "NANOFRACTURE_BLAS_THREADS"
_pinned: int | None = None


def requested_threads() -> int:
    """``NANOFRACTURE_BLAS_THREADS`` (default 1; 0: leave alone); ValueError naming it if malformed."""
    raw = os.environ.get(ENV, "1").strip()
    try:
        n = int(raw)
    except ValueError:
        raise ValueError(f"{ENV} must be an integer >= 0 (0 leaves BLAS alone), got {raw!r}") from None
    if n < 0:
        raise ValueError(f"{ENV} must be an integer >= 0 (0 leaves BLAS alone), got {raw!r}")
    return n


def pin_blas_threads() -> int:
    """Limit the BLAS thread pools of this process once (later calls return at once); the number set."""
    global _pinned
    if _pinned is None:
        n = requested_threads()
        if n:
            from threadpoolctl import threadpool_limits
            threadpool_limits(limits=n, user_api="blas")
        _pinned = n
    return _pinned


def set_environment_default() -> None:
    """Before numpy is imported (the command line, Dask workers): the same default through the
    BLAS libraries' own variables, unless the user set them."""
    n = requested_threads()
    if n:
        for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
            os.environ.setdefault(var, str(n))
