"""Workers that join a running sweep start warm, as the first ones do (issue 29 item 6).

On a cluster started by hand (``dask scheduler``, then ``dask worker`` on each host, at any time)
workers may join after the sweep began.  The sweep warms the workers it finds at its start
(:func:`propagate.studies.sweep.warm_worker`: imports, the BLAS pin, the first dispatch of the
compiled kernels).  :class:`WarmOnJoin`, registered with the scheduler, does the same on every
worker that joins later, before the worker takes its first task.
"""

from __future__ import annotations

from collections.abc import Callable

from distributed import WorkerPlugin


class WarmOnJoin(WorkerPlugin):
    """Run ``start`` on each worker as it joins the cluster.

    A ``start`` that fails is left to the worker's first batch to report, point by point, as
    any failure of a solve is; the worker itself is not refused."""

    name = "nanofracture-warm"

    def __init__(self, start: Callable[[], None]) -> None:
        self.start = start

    def setup(self, worker) -> None:
        try:
            self.start()
        except Exception:       # noqa: BLE001, S110 - reported by the first batch that meets it
            pass
